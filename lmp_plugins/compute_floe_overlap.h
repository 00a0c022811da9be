/* compute floe/overlap: the largest contact overlap of a pack of discs, relative to each
   contact's own floes (for the blow-up guard, inputs/include/guard.lmp).

     compute ID group floe/overlap floor f soft s

   For every touching pair i-j of the group (both floes in it), from the pair neighbour list:
     delta_ij     = r_i + r_j - |x_i - x_j|                          overlap [m], > 0 when touching
     allowance_ij = max(f min(r_i, r_j), s max(r_i, r_j))            healthy overlap of that pair [m]
   The global vector (intensive, 4 values):
     [1] max_ij delta_ij / min(r_i, r_j)     largest overlap in radii of the smaller floe [-]
     [2] max_ij delta_ij / allowance_ij      largest overlap in that pair's allowance [-]
     [3] number of touching pairs            (each pair once across MPI ranks)
     [4] evaluations since the compute was defined (the vector is computed only when a
         command asks for it: the guard's halt check and trace)
   0 when no pair touches. f: overlap fraction of the smaller radius always allowed (keyword
   floor, default 0.05); s: overlap per unit larger radius that a soft contact reaches in a
   healthy flow (keyword soft, default 0). guard.lmp sets s from the contact law: the larger
   of a head-on collision of two floes of the larger radius R at speed v, v sqrt(m_eff / k_n)
   = v sqrt(pi rho h / (2 k_n)) R, and a static force chain carrying n times the load p h 2 R
   of that floe, 2 n p h R / k_n. So a small-small contact gets the tight limit f r_min where
   one between large floes may overlap by s R.

   Cost: one pass over the pair style's half neighbour list (no list of its own, so nothing
   at reneighbouring) and two MPI_Allreduce per evaluation; positions are read only, so evaluating it does not
   change the trajectory. Needs atom_style sphere (radius). */

#ifndef FLOERHEO_COMPUTE_FLOE_OVERLAP_H
#define FLOERHEO_COMPUTE_FLOE_OVERLAP_H

#include "compute.h"

namespace LAMMPS_NS {

class ComputeFloeOverlap : public Compute {
 public:
  ComputeFloeOverlap(class LAMMPS *, int, char **);
  ~ComputeFloeOverlap() override;
  void init() override;
  void compute_vector() override;

 private:
  double floor_fraction;      // allowed overlap per smaller radius [-]
  double soft_per_radius;     // allowed overlap per larger radius [-]
  double evaluations;         // how often compute_vector ran
};

}    // namespace LAMMPS_NS

#endif
