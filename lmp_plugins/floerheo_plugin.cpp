/* Registration of the floerheo LAMMPS styles (one entry per style).

   The LAMMPS wheel does not ship lammpsplugin.h, so the registration struct
   is declared here with the layout documented in the LAMMPS manual
   ("Writing plugins"); the version string comes from the wheel (CMakeLists.txt). */

#include "bond_floe_joint.h"
#include "compute_floe_contact_sums.h"
#include "compute_floe_layer_sums.h"
#include "compute_floe_overlap.h"
#include "fix_floe_drag.h"
#include "fix_floe_nve2d.h"
#include "fix_floe_plate.h"
#include "fix_floe_remap_y.h"
#include "pair_floe2d.h"

using namespace LAMMPS_NS;

extern "C" {
typedef void *(lammpsplugin_factory1)(void *);
typedef void *(lammpsplugin_factory2)(void *, int, char **);
typedef void(lammpsplugin_factory3)(void *, int, char **);

typedef struct {
  const char *version;
  const char *style;
  const char *name;
  const char *info;
  const char *author;
  union {
    lammpsplugin_factory1 *v1;
    lammpsplugin_factory2 *v2;
    lammpsplugin_factory3 *v3;
  } creator;
  void *handle;
} lammpsplugin_t;

typedef void (*lammpsplugin_regfunc)(lammpsplugin_t *, void *);
}

static Fix *floe_drag_creator(LAMMPS *lmp, int argc, char **argv)
{
  return new FixFloeDrag(lmp, argc, argv);
}

static Fix *floe_remap_y_creator(LAMMPS *lmp, int argc, char **argv)
{
  return new FixFloeRemapY(lmp, argc, argv);
}

static Fix *floe_nve2d_creator(LAMMPS *lmp, int argc, char **argv)
{
  return new FixFloeNVE2d(lmp, argc, argv);
}

static Fix *floe_plate_creator(LAMMPS *lmp, int argc, char **argv)
{
  return new FixFloePlate(lmp, argc, argv);
}

static Compute *floe_overlap_creator(LAMMPS *lmp, int argc, char **argv)
{
  return new ComputeFloeOverlap(lmp, argc, argv);
}

static Compute *floe_contact_sums_creator(LAMMPS *lmp, int argc, char **argv)
{
  return new ComputeFloeContactSums(lmp, argc, argv);
}

static Compute *floe_layer_sums_creator(LAMMPS *lmp, int argc, char **argv)
{
  return new ComputeFloeLayerSums(lmp, argc, argv);
}

static Pair *floe2d_creator(LAMMPS *lmp)
{
  return new PairFloe2d(lmp);
}

static Bond *floe_joint_creator(LAMMPS *lmp)
{
  return new BondFloeJoint(lmp);
}

extern "C" void lammpsplugin_init(void *lmp, void *handle, void *regfunc)
{
  auto register_plugin = (lammpsplugin_regfunc) regfunc;
  lammpsplugin_t plugin;

  plugin.version = FLOERHEO_LAMMPS_VERSION;
  plugin.style = "fix";
  plugin.name = "floe/drag";
  plugin.info = "floerheo quadratic ice-ocean drag on floes";
  plugin.author = "floerheo developers";
  plugin.creator.v2 = (lammpsplugin_factory2 *) &floe_drag_creator;
  plugin.handle = handle;
  (*register_plugin)(&plugin, lmp);

  plugin.name = "floe/remap_y";
  plugin.info = "floerheo affine x2 remap of floes with a changing box height (Lees-Edwards cell)";
  plugin.creator.v2 = (lammpsplugin_factory2 *) &floe_remap_y_creator;
  (*register_plugin)(&plugin, lmp);

  plugin.name = "floe/nve2d";
  plugin.info = "floerheo in-plane velocity-Verlet of floes as discs (nve/sphere disc, 2d only)";
  plugin.creator.v2 = (lammpsplugin_factory2 *) &floe_nve2d_creator;
  (*register_plugin)(&plugin, lmp);

  plugin.name = "floe/plate";
  plugin.info = "floerheo top plate: floes translating as one body in the plane (fix rigid single, no spin)";
  plugin.creator.v2 = (lammpsplugin_factory2 *) &floe_plate_creator;
  (*register_plugin)(&plugin, lmp);

  plugin.style = "pair";
  plugin.name = "floe2d";
  plugin.info = "floerheo 2d floe contact law (pair_style granular's hooke + linear_history, in-plane)";
  plugin.creator.v1 = (lammpsplugin_factory1 *) &floe2d_creator;
  (*register_plugin)(&plugin, lmp);

  plugin.style = "bond";
  plugin.name = "floe/joint";
  plugin.info = "floerheo breakable Coulomb joint between frozen-together floes";
  plugin.creator.v1 = (lammpsplugin_factory1 *) &floe_joint_creator;
  (*register_plugin)(&plugin, lmp);

  plugin.style = "compute";
  plugin.name = "floe/overlap";
  plugin.info = "floerheo largest contact overlap per smaller radius and per pair allowance (blow-up guard)";
  plugin.creator.v2 = (lammpsplugin_factory2 *) &floe_overlap_creator;
  (*register_plugin)(&plugin, lmp);

  plugin.style = "compute";
  plugin.name = "floe/contact_sums";
  plugin.info = "floerheo contact stress sums (both off-diagonals) and contact lines of the wall cell's layer";
  plugin.creator.v2 = (lammpsplugin_factory2 *) &floe_contact_sums_creator;
  (*register_plugin)(&plugin, lmp);

  plugin.name = "floe/layer_sums";
  plugin.info = "floerheo per-frame floe sums of the wall cell's layer (in-situ mass, momentum, spin, drag, strip area, bins)";
  plugin.creator.v2 = (lammpsplugin_factory2 *) &floe_layer_sums_creator;
  (*register_plugin)(&plugin, lmp);
}
