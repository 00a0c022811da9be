/* pair_style floe2d: see pair_floe2d.h for the law and what it saves.

   The arithmetic follows pair_style granular's operation for operation (the same products
   and sums in the same order, with the z terms that are exactly zero in 2D left out), so
   both styles give the same forces to round-off; tests/test_pair_floe2d.py checks it. */

#include "pair_floe2d.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "fix.h"
#include "force.h"
#include "memory.h"
#include "modify.h"
#include "neigh_list.h"
#include "neighbor.h"
#include "update.h"
#include "utils.h"

#include <cmath>
#include <cstring>
#include <mpi.h>
#include <string>

using namespace LAMMPS_NS;

namespace {

constexpr double PI = 3.14159265358979323846;
// A spring displacement whose normal part changes the force by less than this fraction of
// the Coulomb limit is not turned into the tangent plane (as the granular styles do).
constexpr double FRAME_EPSILON = 1.0e-10;

const char *const HISTORY_ID = "NEIGH_HISTORY_FLOE2D";
const char *const HISTORY_DUMMY_ID = "NEIGH_HISTORY_FLOE2D_DUMMY";

/* The leading public members of LAMMPS's FixNeighHistory (fix_neigh_history.h, which the
   wheel does not ship), in their declared order; only read and set, never constructed.
   check_history_layout() verifies them against the atom counts at the first force call. */
struct NeighHistoryView : public Fix {
  int nlocal_neigh;
  int nall_neigh;
  int use_bit_flag;
  int **firstflag;
  double **firstvalue;
  Pair *pair;
};

NeighHistoryView *history_view(Fix *fix)
{
  return static_cast<NeighHistoryView *>(fix);
}

}    // namespace

/* ---------------------------------------------------------------------- */

PairFloe2d::PairFloe2d(LAMMPS *lmp) :
    Pair(lmp), law(nullptr), cut_global(-1.0), fix_history(nullptr), fix_rigid(nullptr),
    freeze_group_bit(0), mass_contact(nullptr), nmax_contact(0), maxrad_dynamic(nullptr),
    maxrad_frozen(nullptr), neighprev(0), layout_checked(0)
{
  single_enable = 1;
  restartinfo = 1;
  no_virial_fdotr_compute = 1;    // the virial is tallied per contact (ev_tally_xyz)
  finitecutflag = 1;
  beyond_contact = 0;
  nondefault_history_transfer = 0;    // j's displacement is minus i's (the default)
  comm_forward = 1;                   // the ghosts' masses in m_eff (update_contact_masses)
  // The same extra values, at the same places, as pair_style granular's single():
  // 0-2 tangential force, 3 its norm, 4-7 rolling (0), 8 twisting (0), 9-11 x_i - x_j.
  single_extra = 12;
  svector = new double[single_extra];

  // A placeholder keeps the history fix where pair_style stands in the fix list
  // (fix NEIGH_HISTORY must precede fixes that migrate atoms); init_style replaces it.
  modify->add_fix(std::string(HISTORY_DUMMY_ID) + " all DUMMY");
}

PairFloe2d::~PairFloe2d()
{
  delete[] svector;
  if (modify->get_fix_by_id(HISTORY_ID)) modify->delete_fix(HISTORY_ID);
  if (modify->get_fix_by_id(HISTORY_DUMMY_ID)) modify->delete_fix(HISTORY_DUMMY_ID);
  if (allocated) {
    memory->destroy(setflag);
    memory->destroy(cutsq);
    memory->destroy(law);
    delete[] maxrad_dynamic;
    delete[] maxrad_frozen;
  }
  memory->destroy(mass_contact);
}

/* ---------------------------------------------------------------------- */

void PairFloe2d::allocate()
{
  allocated = 1;
  const int n = atom->ntypes + 1;
  memory->create(setflag, n, n, "pair:setflag");
  for (int i = 0; i < n; i++)
    for (int j = 0; j < n; j++) setflag[i][j] = 0;
  memory->create(cutsq, n, n, "pair:cutsq");
  memory->create(law, n, n, "pair:law");
  maxrad_dynamic = new double[n];
  maxrad_frozen = new double[n];
}

/* pair_style floe2d [cutoff] */

