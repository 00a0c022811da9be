/* compute floe/contact_sums: the contact sums of the wall cell's sheared layer, per step.

   compute ID group floe/contact_sums IDS FORCES [layer T] [below T] [above T]

   IDS:    a compute property/local with the columns patom1 patom2 ptype1 ptype2
   FORCES: a compute pair/local with the columns fx fy p1 p2 p10 p11 (same cutoff keyword)
   both as the deck's per-contact frames write them; this compute reads their rows, so the
   sums are those of the frames: f = (fx + p1, fy + p2) the force on floe i [N] and
   l = -(p10, p11) = x_j - x_i its branch vector [m].

   Global vector of 10 values (floerheo/insitu.py reads them):
     1-4  S_11, S_12, S_21, S_22 = sum_n w_n f_a l_b [N m], NOT symmetrised (tangential
          forces make S_12 != S_21); w_n = 1 for a contact between two floes of the layer
          type, 1/2 for one through the layer's boundary, 0 otherwise
     5-6  F_bottom [N], Z_bottom [N m]: sum over contacts of a layer floe with a floe of
          the "below" type of the x2 force on the layer floe, and of that force times the
          x2 of the contact (midpoint of the branch vector, absolute x2 [m])
     7-8  F_top, Z_top: the same with the "above" type
   Z / F is the force-weighted height of the layer's contact line (stress.contact_line_heights).
     9-10 L [m], W: sum_n w_n |l_n| and sum_n w_n, so that L / W is the layer's mean branch length,
          the mean distance between the centres of touching floes (stress.branch_length_sums)
*/

#ifndef FLOERHEO_COMPUTE_FLOE_CONTACT_SUMS_H
#define FLOERHEO_COMPUTE_FLOE_CONTACT_SUMS_H

#include "compute.h"

namespace LAMMPS_NS {

class ComputeFloeContactSums : public Compute {
 public:
  ComputeFloeContactSums(class LAMMPS *, int, char **);
  ~ComputeFloeContactSums() override;
  void init() override;
  void compute_vector() override;

 private:
  static constexpr int NVALUES = 10;
  char *id_ids, *id_forces;
  class Compute *c_ids, *c_forces;
  int layer_type, below_type, above_type;
};

}    // namespace LAMMPS_NS

#endif
