#pragma once

#include <modules/geometry/synthetic_aaa.h>
#include <modules/geometry/triangle_surface.h>

#include <string>

namespace evar
{
  /** How write_synthetic_vessel_files() writes the files. */
  struct VesselExportOptions
  {
    /**
     * Every surface vertex is moved by a random vector of length up to this,
     * uniform in direction and in length (mm; 0: none), to imitate
     * segmentation noise; the same vertex moves the same way in every
     * triangle, so the surfaces stay closed.
     */
    double noise = 0.;
    /** Seed of the noise (std::mt19937_64, platform-independent mapping). */
    unsigned int seed = 1;
    /** Voxel size of the Hounsfield volume (mm, isotropic). */
    double voxel_size = 1.;
    /** The volume covers the vessel's bounding box enlarged by this on each
     * side (mm). */
    double margin = 2.;
    /** Binary (STL, VTK) or ASCII files. */
    bool binary = true;
  };

  /**
   * The closed-form files a clinical user would bring for the synthetic AAA
   * (the inputs of SurfaceVessel), written into @p directory:
   * lumen.stl (ILT luminal nodes on rings with ILT, wall luminal nodes
   * elsewhere, two triangles per ring quad; open at the two ends),
   * outer.stl (abluminal nodes), centreline.csv (Centreline::write_csv(),
   * one point per ring) and hounsfield.vtk (the model's Hounsfield field
   * sampled on a regular grid, VTK STRUCTURED_POINTS). Rebuilding from them
   * with the same ring spacing and circumferential count gives the
   * synthetic mesh back up to the wall offset (round trip test).
   */
  void
  write_synthetic_vessel_files(
    const SyntheticAAA        &model,
    const std::string         &directory,
    const VesselExportOptions &options = VesselExportOptions());

  /** The lumen and outer surfaces of write_synthetic_vessel_files(), without
   * noise. */
  std::pair<TriangleSurface, TriangleSurface>
  synthetic_vessel_surfaces(const SyntheticAAA &model);
} // namespace evar
