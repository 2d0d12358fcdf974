#pragma once

#include <deal.II/base/function.h>

#include <modules/geometry/centreline.h>
#include <modules/geometry/coarse_mesh.h>

#include <functional>
#include <string>
#include <vector>

namespace evar
{
  /**
   * One cross-section ring of a structured vessel O-grid (METHOD section 1:
   * wall and ILT of the vessel body Ao), positions in mm. wall[l][j] is the
   * wall node of layer l (0 = the wall's luminal side, which is the ILT's
   * abluminal side where there is ILT; wall_layers = abluminal) at
   * circumferential position j; lumen[j] is the ILT luminal node (only used
   * if has_ilt). The ILT nodes lie on the straight segment from lumen[j] to
   * wall[0][j], equidistant.
   */
  struct VesselRing
  {
    std::vector<std::vector<Point<3>>> wall;
    std::vector<Point<3>>              lumen;
    bool                               has_ilt = false;
  };

  /**
   * The wall layers of the rings from the wall's luminal surface (shared by
   * SyntheticAAA and SurfaceVessel): rings[k].wall[l][j] =
   * W + (t l / @p wall_layers) nu, W = @p w_pos[k][j], t = @p thickness, nu
   * the discrete unit normal of the surface W (cross product of the central
   * differences over the neighbouring positions j +- 1 and rings k +- 1,
   * one-sided at the end rings), oriented along the ray direction
   * @p w_dir[k][j]. Throws ExcMessage(@p inclined(k)) where nu . w_dir <= 0.3
   * (the wall inclined by more than 72 deg against the cross-section).
   * Resizes rings[k].wall; the rest of the rings is left alone.
   */
  void
  offset_wall_layers(const std::vector<std::vector<Point<3>>>     &w_pos,
                     const std::vector<std::vector<Tensor<1, 3>>> &w_dir,
                     const double                                  thickness,
                     const unsigned int                            wall_layers,
                     const std::function<std::string(unsigned int)> &inclined,
                     std::vector<VesselRing>                        &rings);

  /**
   * The all-hex O-grid of a vessel from its rings (shared by SyntheticAAA
   * and SurfaceVessel): wall cells (BodyIds::wall, @p wall_layers per ring
   * segment and circumferential position), ILT cells (BodyIds::ilt,
   * @p ilt_layers) between two consecutive rings that both have ILT, and the
   * boundary faces lumen (ILT luminal faces, wall luminal faces where there
   * is no ILT, the annular ILT end faces), abluminal, inlet (ring 0) and
   * outlet (last ring). Vertex numbering: ring by ring, at each j the wall
   * layers then the ILT layers. Throws, with @p context and the arc length of
   * the ring (from @p centreline, one point per ring, plus
   * @p arc_length_offset), if the first or last
   * ring has ILT or if a cell is inverted (scaled Jacobian <= 0).
   */
  CoarseMesh
  build_ring_mesh(const std::vector<VesselRing> &rings,
                  const unsigned int             wall_layers,
                  const unsigned int             ilt_layers,
                  const Centreline              &centreline,
                  const std::string             &context,
                  const double                   arc_length_offset = 0.);

  /**
   * A field known in the ring planes of a centreline (normal to its tangent
   * at each point), at a point X between them: the planes k, k+1 that
   * bracket X (signed distances d_k >= 0 > d_{k+1}, searched from the
   * nearest segment, since off-axis points in a bend can lie one ring off),
   * the values in both blended linearly by those distances (as the meshes
   * are ruled between the rings).
   */
  double
  blend_between_ring_planes(
    const Centreline &centreline,
    const Point<3>   &X,
    const std::function<double(const Point<3> &, const unsigned int)>
      &value_in_ring);

  /**
   * Relative ILT depth (E20) of a ring mesh whose ILT nodes lie on the
   * segments lumen[j] -> wall[0][j]: at a point X, in the plane of each of
   * the two rings bracketing X, the depth along the segment of the
   * circumferential sector X lies in (angle about the centreline point in
   * the ring frame), linear between the two segments of the sector; the two
   * ring values blended by the signed distances of X to the ring planes.
   * 0 on rings without ILT; clamped to [0, 1].
   */
  class RingIltDepth : public Function<3>
  {
  public:
    RingIltDepth(const Centreline              &centreline,
                 const std::vector<VesselRing> &rings);

    double
    value(const Point<3> &X, const unsigned int component = 0) const override;

  private:
    double
    depth_in_ring(const Point<3> &X, const unsigned int k) const;

    Centreline centreline;
    /** Per ring and position j: in-plane (n, b) coordinates of lumen and
     * wall-inner nodes. */
    std::vector<std::vector<std::array<double, 4>>> segments;
    std::vector<bool>                               has_ilt;
  };
} // namespace evar
