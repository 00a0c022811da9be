/* bond_style floe/joint: see bond_floe_joint.h for the joint law, failure rule and syntax. */

#include "bond_floe_joint.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "memory.h"
#include "modify.h"
#include "neighbor.h"
#include "update.h"
#include "utils.h"

#include <cmath>
#include <cstdint>
#include <cstring>

using namespace LAMMPS_NS;

static constexpr double RAD2DEG = 57.295779513082320876;
static const char *REF_NAME = "floejoint_ref";
static const char *REF_FIX_ID = "FLOERHEO_JOINT_REF";

BondFloeJoint::BondFloeJoint(LAMMPS *lmp) :
    Bond(lmp), k_n(nullptr), k_s(nullptr), sigma_t(nullptr), sigma_c(nullptr), mu(nullptr),
    thick(nullptr), l_factor(nullptr), zeta(nullptr), weibull_m(0.0), bending(0.0), weibull_seed(0),
    breaks_fp(nullptr), ref_index(-1), broken_energy(0.0)
{
  partial_flag = 1;    // broken joints get bond type 0
  writedata = 0;
}

BondFloeJoint::~BondFloeJoint()
{
  if (allocated) {
    memory->destroy(setflag);
    memory->destroy(k_n);
    memory->destroy(k_s);
    memory->destroy(sigma_t);
    memory->destroy(sigma_c);
    memory->destroy(mu);
    memory->destroy(thick);
    memory->destroy(l_factor);
    memory->destroy(zeta);
  }
  if (breaks_fp) fclose(breaks_fp);
}

void BondFloeJoint::allocate()
{
  allocated = 1;
  const int np1 = atom->nbondtypes + 1;
  memory->create(k_n, np1, "bond:k_n");
  memory->create(k_s, np1, "bond:k_s");
  memory->create(sigma_t, np1, "bond:sigma_t");
  memory->create(sigma_c, np1, "bond:sigma_c");
  memory->create(mu, np1, "bond:mu");
  memory->create(thick, np1, "bond:thick");
  memory->create(l_factor, np1, "bond:l_factor");
  memory->create(zeta, np1, "bond:zeta");
  memory->create(setflag, np1, "bond:setflag");
  for (int i = 1; i < np1; i++) setflag[i] = 0;
}

void BondFloeJoint::settings(int narg, char **arg)
{
  int iarg = 0;
  while (iarg < narg) {
    if (strcmp(arg[iarg], "weibull") == 0) {
      if (iarg + 3 > narg) utils::missing_cmd_args(FLERR, "bond_style floe/joint weibull", error);
      weibull_m = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      weibull_seed = utils::inumeric(FLERR, arg[iarg + 2], false, lmp);
      if (weibull_m < 0.0)
        error->all(FLERR, "bond_style floe/joint: weibull modulus must be >= 0 (0: equal strengths), got {}",
                   weibull_m);
      iarg += 3;
    } else if (strcmp(arg[iarg], "bending") == 0) {
      if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, "bond_style floe/joint bending", error);
      bending = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (bending < 0.0)
        error->all(FLERR, "bond_style floe/joint: bending factor must be >= 0 (0: no bending stiffness), got {}",
                   bending);
      iarg += 2;
    } else if (strcmp(arg[iarg], "breaks") == 0) {
      if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, "bond_style floe/joint breaks", error);
      breaks_path = arg[iarg + 1];
      iarg += 2;
    } else {
      error->all(FLERR, "Unknown bond_style floe/joint keyword: {} (allowed: weibull, bending, breaks)", arg[iarg]);
    }
  }
}

