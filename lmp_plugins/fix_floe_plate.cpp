/* fix floe/plate: see fix_floe_plate.h. */

#include "fix_floe_plate.h"

#include "atom.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "group.h"
#include "memory.h"
#include "update.h"
#include "utils.h"

#include <cstring>
#include <mpi.h>

using namespace LAMMPS_NS;
using namespace FixConst;

FixFloePlate::FixFloePlate(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), dtv(0.0), dtf(0.0), mass_total(0.0), velocity{0.0, 0.0}, plate_force{0.0, 0.0},
    floe_force{0.0, 0.0},
    body(nullptr), nmax(0), floes(nullptr), nfloes(0)
{
  if (narg != 3 && narg != 6)
    error->all(FLERR, "fix floe/plate: expected fix ID group floe/plate [force FX FY]");
  if (narg == 6) set_floe_force(narg - 3, &arg[3]);
  if (domain->dimension != 2) error->all(FLERR, "fix floe/plate needs dimension 2");
  if (!atom->rmass_flag || !atom->omega_flag)
    error->all(FLERR, "fix floe/plate needs atom_style sphere (rmass, omega)");
  // the floe lists are made per neighbour build: a group whose members change between builds
  // (group dynamic) would leave them stale
  if (group->dynamic[igroup]) error->all(FLERR, "fix floe/plate needs a static group, not a dynamic one");
  time_integrate = 1;
}

FixFloePlate::~FixFloePlate()
{
  memory->destroy(body);
  memory->destroy(floes);
}

int FixFloePlate::setmask()
{
  return INITIAL_INTEGRATE | POST_FORCE | FINAL_INTEGRATE | POST_NEIGHBOR;
}

void FixFloePlate::init()
{
  if (utils::strmatch(update->integrate_style, "^respa"))
    error->all(FLERR, "fix floe/plate supports run_style verlet only");
  dtv = update->dt;
  dtf = 0.5 * update->dt * force->ftm2v;
  const double *rmass = atom->rmass;
  const int *mask = atom->mask;
  double local = 0.0;
  for (int i = 0; i < atom->nlocal; i++)
    if (mask[i] & groupbit) local += rmass[i];
  MPI_Allreduce(&local, &mass_total, 1, MPI_DOUBLE, MPI_SUM, world);
  if (mass_total <= 0.0) error->all(FLERR, "fix floe/plate: group {} has no floes", group->names[igroup]);
}

void FixFloePlate::reset_dt()
{
  dtv = update->dt;
  dtf = 0.5 * update->dt * force->ftm2v;
}

/* The plate's velocity from its floes' momenta (all equal after a step of this fix; after
   read_restart or velocity commands, their mass-weighted mean), then every floe set to it. */

void FixFloePlate::setup(int /*vflag*/)
{
  double **v = atom->v;
  const double *rmass = atom->rmass;
  const int *mask = atom->mask;
  double local[2] = {0.0, 0.0};
  for (int i = 0; i < atom->nlocal; i++)
    if (mask[i] & groupbit) {
      local[0] += rmass[i] * v[i][0];
      local[1] += rmass[i] * v[i][1];
    }
  MPI_Allreduce(local, velocity, 2, MPI_DOUBLE, MPI_SUM, world);
  velocity[0] /= mass_total;
  velocity[1] /= mass_total;
  set_velocities();
  // The plate does not spin: its floes' spins are set to 0 here once (only the pair style adds
  // torques to them, and this fix ignores those).
  double **omega = atom->omega;
  for (int i = 0; i < atom->nlocal; i++)
    if (mask[i] & groupbit) omega[i][2] = 0.0;
  post_force(0);
  sum_forces();
}

/* "force FX FY": the external force on each floe of the plate [N] (what fix addforce with
   numbers adds), from the constructor or fix_modify ID force FX FY. */

void FixFloePlate::set_floe_force(int narg, char **arg)
{
  if (narg < 3 || strcmp(arg[0], "force") != 0) error->all(FLERR, "fix floe/plate: expected force FX FY");
  floe_force[0] = utils::numeric(FLERR, arg[1], false, lmp);
  floe_force[1] = utils::numeric(FLERR, arg[2], false, lmp);
}

int FixFloePlate::modify_param(int narg, char **arg)
{
  if (strcmp(arg[0], "force") != 0) return 0;
  set_floe_force(narg, arg);
  return 3;
}

void FixFloePlate::post_force(int /*vflag*/)
{
  if (floe_force[0] == 0.0 && floe_force[1] == 0.0) return;
  double **f = atom->f;
  for (int k = 0; k < nfloes; k++) {
    const int i = floes[k];
    f[i][0] += floe_force[0];
    f[i][1] += floe_force[1];
  }
}

void FixFloePlate::setup_post_neighbor()
{
  update_body();
}

void FixFloePlate::post_neighbor()
{
  update_body();
}

void FixFloePlate::update_body()
{
  if (atom->nmax > nmax) {
    memory->destroy(body);
    memory->destroy(floes);
    nmax = atom->nmax;
    memory->create(body, nmax, "floe/plate:body");
    memory->create(floes, nmax, "floe/plate:floes");
  }
  // the plate's local floes, listed once per neighbour build (atoms move between ranks and are
  // sorted only then): the per-step loops below visit these, not every local floe
  const int *mask = atom->mask;
  nfloes = 0;
  for (int i = 0; i < atom->nlocal; i++) {
    body[i] = (mask[i] & groupbit) ? 0 : -1;
    if (mask[i] & groupbit) floes[nfloes++] = i;
  }
}

void FixFloePlate::sum_forces()
{
  double **f = atom->f;
  double local[2] = {0.0, 0.0};
  for (int k = 0; k < nfloes; k++) {
    const int i = floes[k];
    local[0] += f[i][0];
    local[1] += f[i][1];
  }
  MPI_Allreduce(local, plate_force, 2, MPI_DOUBLE, MPI_SUM, world);
}

void FixFloePlate::set_velocities()
{
  double **v = atom->v;
  for (int k = 0; k < nfloes; k++) {
    const int i = floes[k];
    v[i][0] = velocity[0];
    v[i][1] = velocity[1];
  }
}

void FixFloePlate::initial_integrate(int /*vflag*/)
{
  const double dtfm = dtf / mass_total;
  velocity[0] += dtfm * plate_force[0];
  velocity[1] += dtfm * plate_force[1];
  double **x = atom->x, **v = atom->v;
  const double dx = dtv * velocity[0], dy = dtv * velocity[1];
  for (int k = 0; k < nfloes; k++) {
    const int i = floes[k];
    x[i][0] += dx;
    x[i][1] += dy;
    v[i][0] = velocity[0];
    v[i][1] = velocity[1];
  }
}

void FixFloePlate::final_integrate()
{
  sum_forces();
  const double dtfm = dtf / mass_total;
  velocity[0] += dtfm * plate_force[0];
  velocity[1] += dtfm * plate_force[1];
  set_velocities();
}

void *FixFloePlate::extract(const char *name, int &dim)
{
  if (strcmp(name, "body") == 0) {
    dim = 1;
    return body;
  }
  if (strcmp(name, "masstotal") == 0) {
    dim = 1;
    return &mass_total;
  }
  return nullptr;
}

double FixFloePlate::memory_usage()
{
  return 2.0 * nmax * sizeof(int);
}
