/* fix floe/plate: the shear cell's top plate, floes that move together as one body
   translating in the plane, without rotation.

   fix ID group floe/plate [force FX FY]
   fix_modify ID force FX FY

   The same motion as fix rigid single with "force * on on off torque * off off off": every
   floe of the group has the plate's velocity V, V changes by the sum of the forces on them,
   M dV/dt = sum_i f_i (velocity Verlet, half steps as fix rigid), their spins are held at 0
   and the torques on them do nothing. The body is a translation only, so the floes are
   moved by dt V each step: no body frame, no image flags, no per-floe displacements to keep
   (fix rigid evaluates those for all floes of the run each half step).

   For pair_style floe2d the plate is one body (pair_style granular looks for fix rigid's rigid_flag
   only; the deck gives it fix rigid): extract("body") gives 0 for a
   floe of the plate and -1 otherwise, extract("masstotal") its mass M [kg], so that a contact
   with a plate floe has the effective mass of the whole plate, as with fix rigid.

   force FX FY: an external force on each floe of the plate [N], added to its floes' forces after
   the pair and the other force fixes (what fix addforce FX FY 0 on the group would add, without
   its pass over every floe of the run); fix_modify changes it between runs (default 0 0).

   Needs dimension 2 and atom_style sphere (rmass, omega). Define it after the fixes whose
   forces it should sum (as fix rigid): it sums them in final_integrate.
*/

#ifndef FLOERHEO_FIX_FLOE_PLATE_H
#define FLOERHEO_FIX_FLOE_PLATE_H

#include "fix.h"

namespace LAMMPS_NS {

class FixFloePlate : public Fix {
 public:
  FixFloePlate(class LAMMPS *, int, char **);
  ~FixFloePlate() override;
  int setmask() override;
  void init() override;
  void setup(int) override;
  void setup_post_neighbor() override;
  void post_neighbor() override;
  void initial_integrate(int) override;
  void post_force(int) override;
  void final_integrate() override;
  int modify_param(int, char **) override;
  void reset_dt() override;
  void *extract(const char *, int &) override;
  double memory_usage() override;

 private:
  double dtv, dtf;            // dt and dt / 2 [s]
  double mass_total;          // M [kg]
  double velocity[2];         // V [m/s]
  double plate_force[2];      // sum of the forces on the plate floes, last evaluation [N]
  double floe_force[2];       // external force on each plate floe (keyword force) [N]
  int *body;                  // 0 for a local plate floe, -1 otherwise (extract "body")
  int nmax;
  int *floes;                 // local indices of the plate's floes, set per neighbour build
  int nfloes;
  void sum_forces();
  void set_floe_force(int, char **);
  void set_velocities();
  void update_body();
};

}    // namespace LAMMPS_NS

#endif
