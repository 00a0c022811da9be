/* compute floe/layer_sums: see compute_floe_layer_sums.h. */

#include "compute_floe_layer_sums.h"

#include "atom.h"
#include "error.h"
#include "group.h"
#include "input.h"
#include "memory.h"
#include "update.h"
#include "utils.h"
#include "variable.h"

#include <cmath>
#include <cstring>
#include <mpi.h>

using namespace LAMMPS_NS;

static constexpr double PI = 3.14159265358979323846;    // as LAMMPS's PI in variables
static const char *USAGE = "compute ID group floe/layer_sums y_frozen Y0 shift V thick V lines V_LO V_HI "
                           "top GROUP drag RHO_W CDW UX UY [bins N]";

ComputeFloeLayerSums::ComputeFloeLayerSums(LAMMPS *lmp, int narg, char **arg) :
    Compute(lmp, narg, arg), y_frozen(0.0), var_names{nullptr, nullptr, nullptr, nullptr},
    var_index{-1, -1, -1, -1}, top_groupbit(0), rho_water(0.0), drag_coeff(0.0), ocean_ux(0.0), ocean_uy(0.0),
    n_bins(0), bin_local(nullptr)
{
  int seen = 0;
  int iarg = 3;
  auto need = [&](int n, const char *key) {
    if (iarg + n >= narg) error->all(FLERR, "compute floe/layer_sums {}: missing values ({})", key, USAGE);
  };
  while (iarg < narg) {
    const char *key = arg[iarg];
    if (strcmp(key, "y_frozen") == 0) {
      need(1, key);
      y_frozen = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      seen |= 1;
      iarg += 2;
    } else if (strcmp(key, "shift") == 0 || strcmp(key, "thick") == 0) {
      need(1, key);
      var_names[strcmp(key, "shift") == 0 ? 0 : 1] = utils::strdup(arg[iarg + 1]);
      seen |= strcmp(key, "shift") == 0 ? 2 : 4;
      iarg += 2;
    } else if (strcmp(key, "lines") == 0) {
      need(2, key);
      var_names[2] = utils::strdup(arg[iarg + 1]);
      var_names[3] = utils::strdup(arg[iarg + 2]);
      seen |= 8;
      iarg += 3;
    } else if (strcmp(key, "top") == 0) {
      need(1, key);
      const int igroup_top = group->find(arg[iarg + 1]);
      if (igroup_top < 0) error->all(FLERR, "compute floe/layer_sums: no group {}", arg[iarg + 1]);
      top_groupbit = group->bitmask[igroup_top];
      seen |= 16;
      iarg += 2;
    } else if (strcmp(key, "drag") == 0) {
      need(4, key);
      rho_water = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      drag_coeff = utils::numeric(FLERR, arg[iarg + 2], false, lmp);
      ocean_ux = utils::numeric(FLERR, arg[iarg + 3], false, lmp);
      ocean_uy = utils::numeric(FLERR, arg[iarg + 4], false, lmp);
      seen |= 32;
      iarg += 5;
    } else if (strcmp(key, "bins") == 0) {
      need(1, key);
      n_bins = utils::inumeric(FLERR, arg[iarg + 1], false, lmp);
      if (n_bins < 1) error->all(FLERR, "compute floe/layer_sums: bins must be >= 1, got {}", n_bins);
      iarg += 2;
    } else {
      error->all(FLERR, "compute floe/layer_sums: unknown keyword {} ({})", key, USAGE);
    }
  }
  if (seen != 63) error->all(FLERR, "compute floe/layer_sums: every keyword but bins is needed ({})", USAGE);
  if (!atom->radius_flag || !atom->rmass_flag || !atom->omega_flag)
    error->all(FLERR, "compute floe/layer_sums needs atom_style sphere (radius, rmass, omega)");
  extscalar = 0;
  if (n_bins) {
    array_flag = 1;
    size_array_rows = n_bins;
    size_array_cols = NBIN_VALUES;
    extarray = 0;
    memory->create(array, n_bins, NBIN_VALUES, "floe/layer_sums:array");
    memory->create(bin_local, n_bins * NBIN_VALUES, "floe/layer_sums:bin_local");
  } else {
    vector_flag = 1;
    size_vector = NVALUES;
    extvector = 0;
    vector = new double[NVALUES];
  }
}

ComputeFloeLayerSums::~ComputeFloeLayerSums()
{
  for (auto &name : var_names) delete[] name;
  delete[] vector;
  memory->destroy(array);
  memory->destroy(bin_local);
}

