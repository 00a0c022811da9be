/* compute floe/contact_sums: see compute_floe_contact_sums.h. */

#include "compute_floe_contact_sums.h"

#include "atom.h"
#include "error.h"
#include "modify.h"
#include "update.h"
#include "utils.h"

#include <cstring>
#include <mpi.h>

using namespace LAMMPS_NS;

ComputeFloeContactSums::ComputeFloeContactSums(LAMMPS *lmp, int narg, char **arg) :
    Compute(lmp, narg, arg), id_ids(nullptr), id_forces(nullptr), c_ids(nullptr), c_forces(nullptr),
    layer_type(2), below_type(1), above_type(3)
{
  if (narg < 5 || (narg - 5) % 2)
    error->all(FLERR, "Illegal compute floe/contact_sums command: compute ID group floe/contact_sums "
               "IDS FORCES [layer T] [below T] [above T]");
  id_ids = utils::strdup(arg[3]);
  id_forces = utils::strdup(arg[4]);
  for (int iarg = 5; iarg < narg; iarg += 2) {
    int value = utils::inumeric(FLERR, arg[iarg + 1], false, lmp);
    if (strcmp(arg[iarg], "layer") == 0) layer_type = value;
    else if (strcmp(arg[iarg], "below") == 0) below_type = value;
    else if (strcmp(arg[iarg], "above") == 0) above_type = value;
    else error->all(FLERR, "Illegal compute floe/contact_sums keyword {}", arg[iarg]);
  }
  vector_flag = 1;
  size_vector = NVALUES;
  extvector = 0;
  vector = new double[NVALUES];
}

ComputeFloeContactSums::~ComputeFloeContactSums()
{
  delete[] id_ids;
  delete[] id_forces;
  delete[] vector;
}

void ComputeFloeContactSums::init()
{
  c_ids = modify->get_compute_by_id(id_ids);
  c_forces = modify->get_compute_by_id(id_forces);
  if (!c_ids || !c_forces) error->all(FLERR, "compute floe/contact_sums: no compute {} or {}", id_ids, id_forces);
  if (!c_ids->local_flag || c_ids->size_local_cols != 4)
    error->all(FLERR, "compute floe/contact_sums: {} must be a local compute of 4 columns "
               "(property/local patom1 patom2 ptype1 ptype2)", id_ids);
  if (!c_forces->local_flag || c_forces->size_local_cols != 6)
    error->all(FLERR, "compute floe/contact_sums: {} must be a local compute of 6 columns "
               "(pair/local fx fy p1 p2 p10 p11)", id_forces);
}

void ComputeFloeContactSums::compute_vector()
{
  invoked_vector = update->ntimestep;
  if (c_ids->invoked_local != update->ntimestep) c_ids->compute_local();
  if (c_forces->invoked_local != update->ntimestep) c_forces->compute_local();
  if (c_ids->size_local_rows != c_forces->size_local_rows)
    error->one(FLERR, "compute floe/contact_sums: {} and {} hold different contacts", id_ids, id_forces);

  double local[NVALUES] = {0.0};
  double **ids = c_ids->array_local, **f = c_forces->array_local, **x = atom->x;
  for (int n = 0; n < c_ids->size_local_rows; n++) {
    const int ti = static_cast<int>(ids[n][2]), tj = static_cast<int>(ids[n][3]);
    const double w = 0.5 * ((ti == layer_type) + (tj == layer_type));
    const double force[2] = {f[n][0] + f[n][2], f[n][1] + f[n][3]};
    const double branch[2] = {-f[n][4], -f[n][5]};
    for (int a = 0; a < 2; a++)
      for (int b = 0; b < 2; b++) local[2 * a + b] += w * force[a] * branch[b];
    local[8] += w * sqrt(branch[0] * branch[0] + branch[1] * branch[1]);
    local[9] += w;
    // Contacts through the layer's lower or upper boundary: x2 force on the layer floe, and
    // its moment about x2 = 0 at the branch vector's midpoint.
    for (int side = 0; side < 2; side++) {
      const int other = side ? above_type : below_type;
      if (!((ti == layer_type && tj == other) || (tj == layer_type && ti == other))) continue;
      const int i = atom->map(static_cast<tagint>(ids[n][0]));
      if (i < 0) error->one(FLERR, "compute floe/contact_sums: floe {} of a contact is not on this rank",
                            static_cast<tagint>(ids[n][0]));
      const double on_layer = ti == layer_type ? force[1] : -force[1];
      local[4 + 2 * side] += on_layer;
      local[5 + 2 * side] += on_layer * (x[i][1] - 0.5 * f[n][5]);
    }
  }
  MPI_Allreduce(local, vector, NVALUES, MPI_DOUBLE, MPI_SUM, world);
}