void PairFloe2d::settings(int narg, char **arg)
{
  if (narg > 1) error->all(FLERR, "pair_style floe2d takes at most one argument (a cutoff [m])");
  cut_global = -1.0;
  if (narg == 1) {
    cut_global = utils::numeric(FLERR, arg[0], false, lmp);
    if (cut_global <= 0.0)
      error->all(FLERR, "pair_style floe2d: cutoff must be > 0 m, got {}", cut_global);
  }
}

/* pair_coeff I J hooke k_n e_n tangential linear_history k_t x_gamma_t mu_g
              damping coeff_restitution|mass_velocity
   (the words of pair_style granular; the damping keyword may be left out: coeff_restitution) */

void PairFloe2d::coeff(int narg, char **arg)
{
  if (!allocated) allocate();
  const char *usage = "pair_coeff I J hooke k_n e_n tangential linear_history k_t x_gamma_t mu_g "
                      "[damping coeff_restitution|mass_velocity]";
  if (narg != 10 && narg != 12) error->all(FLERR, "pair floe2d: expected {}", usage);
  if (strcmp(arg[2], "hooke") != 0)
    error->all(FLERR, "pair floe2d: the normal model must be hooke, got '{}' ({})", arg[2], usage);
  if (strcmp(arg[5], "tangential") != 0 || strcmp(arg[6], "linear_history") != 0)
    error->all(FLERR, "pair floe2d: the tangential model must be linear_history ({})", usage);

  Law c;
  c.k_n = utils::numeric(FLERR, arg[3], false, lmp);
  c.e_n = utils::numeric(FLERR, arg[4], false, lmp);
  c.k_t = utils::numeric(FLERR, arg[7], false, lmp);
  c.x_gamma = utils::numeric(FLERR, arg[8], false, lmp);
  c.mu = utils::numeric(FLERR, arg[9], false, lmp);
  c.mass_velocity = 0;
  if (narg == 12) {
    if (strcmp(arg[10], "damping") != 0)
      error->all(FLERR, "pair floe2d: unknown keyword '{}' ({})", arg[10], usage);
    if (strcmp(arg[11], "mass_velocity") == 0) c.mass_velocity = 1;
    else if (strcmp(arg[11], "coeff_restitution") != 0)
      error->all(FLERR, "pair floe2d: damping must be coeff_restitution or mass_velocity, got '{}'",
                 arg[11]);
  }
  if (c.k_n <= 0.0) error->all(FLERR, "pair floe2d: k_n must be > 0 N/m, got {}", c.k_n);
  if (c.k_t <= 0.0) error->all(FLERR, "pair floe2d: k_t must be > 0 N/m, got {}", c.k_t);
  if (c.x_gamma < 0.0) error->all(FLERR, "pair floe2d: x_gamma_t must be >= 0, got {}", c.x_gamma);
  if (c.mu < 0.0) error->all(FLERR, "pair floe2d: mu_g must be >= 0, got {}", c.mu);
  if (c.mass_velocity) {
    if (c.e_n < 0.0) error->all(FLERR, "pair floe2d: mass_velocity eta_n/m_eff must be >= 0, got {}", c.e_n);
    c.damp = c.e_n;
  } else {
    if (c.e_n <= 0.0 || c.e_n > 1.0)
      error->all(FLERR, "pair floe2d: restitution e_n must be in (0, 1], got {}", c.e_n);
    // eta_n = damp sqrt(m_eff k_n) gives a binary collision the restitution e_n
    const double log_e = log(c.e_n);
    c.damp = -2 * log_e / sqrt(PI * PI + log_e * log_e);
  }

  int ilo, ihi, jlo, jhi;
  utils::bounds(FLERR, arg[0], 1, atom->ntypes, ilo, ihi, error);
  utils::bounds(FLERR, arg[1], 1, atom->ntypes, jlo, jhi, error);
  int count = 0;
  for (int i = ilo; i <= ihi; i++)
    for (int j = MAX(jlo, i); j <= jhi; j++) {
      law[i][j] = c;
      setflag[i][j] = 1;
      count++;
    }
  if (count == 0) error->all(FLERR, "pair floe2d: pair_coeff matched no type pair");
}

/* ---------------------------------------------------------------------- */

