#pragma once

#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>

#include <modules/geometry/polyline.h>

#include <string>
#include <vector>

namespace evar
{
  using namespace dealii;

  /**
   * A vessel centreline: a polyline of points (mm) in the reference
   * configuration, optionally with a lumen diameter (mm) per point. Provides
   * the local vessel frame at a point X: the nearest point P on the polyline,
   * the tangent t there (vertex tangents by central differences as in (E6),
   * linearly interpolated along the segment and normalised, so the frame is
   * continuous across vertices), the radial direction e_r (X - P made
   * orthogonal to t) and the circumferential direction e_theta = t x e_r.
   * The polyline, its tangents and the nearest-point search are those of
   * Polyline (modules/geometry/polyline.h).
   */
  class VesselCentreline
  {
  public:
    /** The frame and distances at one point; see the class documentation. */
    struct Frame
    {
      Point<3>     nearest_point;
      unsigned int segment  = 0;  ///< segment [segment, segment + 1] holding P
      double       s        = 0.; ///< position of P on it, in [0, 1]
      double       distance = 0.; ///< |X - P|, mm
      Tensor<1, 3> tangent;
      Tensor<1, 3> radial;
      Tensor<1, 3> circumferential;
    };

    /**
     * @p points: at least two, consecutive points distinct. @p diameters:
     * empty, or one lumen diameter (mm, > 0) per point.
     */
    VesselCentreline(std::vector<Point<3>> points,
                     std::vector<double>   diameters = {});

    /**
     * Read a centreline from a CSV file (read_point_csv(),
     * modules/core/point_csv.h): one point per line, "x,y,z" or
     * "x,y,z,diameter" (mm), all lines alike; '#' starts a comment line, a
     * first line without numbers is a header.
     */
    static VesselCentreline
    read_csv(const std::string &filename);

    /** The frame at @p X; throws if X lies on the centreline (no radial direction). */
    Frame
    frame(const Point<3> &X) const;

    bool
    has_diameters() const
    {
      return !diameters.empty();
    }

    /** The supplied lumen diameter interpolated at P of @p frame, mm. */
    double
    diameter(const Frame &frame) const;

    /**
     * Mean supplied diameter over the first @p length mm of arc length from
     * the first point: d_AA of (E19) when the first point is proximal.
     */
    double
    mean_proximal_diameter(const double length) const;

    const std::vector<Point<3>> &
    get_points() const
    {
      return curve.points();
    }

  private:
    Polyline            curve;
    std::vector<double> diameters;
  };
} // namespace evar