void BondFloeJoint::coeff(int narg, char **arg)
{
  if (narg != 9)
    error->all(FLERR, "bond_coeff for floe/joint needs: type k_n k_s sigma_t sigma_c mu h l_factor zeta "
               "(got {} values)", narg);
  if (!allocated) allocate();
  int ilo, ihi;
  utils::bounds(FLERR, arg[0], 1, atom->nbondtypes, ilo, ihi, error);
  const char *names[8] = {"k_n", "k_s", "sigma_t", "sigma_c", "mu", "h", "l_factor", "zeta"};
  double v[8];
  for (int k = 0; k < 8; k++) {
    v[k] = utils::numeric(FLERR, arg[k + 1], false, lmp);
    const bool zero_ok = (k == 4 || k == 7);    // mu and zeta may be 0
    if (v[k] < 0.0 || (!zero_ok && v[k] == 0.0))
      error->all(FLERR, "bond_coeff floe/joint: {} must be {} 0, got {}", names[k], zero_ok ? ">=" : ">", v[k]);
  }
  for (int i = ilo; i <= ihi; i++) {
    k_n[i] = v[0];
    k_s[i] = v[1];
    sigma_t[i] = v[2];
    sigma_c[i] = v[3];
    mu[i] = v[4];
    thick[i] = v[5];
    l_factor[i] = v[6];
    zeta[i] = v[7];
    setflag[i] = 1;
  }
}

void BondFloeJoint::init_style()
{
  if (domain->dimension != 2) error->all(FLERR, "bond_style floe/joint is for 2d floes: use dimension 2");
  if (!atom->quat_flag || !atom->radius_flag || !atom->omega_flag || !atom->torque_flag)
    error->all(FLERR, "bond_style floe/joint needs atom_style bpm/sphere (radius, omega, torque, quat)");
  if (!force->newton_bond)
    error->all(FLERR, "bond_style floe/joint needs newton_bond on (each joint is stored on one floe)");

  // per-joint reference values, migrating with the floe that owns the joint
  int flag, cols;
  ref_index = atom->find_custom(REF_NAME, flag, cols);
  if (ref_index < 0) {
    modify->add_fix(fmt::format("{} all property/atom d2_{} {}", REF_FIX_ID, REF_NAME,
                                NREF * atom->bond_per_atom));
    ref_index = atom->find_custom(REF_NAME, flag, cols);
  } else if (flag != 1 || cols < NREF * atom->bond_per_atom) {
    error->all(FLERR, "bond_style floe/joint: custom array {} has the wrong shape", REF_NAME);
  }

  if (!breaks_path.empty() && !breaks_fp) {
    std::string path = breaks_path;
    if (comm->nprocs > 1) path += fmt::format(".{}", comm->me);
    breaks_fp = fopen(path.c_str(), "w");
    if (!breaks_fp) error->one(FLERR, "bond_style floe/joint: cannot open breaks file {}", path);
    fputs("step time x y psi_deg delta_n delta_s sigma_n tau strength mode energy_J id_i id_j\n", breaks_fp);
    fflush(breaks_fp);
  }
}

double BondFloeJoint::equilibrium_distance(int /*type*/)
{
  // The reference length is per joint; this only sizes LAMMPS's bond cutoff checks.
  return 0.0;
}

// The reference values of the intact joint between owned floe i1 and floe i2 (nullptr if
// none). A broken joint keeps its slot with bond type 0; a joint refrozen later (fix
// bond/create) takes a new slot, whose reference starts at zero and is set on first use.
double *BondFloeJoint::joint_ref(int i1, int i2)
{
  const tagint partner = atom->tag[i2];
  for (int m = 0; m < atom->num_bond[i1]; m++)
    if (atom->bond_atom[i1][m] == partner && atom->bond_type[i1][m] > 0)
      return &atom->darray[ref_index][i1][NREF * m];
  return nullptr;
}

