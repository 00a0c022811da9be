/* fix floe/drag: see fix_floe_drag.h for the force law and arguments. */

#include "fix_floe_drag.h"

#include "atom.h"
#include "domain.h"
#include "error.h"
#include "update.h"
#include "utils.h"

#include <cmath>
#include <cstring>
#include <mpi.h>

using namespace LAMMPS_NS;
using namespace FixConst;

static constexpr double PI = 3.14159265358979323846;

FixFloeDrag::FixFloeDrag(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), rho_water(1027.0), drag_coeff(5.0e-3), ocean_vx(0.0), ocean_vy(0.0),
    ocean_shear_rate(0.0), ocean_shear_y0(0.0), power_local(0.0)
{
  if (!atom->radius_flag) error->all(FLERR, "Fix floe/drag requires atom attribute radius");

  int iarg = 3;
  while (iarg < narg) {
    if (strcmp(arg[iarg], "rho_w") == 0) {
      if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, "fix floe/drag rho_w", error);
      rho_water = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (rho_water <= 0.0) error->all(FLERR, "Fix floe/drag: rho_w must be > 0, got {}", rho_water);
      iarg += 2;
    } else if (strcmp(arg[iarg], "cdw") == 0) {
      if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, "fix floe/drag cdw", error);
      drag_coeff = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (drag_coeff < 0.0) error->all(FLERR, "Fix floe/drag: cdw must be >= 0, got {}", drag_coeff);
      iarg += 2;
    } else if (strcmp(arg[iarg], "ocean") == 0) {
      if (iarg + 3 > narg) utils::missing_cmd_args(FLERR, "fix floe/drag ocean", error);
      ocean_vx = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      ocean_vy = utils::numeric(FLERR, arg[iarg + 2], false, lmp);
      iarg += 3;
    } else if (strcmp(arg[iarg], "shear") == 0) {
      if (iarg + 3 > narg) utils::missing_cmd_args(FLERR, "fix floe/drag shear", error);
      ocean_shear_rate = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      ocean_shear_y0 = utils::numeric(FLERR, arg[iarg + 2], false, lmp);
      iarg += 3;
    } else {
      error->all(FLERR, "Unknown fix floe/drag keyword: {} (allowed: rho_w, cdw, ocean, shear)",
                 arg[iarg]);
    }
  }

  scalar_flag = 1;    // drag power, W (negative: energy removed)
  global_freq = 1;
  extscalar = 1;
  energy_global_flag = 0;
  dynamic_group_allow = 1;
}

int FixFloeDrag::setmask()
{
  return POST_FORCE | MIN_POST_FORCE;
}

void FixFloeDrag::init()
{
  if (domain->dimension != 2)
    error->all(FLERR, "Fix floe/drag is for 2d floes: use dimension 2");
}

void FixFloeDrag::setup(int vflag)
{
  post_force(vflag);
}

void FixFloeDrag::min_setup(int vflag)
{
  post_force(vflag);
}

void FixFloeDrag::min_post_force(int vflag)
{
  post_force(vflag);
}

void FixFloeDrag::post_force(int /*vflag*/)
{
  double **x = atom->x;
  double **v = atom->v;
  double **f = atom->f;
  double *radius = atom->radius;
  int *mask = atom->mask;
  const int nlocal = atom->nlocal;
  const double prefactor = PI * rho_water * drag_coeff;    // kg m^-3

  double power = 0.0;
  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    const double dvx = v[i][0] - ocean_vx - ocean_shear_rate * (x[i][1] - ocean_shear_y0);
    const double dvy = v[i][1] - ocean_vy;
    const double speed = std::sqrt(dvx * dvx + dvy * dvy);
    const double coeff = prefactor * radius[i] * radius[i] * speed;    // kg s^-1
    const double fx = -coeff * dvx;
    const double fy = -coeff * dvy;
    f[i][0] += fx;
    f[i][1] += fy;
    power += fx * v[i][0] + fy * v[i][1];
  }
  power_local = power;
}

double FixFloeDrag::compute_scalar()
{
  double power_all = 0.0;
  MPI_Allreduce(&power_local, &power_all, 1, MPI_DOUBLE, MPI_SUM, world);
  return power_all;
}
