/* fix floe/drag: quadratic ice-ocean drag on floes (discs of atom_style sphere).

   F = -pi r^2 rho_w C_dw |u - u_w| (u - u_w)

   r       floe radius (atom->radius) [m]
   rho_w   sea-water density [kg m^-3]           (keyword rho_w, default 1027)
   C_dw    ice-water drag coefficient [-]        (keyword cdw,   default 5e-3)
   u_w     ocean velocity (ux, uy) [m s^-1]      (keyword ocean, default 0 0)
           plus a linear shear profile G (y - y0) in x (keyword shear G y0, default 0 0):
           the mean flow of a sheared cell, so that drag acts on the fluctuations only

   Only the in-plane components are used: the project runs with dimension 2.
*/

#ifndef FLOERHEO_FIX_FLOE_DRAG_H
#define FLOERHEO_FIX_FLOE_DRAG_H

#include "fix.h"

namespace LAMMPS_NS {

class FixFloeDrag : public Fix {
 public:
  FixFloeDrag(class LAMMPS *, int, char **);
  int setmask() override;
  void init() override;
  void setup(int) override;
  void min_setup(int) override;
  void post_force(int) override;
  void min_post_force(int) override;
  double compute_scalar() override;

 private:
  double rho_water;      // kg m^-3
  double drag_coeff;     // dimensionless
  double ocean_vx, ocean_vy;  // m s^-1
  double ocean_shear_rate;    // s^-1
  double ocean_shear_y0;      // m
  double power_local;    // drag power on this rank, last step [W]
};

}    // namespace LAMMPS_NS

#endif
