/* fix floe/nve2d: velocity-Verlet integration of floes as discs in the plane.

   fix ID group floe/nve2d

   The same update as fix nve/sphere disc (positions, velocities and the spin omega_z of
   discs of moment of inertia m r^2 / 2), for a 2d run whose forces and torques have no
   out-of-plane part (pair_style floe2d): only x, y, v_x, v_y and omega_z are advanced, and
   each floe's factors dt / (2 m) and dt / (2 I) are computed once per neighbour-list build
   (floes change rank or order only then) instead of at every half step. The factors are
   the very expressions nve/sphere evaluates each step, so the trajectory is the same to the
   last bit as with nve/sphere disc when the out-of-plane parts are zero.

   Needs dimension 2 and atom_style sphere (radius, rmass, omega, torque).
*/

#ifndef FLOERHEO_FIX_FLOE_NVE2D_H
#define FLOERHEO_FIX_FLOE_NVE2D_H

#include "fix.h"

namespace LAMMPS_NS {

class FixFloeNVE2d : public Fix {
 public:
  FixFloeNVE2d(class LAMMPS *, int, char **);
  ~FixFloeNVE2d() override;
  int setmask() override;
  void init() override;
  void setup_post_neighbor() override;
  void post_neighbor() override;
  void initial_integrate(int) override;
  void final_integrate() override;
  void reset_dt() override;
  double memory_usage() override;

 private:
  double dtv, dtf;        // dt and dt / 2 [s] (force->ftm2v is 1 in SI units)
  int *floes;                      // local indices of the group's floes, per neighbour build
  int nfloes;
  double *half_dt_over_mass;       // dt / (2 m) of floes[k] [s kg^-1]
  double *half_dt_over_inertia;    // dt / (2 I), I = m r^2 / 2 [s kg^-1 m^-2]
  int nmax;
  void update_factors();
};

}    // namespace LAMMPS_NS

#endif
