/* compute floe/overlap: see compute_floe_overlap.h for the formulas and arguments. */

#include "compute_floe_overlap.h"

#include "atom.h"
#include "error.h"
#include "force.h"
#include "neigh_list.h"
#include "pair.h"
#include "update.h"
#include "utils.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <mpi.h>

using namespace LAMMPS_NS;

static constexpr int NVALUES = 4;

ComputeFloeOverlap::ComputeFloeOverlap(LAMMPS *lmp, int narg, char **arg) :
    Compute(lmp, narg, arg), floor_fraction(0.05), soft_per_radius(0.0), evaluations(0.0)
{
  if (!atom->radius_flag) error->all(FLERR, "Compute floe/overlap requires atom attribute radius");

  int iarg = 3;
  while (iarg < narg) {
    if (strcmp(arg[iarg], "floor") == 0) {
      if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, "compute floe/overlap floor", error);
      floor_fraction = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (floor_fraction <= 0.0)
        error->all(FLERR, "Compute floe/overlap: floor must be > 0, got {}", floor_fraction);
      iarg += 2;
    } else if (strcmp(arg[iarg], "soft") == 0) {
      if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, "compute floe/overlap soft", error);
      soft_per_radius = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (soft_per_radius < 0.0)
        error->all(FLERR, "Compute floe/overlap: soft must be >= 0, got {}", soft_per_radius);
      iarg += 2;
    } else {
      error->all(FLERR, "Unknown compute floe/overlap keyword: {} (allowed: floor, soft)", arg[iarg]);
    }
  }

  vector_flag = 1;
  size_vector = NVALUES;
  extvector = 0;
  vector = new double[NVALUES];
  for (int k = 0; k < NVALUES; k++) vector[k] = 0.0;
}

ComputeFloeOverlap::~ComputeFloeOverlap()
{
  delete[] vector;
}

void ComputeFloeOverlap::init()
{
  if (force->pair == nullptr) error->all(FLERR, "Compute floe/overlap requires a pair style");
}

void ComputeFloeOverlap::compute_vector()
{
  invoked_vector = update->ntimestep;
  evaluations += 1.0;
  // The pair style's own half list (pair floe2d or granular, size cutoffs r_i + r_j + skin):
  // no list of its own to build at reneighbouring, current whenever the forces are.
  const NeighList *list = force->pair->list;
  if (list == nullptr) error->all(FLERR, "Compute floe/overlap: the pair style has no neighbour list yet");

  double **x = atom->x;
  const double *radius = atom->radius;
  const int *mask = atom->mask;
  const tagint *tag = atom->tag;
  const int nlocal = atom->nlocal;
  const int newton_pair = force->newton_pair;

  double local[3] = {0.0, 0.0, 0.0};    // max delta/r_small, max delta/allowance, contacts
  for (int ii = 0; ii < list->inum; ii++) {
    const int i = list->ilist[ii];
    if (!(mask[i] & groupbit)) continue;
    const int *jlist = list->firstneigh[i];
    const int jnum = list->numneigh[i];
    for (int jj = 0; jj < jnum; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      if (!(mask[j] & groupbit)) continue;
      const double dx = x[i][0] - x[j][0];
      const double dy = x[i][1] - x[j][1];
      const double dz = x[i][2] - x[j][2];
      const double radsum = radius[i] + radius[j];
      const double rsq = dx * dx + dy * dy + dz * dz;
      if (rsq >= radsum * radsum) continue;
      const double delta = radsum - sqrt(rsq);
      const double r_small = std::min(radius[i], radius[j]);
      const double r_large = std::max(radius[i], radius[j]);
      const double allowance = std::max(floor_fraction * r_small, soft_per_radius * r_large);
      local[0] = std::max(local[0], delta / r_small);
      local[1] = std::max(local[1], delta / allowance);
      // With newton off a pair with a ghost is listed on both ranks: count it on one.
      if (j < nlocal || newton_pair || tag[i] < tag[j]) local[2] += 1.0;
    }
  }
  double global_max[2];
  MPI_Allreduce(local, global_max, 2, MPI_DOUBLE, MPI_MAX, world);
  double contacts;
  MPI_Allreduce(&local[2], &contacts, 1, MPI_DOUBLE, MPI_SUM, world);
  vector[0] = global_max[0];
  vector[1] = global_max[1];
  vector[2] = contacts;
  vector[3] = evaluations;
}
