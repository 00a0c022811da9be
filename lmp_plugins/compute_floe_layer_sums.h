/* compute floe/layer_sums: the wall cell's per-frame sums over floes for the in-situ reduction
   (floerheo/insitu.py), in one pass over the floes instead of two dozen atom-style variables.

   compute ID group floe/layer_sums y_frozen Y0 shift V_SHIFT thick V_THICK lines V_LO V_HI &
           top GROUP drag RHO_W CDW UX UY [bins N]

   Heights above the frozen line: z = y - Y0 - shift [m], shift, thick, z_lo and z_hi the values
   of the equal-style variables V_SHIFT (the frozen bottom's x2 displacement), V_THICK (the
   layer's height), V_LO and V_HI (the contact lines), evaluated once per call; H = z_hi - z_lo.
   r the floe radius, m its mass, (v_x, v_y) its velocity, omega its spin.

   Global vector of 9 values (without bins):
     1-5  sum over the group of m, m z, m z^2, m v_x, m z v_x
     6    sum over the group of m r^2 omega^2 / 2 (M Omega^2 with M = m r^2 / 2)
     7    sum over the group of D_x s(z), D_x = -pi r^2 RHO_W CDW |v - u| (v_x - UX) the x1
          ice-ocean drag [N] and s(z) = clip(z - z_lo, 0, H) / H its share at the floe's height
     8    sum over the floes of GROUP of D_x
     9    sum over all floes of the disc area between z_lo and z_hi [m^2]:
          r^2 (asin(t_hi / r) - asin(t_lo / r)) + t_hi sqrt(r^2 - t_hi^2) - t_lo sqrt(r^2 - t_lo^2),
          t = clip(z_line - z, -r, r)
   Global array of N rows (bins N), the group's floes in bin 1 + floor(N z / thick) (z <= 0 in the
   first, z >= thick in the last), 11 columns per bin: sums of 1, m, m v_x, m v_y, m v_x^2,
   m v_y^2, m v_x v_y, v_x, v_y, v_x^2, v_y^2.

   Each value is the same expression, in the same order, as the atom-style variables it replaces
   (tests/decks/layer_sums_variables.lmp; tests/test_compute_floe_layer_sums.py: equal to 1e-13).
*/

#ifndef FLOERHEO_COMPUTE_FLOE_LAYER_SUMS_H
#define FLOERHEO_COMPUTE_FLOE_LAYER_SUMS_H

#include "compute.h"

namespace LAMMPS_NS {

class ComputeFloeLayerSums : public Compute {
 public:
  ComputeFloeLayerSums(class LAMMPS *, int, char **);
  ~ComputeFloeLayerSums() override;
  void init() override;
  void compute_vector() override;
  void compute_array() override;

 private:
  static constexpr int NVALUES = 9;
  static constexpr int NBIN_VALUES = 11;
  double y_frozen;
  char *var_names[4];    // shift, thick, z_lo, z_hi
  int var_index[4];
  int top_groupbit;
  double rho_water, drag_coeff, ocean_ux, ocean_uy;
  int n_bins;
  double *bin_local;     // n_bins x NBIN_VALUES, this rank's sums
  void geometry(double *shift, double *thick, double *z_lo, double *z_hi);
};

}    // namespace LAMMPS_NS

#endif
