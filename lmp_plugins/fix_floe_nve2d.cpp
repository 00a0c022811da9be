/* fix floe/nve2d: see fix_floe_nve2d.h. */

#include "fix_floe_nve2d.h"

#include "atom.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "group.h"
#include "memory.h"
#include "update.h"
#include "utils.h"

using namespace LAMMPS_NS;
using namespace FixConst;

static constexpr double DISC_INERTIA = 0.5;    // I = 0.5 m r^2, as nve/sphere disc

FixFloeNVE2d::FixFloeNVE2d(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), dtv(0.0), dtf(0.0), floes(nullptr), nfloes(0), half_dt_over_mass(nullptr),
    half_dt_over_inertia(nullptr),
    nmax(0)
{
  if (narg != 3) error->all(FLERR, "fix floe/nve2d takes no arguments (fix ID group floe/nve2d)");
  if (domain->dimension != 2) error->all(FLERR, "fix floe/nve2d needs dimension 2");
  if (!atom->radius_flag || !atom->rmass_flag || !atom->omega_flag || !atom->torque_flag)
    error->all(FLERR, "fix floe/nve2d needs atom_style sphere (radius, rmass, omega, torque)");
  // the floe lists are made per neighbour build: a group whose members change between builds
  // (group dynamic) would leave them stale
  if (group->dynamic[igroup]) error->all(FLERR, "fix floe/nve2d needs a static group, not a dynamic one");
  time_integrate = 1;
}

FixFloeNVE2d::~FixFloeNVE2d()
{
  memory->destroy(half_dt_over_mass);
  memory->destroy(half_dt_over_inertia);
  memory->destroy(floes);
}

int FixFloeNVE2d::setmask()
{
  return INITIAL_INTEGRATE | FINAL_INTEGRATE | POST_NEIGHBOR;
}

void FixFloeNVE2d::init()
{
  if (utils::strmatch(update->integrate_style, "^respa"))
    error->all(FLERR, "fix floe/nve2d supports run_style verlet only");
  dtv = update->dt;
  dtf = 0.5 * update->dt * force->ftm2v;
  const double *radius = atom->radius;
  const int *mask = atom->mask;
  for (int i = 0; i < atom->nlocal; i++)
    if ((mask[i] & groupbit) && radius[i] == 0.0)
      error->one(FLERR, "fix floe/nve2d: atom {} is a point particle (radius 0)", atom->tag[i]);
}

void FixFloeNVE2d::reset_dt()
{
  dtv = update->dt;
  dtf = 0.5 * update->dt * force->ftm2v;
  update_factors();
}

void FixFloeNVE2d::setup_post_neighbor()
{
  update_factors();
}

void FixFloeNVE2d::post_neighbor()
{
  update_factors();
}

void FixFloeNVE2d::update_factors()
{
  if (atom->nmax > nmax) {
    memory->destroy(half_dt_over_mass);
    memory->destroy(half_dt_over_inertia);
    memory->destroy(floes);
    nmax = atom->nmax;
    memory->create(half_dt_over_mass, nmax, "floe/nve2d:half_dt_over_mass");
    memory->create(half_dt_over_inertia, nmax, "floe/nve2d:half_dt_over_inertia");
    memory->create(floes, nmax, "floe/nve2d:floes");
  }
  // the group's local floes and their factors, in local order, once per neighbour build
  const double *radius = atom->radius, *rmass = atom->rmass;
  const int *mask = atom->mask;
  const double dtfrotate = dtf / DISC_INERTIA;
  const int nlocal = igroup == atom->firstgroup ? atom->nfirst : atom->nlocal;
  nfloes = 0;
  for (int i = 0; i < nlocal; i++)
    if (mask[i] & groupbit) {
      floes[nfloes] = i;
      half_dt_over_mass[nfloes] = dtf / rmass[i];
      half_dt_over_inertia[nfloes] = dtfrotate / (radius[i] * radius[i] * rmass[i]);
      nfloes++;
    }
}

void FixFloeNVE2d::initial_integrate(int /*vflag*/)
{
  double **x = atom->x, **v = atom->v, **f = atom->f, **omega = atom->omega, **torque = atom->torque;
  for (int k = 0; k < nfloes; k++) {
    const int i = floes[k];
    const double dtfm = half_dt_over_mass[k];
    v[i][0] += dtfm * f[i][0];
    v[i][1] += dtfm * f[i][1];
    x[i][0] += dtv * v[i][0];
    x[i][1] += dtv * v[i][1];
    omega[i][2] += half_dt_over_inertia[k] * torque[i][2];
  }
}

void FixFloeNVE2d::final_integrate()
{
  double **v = atom->v, **f = atom->f, **omega = atom->omega, **torque = atom->torque;
  for (int k = 0; k < nfloes; k++) {
    const int i = floes[k];
    const double dtfm = half_dt_over_mass[k];
    v[i][0] += dtfm * f[i][0];
    v[i][1] += dtfm * f[i][1];
    omega[i][2] += half_dt_over_inertia[k] * torque[i][2];
  }
}

double FixFloeNVE2d::memory_usage()
{
  return 2.0 * nmax * sizeof(double) + (double) nmax * sizeof(int);
}