void PairFloe2d::init_style()
{
  if (!atom->radius_flag || !atom->rmass_flag || !atom->omega_flag)
    error->all(FLERR, "pair floe2d requires atom_style sphere (radius, rmass, omega)");
  if (domain->dimension != 2)
    error->all(FLERR, "pair floe2d is for 2d discs: use dimension 2 (or pair_style granular)");
  if (comm->ghost_velocity == 0)
    error->all(FLERR, "pair floe2d requires ghost atoms store velocity: comm_modify vel yes");

  neighbor->add_request(this, NeighConst::REQ_SIZE | NeighConst::REQ_HISTORY);

  if (fix_history == nullptr) {
    fix_history = modify->replace_fix(
        HISTORY_DUMMY_ID, std::string(HISTORY_ID) + " all NEIGH_HISTORY " + std::to_string(NHISTORY), 1);
    if (strcmp(fix_history->style, "NEIGH_HISTORY") != 0)
      error->all(FLERR, "pair floe2d: fix {} is not a NEIGH_HISTORY fix", HISTORY_ID);
    history_view(fix_history)->pair = this;
  }
  layout_checked = 0;

  fix_rigid = nullptr;
  // A rigid body or the top plate (fix floe/plate): both give their floes' body and mass.
  for (Fix *ifix : modify->get_fix_list())
    if (ifix->rigid_flag || strcmp(ifix->style, "floe/plate") == 0) {
      if (fix_rigid) error->all(FLERR, "pair floe2d: only one fix rigid or floe/plate command at a time");
      fix_rigid = ifix;
    }
  const auto freezes = modify->get_fix_by_style("^freeze");
  if (freezes.size() > 1) error->all(FLERR, "pair floe2d: only one fix freeze command at a time");
  freeze_group_bit = freezes.empty() ? 0 : freezes.front()->groupbit;

  // Largest radius of each type, frozen and moving apart: the pair cutoffs (init_one).
  const int ntypes = atom->ntypes;
  auto *onerad_dynamic = new double[ntypes + 1];
  auto *onerad_frozen = new double[ntypes + 1];
  for (int t = 0; t <= ntypes; t++) onerad_dynamic[t] = onerad_frozen[t] = 0.0;
  for (int i = 0; i < atom->nlocal; i++) {
    double *slot = (atom->mask[i] & freeze_group_bit) ? onerad_frozen : onerad_dynamic;
    slot[atom->type[i]] = MAX(slot[atom->type[i]], atom->radius[i]);
  }
  MPI_Allreduce(onerad_dynamic + 1, maxrad_dynamic + 1, ntypes, MPI_DOUBLE, MPI_MAX, world);
  MPI_Allreduce(onerad_frozen + 1, maxrad_frozen + 1, ntypes, MPI_DOUBLE, MPI_MAX, world);
  delete[] onerad_dynamic;
  delete[] onerad_frozen;
}

double PairFloe2d::init_one(int i, int j)
{
  if (setflag[i][j] == 0 && setflag[j][i] == 0)
    error->all(FLERR, "pair floe2d: no pair_coeff for types {} {} (give every type pair, e.g. pair_coeff * *)",
               i, j);
  if (setflag[i][j] == 0) law[i][j] = law[j][i];
  law[j][i] = law[i][j];

  if (cut_global > 0.0) return cut_global;
  // Touching distance of the largest floes that can meet (as pair_style granular).
  const double *dyn = maxrad_dynamic, *frz = maxrad_frozen;
  if ((dyn[i] > 0.0 && dyn[j] > 0.0) || (dyn[i] > 0.0 && frz[j] > 0.0) || (frz[i] > 0.0 && dyn[j] > 0.0)) {
    double cut = dyn[i] + dyn[j];
    cut = MAX(cut, frz[i] + dyn[j]);
    cut = MAX(cut, dyn[i] + frz[j]);
    return cut;
  }
  double cut = 0.0;
  for (int t = 1; t <= atom->ntypes; t++) cut = MAX(cut, 2.0 * MAX(dyn[t], frz[t]));
  return cut;
}

/* ---------------------------------------------------------------------- */

void PairFloe2d::check_history_layout()
{
  const NeighHistoryView *h = history_view(fix_history);
  const bool ok = h->pair == this && h->nlocal_neigh == atom->nlocal &&
      h->nall_neigh == atom->nlocal + atom->nghost && (h->use_bit_flag == 0 || h->use_bit_flag == 1);
  if (!ok)
    error->one(FLERR, "pair floe2d: fix NEIGH_HISTORY of this LAMMPS does not have the layout the plugin "
                      "was built for: rebuild the floerheo plugins against this LAMMPS");
  layout_checked = 1;
}

