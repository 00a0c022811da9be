/* pair_style floe2d: the floerheo contact law for discs in a plane, in one loop.

   The same law as
     pair_style granular
     pair_coeff * * hooke k_n e_n tangential linear_history k_t x_gamma_t mu_g damping coeff_restitution
   (inputs/include/floe_contact.lmp): linear normal spring, a dashpot from the restitution
   coefficient (or mass_velocity), a tangential spring with history, tangential damping and
   the Coulomb cap; no rolling or twisting resistance. pair_coeff takes the same words, so a
   deck switches engines by the pair_style line only.

   What it saves against pair_style granular: every vector is in the x-y plane (2 components,
   a torque about z only), the law is inlined instead of dispatched through sub-model objects,
   and the history is 2 values a contact. The tangential history lives in LAMMPS's own
   fix NEIGH_HISTORY, as for the granular styles: restarts, atom migration and
   `neighbor multi` carry it unchanged. single() returns the same extra values at the same
   positions as pair_style granular (p1-p3 tangential force, p10-p12 separation), so
   `compute pair/local fx fy p1 p2 p10 p11 cutoff radius` reads the same columns; the virial
   is tallied per contact for `compute stress/atom` and `compute pressure`. */

#ifndef FLOERHEO_PAIR_FLOE2D_H
#define FLOERHEO_PAIR_FLOE2D_H

#include "pair.h"

namespace LAMMPS_NS {

class PairFloe2d : public Pair {
 public:
  PairFloe2d(class LAMMPS *);
  ~PairFloe2d() override;
  void compute(int, int) override;
  void settings(int, char **) override;
  void coeff(int, char **) override;
  void init_style() override;
  double init_one(int, int) override;
  void write_restart(FILE *) override;
  void read_restart(FILE *) override;
  void write_restart_settings(FILE *) override;
  void read_restart_settings(FILE *) override;
  double single(int, int, int, int, double, double, double, double &) override;
  int pack_forward_comm(int, int *, double *, int, int *) override;
  void unpack_forward_comm(int, int, double *) override;
  double memory_usage() override;

  // One type pair's law [SI units].
  struct Law {
    double k_n;      // normal stiffness [N/m]
    double e_n;      // coeff_restitution: restitution; mass_velocity: eta_n / m_eff [1/s]
    double k_t;      // tangential stiffness [N/m]
    double x_gamma;  // tangential / normal damping
    double mu;       // Coulomb friction coefficient
    int mass_velocity;  // 0: coeff_restitution damping, 1: mass_velocity
    double damp;     // coeff_restitution: eta_n = damp sqrt(m_eff k_n); mass_velocity: e_n
  };

 protected:
  static constexpr int NHISTORY = 2;    // tangential spring displacement (x, y) [m]
  Law **law;
  double cut_global;                    // > 0: a cutoff given to pair_style [m]
  class Fix *fix_history;               // fix NEIGH_HISTORY holding the spring displacements
  class Fix *fix_rigid;                 // rigid bodies: m_eff uses the body's mass
  int freeze_group_bit;                 // frozen floes: m_eff is the other floe's mass
  double *mass_contact;                 // per floe (and ghost): its mass in m_eff, the body's for a
                                        // floe of a rigid body, minus its own for a frozen one [kg]
  int nmax_contact;
  double *maxrad_dynamic, *maxrad_frozen;  // largest radius per type [m]
  int neighprev;                        // where single() found the last partner
  int layout_checked;

  void allocate();
  void update_contact_masses();
  double effective_mass(int, int) const;
  // One contact's forces [N] and torques about z [N m].
  struct ContactForce {
    double f_n;          // normal force, positive when repulsive
    double nx, ny;       // unit normal from j to i
    double fs[2];        // tangential force on i
    double torque_i, torque_j;
  };
  // The law for one touching pair (x_i - x_j = dx, dy); the spring displacement `history`
  // is advanced when update_history is set.
  ContactForce contact(int i, int j, const Law &c, double dx, double dy, double rsq, double radsum,
                       double *history, bool update_history) const;
  void check_history_layout();
};

}    // namespace LAMMPS_NS

#endif
