#pragma once

#include <deal.II/base/parameter_handler.h>

#include <modules/geometry/vessel_geometry.h>

#include <string>

namespace evar
{
  /**
   * Vessel body (wall and ILT, METHOD section 1) meshed from what a clinical
   * segmentation gives: the lumen surface and the outer-wall surface (STL,
   * read_stl()), the vessel centreline (CSV, Centreline::read_csv()) and a
   * CT-like volume of Hounsfield values (legacy VTK STRUCTURED_POINTS,
   * ImageHounsfieldField, trilinear) for the calcification law (E21). All
   * lengths in mm.
   *
   * Rings: the centreline (length L_c) is resampled at the arc lengths
   * d + L k / n_s, L = L_c - 2 d, d = 'End inset' (so that no ray grazes the
   * rim of a surface cut open at a vessel end), n_s = ceil(L / 'Axial
   * element size'); the mesh's centreline starts at d, and the landing zones,
   * given along the input centreline, are shifted by -d. Each ring lies in the
   * plane normal to the discrete tangent (E6), in the rotation-minimising frame
   * (n, b) (E7) with the first normal closest to 'First normal hint'. In
   * that plane, from the centreline point c, rays at the angles
   * theta_j = 2 pi j / 'Circumferential elements' (direction
   * cos(theta) n + sin(theta) b) are intersected with both surfaces (a
   * bounding volume hierarchy, SurfaceRayCaster). Only crossings within
   * 'Maximum radius' count; the ray must cross each surface exactly once:
   * an even number of crossings means that c lies outside that surface
   * (the message names the arc length s, the point and the angle), more
   * than one crossing means the cross-section is not star-shaped about c
   * (a fold, a branch, or another part of the vessel within 'Maximum
   * radius').
   *
   * Wall: constant thickness t = 'Wall thickness' inward from the outer
   * surface, as its offset surface: the wall inner node W is the point of
   * the ray, inward from the outer crossing, whose distance from the outer
   * triangle surface (closest point, SurfaceRayCaster::closest_point()) is
   * t (Newton along the ray, safeguarded by bisection). The wall layers lie
   * along the discrete normal nu of the surface W, W + (t l / 'Wall layers')
   * nu (offset_wall_layers(), the synthetic AAA's construction: there W is
   * the analytic luminal surface); the normal of an offset surface is that
   * of the outer surface at the foot point, so the abluminal nodes lie on
   * the outer surface up to the discretisation. (The foot points themselves
   * are not used: where the outer surface is concave as seen from W they
   * jump between facets under round-off.) Both models are measured the same
   * way (mesh_statistics: the distance of each abluminal node from the
   * wall's luminal faces).
   *
   * ILT: a ring has ILT where the lumen crossing L lies inside W (both on
   * the ray) by more
   * than 'ILT minimum thickness' on at least one ray (thinner ILT is below
   * CT resolution and is meshed as wall); on such a ring every ray gets ILT
   * from max(L, W - 'ILT end thickness') to W (the lumen is moved inward
   * where the ILT is thinner, so no ILT cell degenerates), in 'ILT layers'
   * cells. A ring with ILT but no neighbour with ILT gets none. Cells, ids and
   * the ILT end faces are those of the synthetic AAA (build_ring_mesh()), so
   * boundary ids lumen, abluminal, inlet, outlet and body ids wall, ilt are
   * the same. On rings without ILT the lumen surface is not used (the wall's
   * luminal surface is W).
   *
   * Checks (each stops naming the file or parameter and the arc length): both
   * surfaces closed, or open only at the two vessel ends (SurfaceTopology:
   * no edge in more than two triangles, at most two boundary loops, lying
   * near the first and last centreline point); the centreline inside both
   * surfaces; the lumen inside the outer surface; the smallest scaled
   * Jacobian of the mesh at least 'Minimum scaled Jacobian'; the volume
   * covering every mesh vertex.
   *
   * outer_diameters: 2 R of the least-squares circle (fit_rings()) of each
   * ring's abluminal nodes; ilt_relative_depth: RingIltDepth; regions:
   * the landing zones given as parameters; reference_diameter: 'Reference
   * lumen diameter' or, if 0, the mean lumen circle diameter over the
   * proximal landing zone.
   */
  class SurfaceVessel
  {
  public:
    /** Declare the subsection "Surface vessel". */
    static void
    declare_parameters(ParameterHandler &prm);

    /**
     * Read and validate the subsection "Surface vessel"; relative file names
     * are taken relative to @p base_directory (the parameter file's).
     */
    void
    parse_parameters(ParameterHandler  &prm,
                     const std::string &base_directory = "");

    /** Read the files and mesh; the same on every rank. */
    VesselGeometry
    build() const;

    std::string lumen_file, outer_file, centreline_file, volume_file;
    double      background_hounsfield = 40., calc_threshold = 130.;
    double      wall_thickness = 1.5, axial_size = 1.0, ilt_min_thickness = 0.5,
           ilt_end_thickness = 0.2, max_radius = 40., end_inset = 0.1,
           min_scaled_jacobian = 0.2, reference_diameter = 0.;
    unsigned int      n_circ = 36, wall_layers = 2, ilt_layers = 3;
    Tensor<1, 3>      first_normal_hint = Tensor<1, 3>({0., 1., 0.});
    CentrelineRegions regions;
  };
} // namespace evar