void PairFloe2d::update_contact_masses()
{
  // Body masses, rigid membership and the frozen group do not change between neighbour
  // list builds: each floe's mass for m_eff is set here once per build, for local floes
  // and (forward communication) their ghosts, instead of looked up per contact and step.
  const int *body = nullptr;
  const double *mass_body = nullptr;
  if (fix_rigid) {
    int dim;
    body = static_cast<int *>(fix_rigid->extract("body", dim));
    mass_body = static_cast<double *>(fix_rigid->extract("masstotal", dim));
    if (!body || !mass_body) error->all(FLERR, "pair floe2d: fix {} gives no body masses", fix_rigid->id);
  }
  if (atom->nmax > nmax_contact) {
    memory->destroy(mass_contact);
    nmax_contact = atom->nmax;
    memory->create(mass_contact, nmax_contact, "pair:mass_contact");
  }
  const double *rmass = atom->rmass;
  const int *mask = atom->mask;
  for (int i = 0; i < atom->nlocal; i++) {
    if (mask[i] & freeze_group_bit) mass_contact[i] = -rmass[i];
    else if (body && body[i] >= 0) mass_contact[i] = mass_body[body[i]];
    else mass_contact[i] = rmass[i];
  }
  comm->forward_comm(this);
}

/* m_eff of a contact [kg]: a floe of a rigid body counts with the body's mass, a frozen
   floe (stored as minus its mass) with infinite mass. */

inline double PairFloe2d::effective_mass(int i, int j) const
{
  const double mi = mass_contact[i], mj = mass_contact[j];
  if (mj < 0.0) return fabs(mi);    // j frozen (both frozen: i's own mass, as granular)
  if (mi < 0.0) return mj;
  return mi * mj / (mi + mj);
}

/* ---------------------------------------------------------------------- */

// inline: compute() calls it for every touching pair; a plugin is built with -fPIC, where an
// out-of-line member is called through the PLT and its result returned through memory
inline PairFloe2d::ContactForce PairFloe2d::contact(int i, int j, const Law &c, double dx, double dy, double rsq,
                                             double radsum, double *history, bool update_history) const
{
  ContactForce out;
  double *fs = out.fs;
  double **v = atom->v;
  double **omega = atom->omega;
  const double radi = atom->radius[i], radj = atom->radius[j];

  const double r = sqrt(rsq);
  const double rinv = 1.0 / r;
  const double delta = radsum - r;    // overlap [m]
  const double nx = rinv * dx, ny = rinv * dy;    // unit normal, from j to i

  // relative velocity, its normal and tangential parts, and the contact point's slip
  const double vrx = v[i][0] - v[j][0], vry = v[i][1] - v[j][1];
  const double vnnr = vrx * nx + vry * ny;
  const double vtx = vrx - vnnr * nx, vty = vry - vnnr * ny;
  const double wrz = radi * omega[i][2] + radj * omega[j][2];
  const double vtrx = vtx + wrz * ny, vtry = vty - wrz * nx;    // v_t - w x n

  // normal: spring + dashpot
  const double meff = effective_mass(i, j);
  const double f_spring = c.k_n * delta;
  // eta_n [kg/s]; with coeff_restitution sqrt(m_eff k_eff), k_eff = f_spring / delta = k_n
  // for the linear spring (a touching pair has delta > 0)
  const double damp_prefactor = c.mass_velocity ? c.damp * meff : c.damp * sqrt(meff * c.k_n);
  const double f_n = f_spring + (-damp_prefactor * vnnr);

  // tangential: spring with history + dashpot, capped by Coulomb
  const double damp_t = c.x_gamma * damp_prefactor;
  const double f_cap = fabs(f_n) * c.mu;
  if (update_history) {
    // turn the displacement into the current tangent plane, keeping its length
    const double rsht = history[0] * nx + history[1] * ny;
    if (fabs(rsht) * c.k_t > FRAME_EPSILON * f_cap) {
      const double len2_before = history[0] * history[0] + history[1] * history[1];
      history[0] = history[0] - rsht * nx;
      history[1] = history[1] - rsht * ny;
      const double len2_after = history[0] * history[0] + history[1] * history[1];
      const double scale = len2_after > 0 ? sqrt(len2_before / len2_after) : 0;
      history[0] = scale * history[0];
      history[1] = scale * history[1];
    }
    history[0] = history[0] + update->dt * vtrx;
    history[1] = history[1] + update->dt * vtry;
  }
  const double fdx = -damp_t * vtrx, fdy = -damp_t * vtry;
  fs[0] = -c.k_t * history[0] + fdx;
  fs[1] = -c.k_t * history[1] + fdy;
  const double fs_sq = fs[0] * fs[0] + fs[1] * fs[1];
  if (fs_sq > f_cap * f_cap) {    // compared squared: the root only for a sliding contact
    const double fs_mag = sqrt(fs_sq);
    if (history[0] * history[0] + history[1] * history[1] != 0.0) {
      // sliding: the force on the Coulomb limit, the spring at its elastic part
      const double s = f_cap / fs_mag;
      fs[0] = s * fs[0];
      fs[1] = s * fs[1];
      const double unk = -1.0 / c.k_t;
      history[0] = unk * (fs[0] - fdx);
      history[1] = unk * (fs[1] - fdy);
    } else {
      fs[0] = fs[1] = 0.0;
    }
  }

  // torques about z, the lever arm to the middle of the overlap
  const double t = -(nx * fs[1] - ny * fs[0]);
  out.torque_i = t * (radi - 0.5 * delta);
  out.torque_j = t * (radj - 0.5 * delta);
  out.f_n = f_n;
  out.nx = nx;
  out.ny = ny;
  return out;
}