void ComputeFloeLayerSums::init()
{
  for (int k = 0; k < 4; k++) {
    var_index[k] = input->variable->find(var_names[k]);
    if (var_index[k] < 0) error->all(FLERR, "compute floe/layer_sums: no variable {}", var_names[k]);
    if (!input->variable->equalstyle(var_index[k]))
      error->all(FLERR, "compute floe/layer_sums: variable {} is not equal-style", var_names[k]);
  }
}

void ComputeFloeLayerSums::geometry(double *shift, double *thick, double *z_lo, double *z_hi)
{
  *shift = input->variable->compute_equal(var_index[0]);
  *thick = input->variable->compute_equal(var_index[1]);
  *z_lo = input->variable->compute_equal(var_index[2]);
  *z_hi = input->variable->compute_equal(var_index[3]);
}

// clip(line - z, -r, r), as the deck's ternary
static inline double clipped(double line_minus_z, double r)
{
  return line_minus_z > r ? r : (line_minus_z < -r ? -r : line_minus_z);
}

void ComputeFloeLayerSums::compute_vector()
{
  invoked_vector = update->ntimestep;
  double shift, thick, z_lo, z_hi;
  geometry(&shift, &thick, &z_lo, &z_hi);
  const double h_k = z_hi - z_lo;

  double **x = atom->x, **v = atom->v, **omega = atom->omega;
  const double *radius = atom->radius, *rmass = atom->rmass;
  const int *mask = atom->mask;
  double local[NVALUES] = {0.0};
  for (int i = 0; i < atom->nlocal; i++) {
    const double z = x[i][1] - y_frozen - shift;
    const double r = radius[i], m = rmass[i], vx = v[i][0], vy = v[i][1];
    const bool in_layer = mask[i] & groupbit, on_top = mask[i] & top_groupbit;
    double drag_x = 0.0;
    if (in_layer || on_top) {    // the frozen bottom has no drag to sum
      const double dux = vx - ocean_ux, duy = vy - ocean_uy;
      drag_x = -PI * (r * r) * rho_water * drag_coeff * sqrt(dux * dux + duy * duy) * dux;
    }
    if (in_layer) {
      local[0] += m;
      local[1] += m * z;
      local[2] += m * z * z;
      local[3] += m * vx;
      local[4] += m * z * vx;
      local[5] += 0.5 * m * (r * r) * (omega[i][2] * omega[i][2]);
      const double above = z - z_lo;
      const double share = (above < 0 ? 0.0 : (above > h_k ? h_k : above)) / h_k;
      local[6] += drag_x * share;
    }
    if (on_top) local[7] += drag_x;
    const double t_hi = clipped(z_hi - z, r), t_lo = clipped(z_lo - z, r);
    local[8] += (r * r) * (asin(t_hi / r) - asin(t_lo / r)) + t_hi * sqrt((r * r) - (t_hi * t_hi)) -
        t_lo * sqrt((r * r) - (t_lo * t_lo));
  }
  // one reduction per value, as compute reduce sums each of its values
  MPI_Allreduce(local, vector, NVALUES, MPI_DOUBLE, MPI_SUM, world);
}

void ComputeFloeLayerSums::compute_array()
{
  invoked_array = update->ntimestep;
  double shift, thick, z_lo, z_hi;
  geometry(&shift, &thick, &z_lo, &z_hi);

  double **x = atom->x, **v = atom->v;
  const double *rmass = atom->rmass;
  const int *mask = atom->mask;
  for (int k = 0; k < n_bins * NBIN_VALUES; k++) bin_local[k] = 0.0;
  for (int i = 0; i < atom->nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    const double z = x[i][1] - y_frozen - shift;
    const int bin = z <= 0 ? 0 : (z >= thick ? n_bins - 1 : static_cast<int>(floor(n_bins * z / thick)));
    if (bin >= n_bins) continue;    // z a hair below thick rounding up: outside, as chunk/atom's "limit N exact"
    const double m = rmass[i], vx = v[i][0], vy = v[i][1];
    double *b = &bin_local[bin * NBIN_VALUES];
    b[0] += 1.0;
    b[1] += m;
    b[2] += m * vx;
    b[3] += m * vy;
    b[4] += m * vx * vx;
    b[5] += m * vy * vy;
    b[6] += m * vx * vy;
    b[7] += vx;
    b[8] += vy;
    b[9] += vx * vx;
    b[10] += vy * vy;
  }
  MPI_Allreduce(bin_local, &array[0][0], n_bins * NBIN_VALUES, MPI_DOUBLE, MPI_SUM, world);
}
