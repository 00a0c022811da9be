/* bond_style floe/joint: a breakable Coulomb joint between two frozen-together floes (2d).

   Two discs i, j (radii R_i, R_j) are joined by a band of thin ice of length L and
   thickness h. The joint's reference state is the configuration at its first force
   evaluation (centre distance r0, bond angle psi0, floe angles phi0_i, phi0_j): a
   joint is unstressed when it forms. The joint point splits r0 in the ratio of the
   radii: arms a_i = r0 R_i / (R_i + R_j), a_j = r0 R_j / (R_i + R_j).

   Displacements (m), with d = x_j - x_i, psi = atan2(d_y, d_x), dpsi = psi - psi0,
   phi_k = floe rotation since the reference (from the bpm/sphere quaternion):
     delta_n = |d| - r0                                        (> 0 opening)
     delta_s = -(a_i sin(phi_i - dpsi) + a_j sin(phi_j - dpsi))  (relative slip at the joint)
   Both vanish under any rigid motion of the pair.

   Tractions (Pa): sigma_n = k_n delta_n (tension > 0), tau = k_s delta_s, k_n and k_s
   in Pa m^-1. Elastic energy (J): U = h L (k_n delta_n^2 + k_s delta_s^2) / 2; forces and
   torques are its exact derivatives, plus a dashpot on the normal and slip rates with
   damping ratio zeta of the pair's reduced mass. L = l_factor * min(d_i, d_j).

   Failure (strength factor s per joint, mean 1; see below):
     Coulomb (with its tension tip): |tau| >= mu (s sigma_t - sigma_n)
     compressive cap:               sigma_n <= -s sigma_c
   A broken joint is removed (bond type 0); the floes then interact through the pair
   style only. Failure modes written per break:
     1 tension      Coulomb, delta_n > 0 and |delta_s| < delta_n
     2 compression  the compressive cap
     3 shear, opening  Coulomb, delta_n > 0 and |delta_s| >= delta_n
     4 shear, closing  Coulomb, delta_n <= 0

   Bending (keyword bending F, default F = 0: off): the joint band also resists the floes'
   relative rotation dphi = (phi_j - phi0_j) - (phi_i - phi0_i), as a beam of width L bends:
   moment M = k_b dphi with k_b = F k_n h L^3 / 12 (N m rad^-1), energy k_b dphi^2 / 2. The
   moment's stress at the band's ends is M (L/2) / I = F k_n (L/2) |dphi| (I = h L^3 / 12 the
   band's second moment of area), so the failure rule reads the edge stresses:
     Coulomb on the most stretched edge: |tau| >= mu (s sigma_t - sigma_n - F k_n (L/2) |dphi|)
     compressive cap on the other edge:  sigma_n - F k_n (L/2) |dphi| <= -s sigma_c
   Without it two discs joined at one point roll on each other freely, which a pack of
   floes frozen along edges of length L cannot do.

   Heterogeneous strength: s is drawn once per joint from a Weibull distribution of
   modulus m scaled to mean 1 (keyword weibull m seed; m = 0: s = 1), from a hash of the
   two floe ids, so it does not depend on the number of MPI ranks.

   Syntax:
     bond_style floe/joint [weibull m seed] [bending F] [breaks FILE]
     bond_coeff T k_n k_s sigma_t sigma_c mu h l_factor zeta
   Needs atom_style bpm/sphere (the quaternion gives each floe's angle), dimension 2 and
   newton_bond on (each joint lives on one floe, so breaking changes one bond list).
   FILE gets one line per broken joint: step time x y psi_deg delta_n delta_s sigma_n tau
   strength mode energy_J id_i id_j (one file per MPI rank, suffix .<rank>, when nprocs > 1).
*/

#ifndef FLOERHEO_BOND_FLOE_JOINT_H
#define FLOERHEO_BOND_FLOE_JOINT_H

#include "bond.h"

#include <cstdio>
#include <string>

namespace LAMMPS_NS {

class BondFloeJoint : public Bond {
 public:
  BondFloeJoint(class LAMMPS *);
  ~BondFloeJoint() override;
  void compute(int, int) override;
  void settings(int, char **) override;
  void coeff(int, char **) override;
  void init_style() override;
  double equilibrium_distance(int) override;
  void write_restart(FILE *) override;
  void read_restart(FILE *) override;
  double single(int, double, int, int, double &) override;
  void *extract(const char *, int &) override;

  // values stored per joint in the per-atom array of the floe that owns the joint
  static constexpr int NREF = 5;    // r0 (m), psi0, phi0_i, phi0_j (rad), strength factor

 private:
  double *k_n, *k_s, *sigma_t, *sigma_c, *mu, *thick, *l_factor, *zeta;
  double weibull_m;
  double bending;        // F: the share of the band's bending stiffness k_n h L^3 / 12 (0: none)
  int weibull_seed;
  std::string breaks_path;
  FILE *breaks_fp;
  int ref_index;        // darray index of the per-joint reference values
  double broken_energy;  // elastic energy released by breaks on this rank (J)

  void allocate();
  double *joint_ref(int i1, int i2);
  double strength_factor(tagint a, tagint b) const;
  void record_break(int i1, int i2, double psi, double dn, double ds, double sn, double tau,
                    double s, int mode, double energy);
};

}    // namespace LAMMPS_NS

#endif