/* ---------------------------------------------------------------------- */

void PairFloe2d::compute(int eflag, int vflag)
{
  ev_init(eflag, vflag);
  const bool update_history = update->setupflag == 0;
  if (!layout_checked) check_history_layout();
  if (neighbor->ago == 0) update_contact_masses();

  double **x = atom->x;
  double **f = atom->f;
  double **torque = atom->torque;
  const double *radius = atom->radius;
  const int *type = atom->type;
  const int nlocal = atom->nlocal;
  const int newton_pair = force->newton_pair;
  const double *special_lj = force->special_lj;

  const NeighHistoryView *hist = history_view(fix_history);
  int **firsttouch = hist->firstflag;
  double **firsthistory = hist->firstvalue;

  const int inum = list->inum;
  const int *ilist = list->ilist;
  const int *numneigh = list->numneigh;
  int **firstneigh = list->firstneigh;

  for (int ii = 0; ii < inum; ii++) {
    const int i = ilist[ii];
    const double xi = x[i][0], yi = x[i][1], radi = radius[i];
    const int itype = type[i];
    int *touch = firsttouch[i];
    double *allhistory = firsthistory[i];
    const int *jlist = firstneigh[i];
    const int jnum = numneigh[i];

    for (int jj = 0; jj < jnum; jj++) {
      int j = jlist[jj];
      const double factor_lj = special_lj[sbmask(j)];
      j &= NEIGHMASK;
      if (factor_lj == 0) continue;

      const double dx = xi - x[j][0], dy = yi - x[j][1];
      const double rsq = dx * dx + dy * dy;
      const double radsum = radi + radius[j];
      double *history = &allhistory[NHISTORY * jj];
      if (rsq >= radsum * radsum) {
        // apart: forget the spring (a zero history is what a new contact starts from)
        if (touch[jj]) {
          touch[jj] = 0;
          history[0] = history[1] = 0.0;
        }
        continue;
      }
      touch[jj] = 1;

      const Law &c = law[itype][type[j]];
      const ContactForce cf = contact(i, j, c, dx, dy, rsq, radsum, history, update_history);
      const double fx = factor_lj * (cf.f_n * cf.nx + cf.fs[0]);
      const double fy = factor_lj * (cf.f_n * cf.ny + cf.fs[1]);

      f[i][0] += fx;
      f[i][1] += fy;
      torque[i][2] += factor_lj * cf.torque_i;
      if (newton_pair || j < nlocal) {
        f[j][0] -= fx;
        f[j][1] -= fy;
        torque[j][2] += factor_lj * cf.torque_j;
      }
      if (evflag) ev_tally_xyz(i, j, nlocal, newton_pair, 0.0, 0.0, fx, fy, 0.0, dx, dy, 0.0);
    }
  }
}