static uint64_t splitmix64(uint64_t z)
{
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

double BondFloeJoint::strength_factor(tagint a, tagint b) const
{
  if (weibull_m <= 0.0) return 1.0;
  const uint64_t lo = (uint64_t) (a < b ? a : b), hi = (uint64_t) (a < b ? b : a);
  const uint64_t h = splitmix64(splitmix64(splitmix64((uint64_t) weibull_seed) ^ lo) ^ hi);
  const double u = ((h >> 11) + 0.5) * (1.0 / 9007199254740992.0);    // uniform in (0, 1)
  // Weibull of modulus m with mean 1: s = (-ln u)^(1/m) / Gamma(1 + 1/m)
  return std::pow(-std::log(u), 1.0 / weibull_m) / std::tgamma(1.0 + 1.0 / weibull_m);
}

static inline double floe_angle(const double *q)
{
  return 2.0 * std::atan2(q[3], q[0]);    // rotation about z of a 2d bpm/sphere floe
}

void BondFloeJoint::record_break(int i1, int i2, double psi, double dn, double ds, double sn,
                                 double tau, double s, int mode, double energy)
{
  broken_energy += energy;
  if (!breaks_fp) return;
  double **x = atom->x;
  const double *ref = joint_ref(i1, i2);
  const double ri = atom->radius[i1], rj = atom->radius[i2];
  const double a1 = ref[0] * ri / (ri + rj);
  const double px = x[i1][0] + a1 * std::cos(psi), py = x[i1][1] + a1 * std::sin(psi);
  fmt::print(breaks_fp, "{} {:.10g} {:.10g} {:.10g} {:.8g} {:.10g} {:.10g} {:.10g} {:.10g} {:.8g} {} {:.10g} {} {}\n",
             update->ntimestep, update->atime + (update->ntimestep - update->atimestep) * update->dt,
             px, py, psi * RAD2DEG, dn, ds, sn, tau, s, mode, energy, atom->tag[i1], atom->tag[i2]);
}

void BondFloeJoint::compute(int eflag, int vflag)
{
  ev_init(eflag, vflag);

  double **x = atom->x, **v = atom->v, **f = atom->f;
  double **omega = atom->omega, **torque = atom->torque, **quat = atom->quat;
  double *radius = atom->radius, *rmass = atom->rmass;
  tagint *tag = atom->tag;
  int **bondlist = neighbor->bondlist;
  const int nbondlist = neighbor->nbondlist;
  const int nlocal = atom->nlocal;
  const int newton_bond = force->newton_bond;
  int nbroken = 0;

  for (int n = 0; n < nbondlist; n++) {
    const int i1 = bondlist[n][0], i2 = bondlist[n][1], type = bondlist[n][2];
    if (type <= 0) continue;
    double *ref = joint_ref(i1, i2);
    if (!ref) error->one(FLERR, "bond_style floe/joint: joint {}-{} not found on its floe", tag[i1], tag[i2]);

    const double dx = x[i2][0] - x[i1][0], dy = x[i2][1] - x[i1][1];
    const double r = std::sqrt(dx * dx + dy * dy);
    const double psi = std::atan2(dy, dx);
    const double phi1 = floe_angle(quat[i1]), phi2 = floe_angle(quat[i2]);
    if (ref[0] <= 0.0) {    // first evaluation: the joint forms unstressed in this configuration
      ref[0] = r;
      ref[1] = psi;
      ref[2] = phi1;
      ref[3] = phi2;
      ref[4] = strength_factor(tag[i1], tag[i2]);
    }
    const double r0 = ref[0], s = ref[4];
    const double dpsi = std::remainder(psi - ref[1], 2.0 * M_PI);
    const double a1 = r0 * radius[i1] / (radius[i1] + radius[i2]);
    const double a2 = r0 - a1;
    const double b1 = phi1 - ref[2] - dpsi, b2 = phi2 - ref[3] - dpsi;

    const double dn = r - r0;
    const double ds = -(a1 * std::sin(b1) + a2 * std::sin(b2));
    const double bend = b2 - b1;             // relative rotation of the floes (rad)
    const double sn = k_n[type] * dn;        // Pa, tension > 0
    const double tau = k_s[type] * ds;       // Pa
    const double length = l_factor[type] * 2.0 * std::fmin(radius[i1], radius[i2]);    // L, m
    const double area = thick[type] * length;    // h L, m^2
    const double k_bend = bending * k_n[type] * thick[type] * length * length * length / 12.0;    // N m rad^-1
    const double energy = 0.5 * area * (k_n[type] * dn * dn + k_s[type] * ds * ds) + 0.5 * k_bend * bend * bend;

    // failure: the Coulomb envelope with its tension tip, and the compressive cap, on the
    // joint's edges (bending opens one edge and closes the other by (L/2) |bend|)
    const double s_bend = bending * k_n[type] * 0.5 * length * std::fabs(bend);    // Pa: M (L/2) / I, I = h L^3 / 12
    int mode = 0;
    if (sn - s_bend <= -s * sigma_c[type]) mode = 2;
    else if (std::fabs(tau) >= mu[type] * (s * sigma_t[type] - sn - s_bend)) {
      if (dn > 0.0) mode = (std::fabs(ds) < dn) ? 1 : 3;
      else mode = 4;
    }
    if (mode) {
      record_break(i1, i2, psi, dn, ds, sn, tau, s, mode, energy);
      nbroken++;
      bondlist[n][2] = 0;
      const int slot = (int) ((ref - atom->darray[ref_index][i1]) / NREF);
      atom->bond_type[i1][slot] = 0;
      continue;
    }

    // rates: normal opening and slip (exact time derivatives of delta_n, delta_s)
    const double nx = dx / r, ny = dy / r, tx = -ny, ty = nx;
    const double dvx = v[i2][0] - v[i1][0], dvy = v[i2][1] - v[i1][1];
    const double c1 = a1 * std::cos(b1), c2 = a2 * std::cos(b2), c = c1 + c2;
    const double vn = dvx * nx + dvy * ny;
    const double vs = c * (dvx * tx + dvy * ty) / r - c1 * omega[i1][2] - c2 * omega[i2][2];

    const double m_eff = rmass[i1] * rmass[i2] / (rmass[i1] + rmass[i2]);
    const double kn_area = area * k_n[type], ks_area = area * k_s[type];    // N m^-1
    const double normal = kn_area * dn + 2.0 * zeta[type] * std::sqrt(m_eff * kn_area) * vn;    // N
    const double slip = ks_area * ds + 2.0 * zeta[type] * std::sqrt(m_eff * ks_area) * vs;      // N

    // force on floe 1 (floe 2 gets the opposite), torques from d(delta_s)/d(phi_k) = -c_k
    const double fx = normal * nx + slip * c / r * tx;
    const double fy = normal * ny + slip * c / r * ty;
    f[i1][0] += fx;
    f[i1][1] += fy;
    torque[i1][2] += slip * c1;
    double moment = 0.0;    // N m on floe 1 (floe 2 gets the opposite): -dU/dphi_1 plus a dashpot
    if (k_bend > 0.0) {
      const double inertia1 = 0.5 * rmass[i1] * radius[i1] * radius[i1];    // discs
      const double inertia2 = 0.5 * rmass[i2] * radius[i2] * radius[i2];
      const double i_eff = inertia1 * inertia2 / (inertia1 + inertia2);
      moment = k_bend * bend + 2.0 * zeta[type] * std::sqrt(i_eff * k_bend) * (omega[i2][2] - omega[i1][2]);
      torque[i1][2] += moment;
    }
    if (newton_bond || i2 < nlocal) {
      f[i2][0] -= fx;
      f[i2][1] -= fy;
      torque[i2][2] += slip * c2 - moment;
    }
    if (evflag) ev_tally_xyz(i1, i2, nlocal, newton_bond, energy, fx, fy, 0.0, -dx, -dy, 0.0);
  }
  if (breaks_fp && nbroken) fflush(breaks_fp);
}

double BondFloeJoint::single(int type, double rsq, int i, int j, double &fforce)
{
  fforce = 0.0;
  if (type <= 0) return 0.0;
  const double *ref = joint_ref(i, j);
  if (!ref || ref[0] <= 0.0) return 0.0;
  const double dn = std::sqrt(rsq) - ref[0];
  const double area = thick[type] * l_factor[type] * 2.0 * std::fmin(atom->radius[i], atom->radius[j]);
  fforce = -area * k_n[type] * dn / std::sqrt(rsq);
  return 0.5 * area * k_n[type] * dn * dn;    // normal part only: the slip needs both angles
}

void *BondFloeJoint::extract(const char *name, int &dim)
{
  dim = 0;
  if (strcmp(name, "broken_energy") == 0) return (void *) &broken_energy;
  return nullptr;
}

void BondFloeJoint::write_restart(FILE *)
{
  error->all(FLERR, "bond_style floe/joint does not write restart files: use write_data");
}

void BondFloeJoint::read_restart(FILE *)
{
  error->all(FLERR, "bond_style floe/joint does not read restart files");
}