/* One contact for compute pair/local and friends: the force from the stored spring
   (not advanced) and the current velocities. fforce * (x_i - x_j) is the normal force on i. */

double PairFloe2d::single(int i, int j, int itype, int jtype, double rsq, double /*factor_coul*/,
                          double factor_lj, double &fforce)
{
  fforce = 0.0;
  for (int m = 0; m < single_extra; m++) svector[m] = 0.0;
  if (factor_lj == 0) return 0.0;

  double **x = atom->x;
  const double dx = x[i][0] - x[j][0], dy = x[i][1] - x[j][1];
  const double radsum = atom->radius[i] + atom->radius[j];
  if (dx * dx + dy * dy >= radsum * radsum) return 0.0;

  const NeighHistoryView *hist = history_view(fix_history);
  if (hist == nullptr || hist->firstvalue == nullptr)
    error->one(FLERR, "pair floe2d: single() needs the contact history (run or setup first)");
  const int jnum = list->numneigh[i];
  const int *jlist = list->firstneigh[i];
  int found = 0;
  for (int k = 0; k < jnum; k++) {
    neighprev++;
    if (neighprev >= jnum) neighprev = 0;
    if ((jlist[neighprev] & NEIGHMASK) == j) {
      found = 1;
      break;
    }
  }
  if (!found) return 0.0;    // not a neighbour of i in this list (j holds the pair)
  double stored[NHISTORY];
  const double *h = &hist->firstvalue[i][NHISTORY * neighprev];
  for (int m = 0; m < NHISTORY; m++) stored[m] = h[m];

  const double rsq_ij = dx * dx + dy * dy;
  const ContactForce cf = contact(i, j, law[itype][jtype], dx, dy, rsq_ij, radsum, stored, false);
  fforce = cf.f_n * (1.0 / sqrt(rsq_ij));
  svector[0] = cf.fs[0];
  svector[1] = cf.fs[1];
  svector[3] = sqrt(cf.fs[0] * cf.fs[0] + cf.fs[1] * cf.fs[1]);
  svector[9] = dx;
  svector[10] = dy;
  return 0.0;
}

/* ---------------------------------------------------------------------- */

int PairFloe2d::pack_forward_comm(int n, int *list_, double *buf, int /*pbc_flag*/, int * /*pbc*/)
{
  for (int k = 0; k < n; k++) buf[k] = mass_contact[list_[k]];
  return n;
}

void PairFloe2d::unpack_forward_comm(int n, int first, double *buf)
{
  for (int k = 0; k < n; k++) mass_contact[first + k] = buf[k];
}

/* ---------------------------------------------------------------------- */

void PairFloe2d::write_restart_settings(FILE *fp)
{
  fwrite(&cut_global, sizeof(double), 1, fp);
}

void PairFloe2d::read_restart_settings(FILE *fp)
{
  if (comm->me == 0) utils::sfread(FLERR, &cut_global, sizeof(double), 1, fp, nullptr, error);
  MPI_Bcast(&cut_global, 1, MPI_DOUBLE, 0, world);
}

void PairFloe2d::write_restart(FILE *fp)
{
  write_restart_settings(fp);
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = i; j <= atom->ntypes; j++) {
      fwrite(&setflag[i][j], sizeof(int), 1, fp);
      if (setflag[i][j]) fwrite(&law[i][j], sizeof(Law), 1, fp);
    }
}

void PairFloe2d::read_restart(FILE *fp)
{
  read_restart_settings(fp);
  allocate();
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = i; j <= atom->ntypes; j++) {
      if (comm->me == 0) utils::sfread(FLERR, &setflag[i][j], sizeof(int), 1, fp, nullptr, error);
      MPI_Bcast(&setflag[i][j], 1, MPI_INT, 0, world);
      if (setflag[i][j]) {
        if (comm->me == 0) utils::sfread(FLERR, &law[i][j], sizeof(Law), 1, fp, nullptr, error);
        MPI_Bcast(&law[i][j], sizeof(Law), MPI_BYTE, 0, world);
      }
    }
}

double PairFloe2d::memory_usage()
{
  return (double) nmax_contact * sizeof(double);
}
