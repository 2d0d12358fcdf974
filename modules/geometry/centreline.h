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
   * A discrete centreline: ordered points x_C^j (mm, j = 0 proximal), their
   * arc length and discrete rotation-minimising frames (METHOD (E6), (E7);
   * the first frame is initial_frame(t^0, @p first_normal_hint): the unit
   * vector closest to the hint orthogonal to t^0). Used for the vessel
   * centreline (C_T is cut from it) and for the straight SG centreline C_I.
   * Points, arc lengths, tangents and frames are those of Polyline
   * (modules/geometry/polyline.h).
   */
  class Centreline
  {
  public:
    Centreline() = default;

    /** Points in order; at least two, consecutive points distinct. */
    explicit Centreline(
      const std::vector<Point<3>> &points,
      const Tensor<1, 3> &first_normal_hint = Tensor<1, 3>({0., 1., 0.}));

    unsigned int
    size() const
    {
      return curve.n_points();
    }

    const std::vector<Point<3>> &
    get_points() const
    {
      return curve.points();
    }

    /** Arc length s^j (mm) from the first point. */
    double
    arc_length(const unsigned int j) const
    {
      return curve.arc_length(j);
    }

    double
    length() const
    {
      return curve.length();
    }

    /** Unit tangent t^j (E6). */
    const Tensor<1, 3> &
    tangent(const unsigned int j) const
    {
      return curve.tangent(j);
    }

    /** Unit normal n^j (E7). */
    const Tensor<1, 3> &
    normal(const unsigned int j) const
    {
      return frames[j].normal;
    }

    /** Unit binormal b^j = t^j x n^j (E7). */
    const Tensor<1, 3> &
    binormal(const unsigned int j) const
    {
      return frames[j].binormal;
    }

    /** The polyline (points, arc lengths, tangents). */
    const Polyline &
    polyline() const
    {
      return curve;
    }

    /**
     * The index j of the cross-section (plane through x_C^j normal to t^j)
     * that @p p lies closest to, among points within @p search_radius (mm)
     * of p; numbers::invalid_unsigned_int if none. For a node of a
     * generated vessel ring, this is its ring.
     */
    unsigned int
    closest_section(const Point<3> &p, const double search_radius) const;

    /**
     * Point at arc length @p s (mm) on the polyline (linear between points,
     * clamped to the ends; Polyline::point_at()).
     */
    Point<3>
    point_at(const double s) const;

    /**
     * @p n_points points equidistant in arc length on this polyline from arc
     * length @p s_begin over @p length (mm), as a new centreline with the same
     * first-normal hint. This is how C_T is cut from the vessel centreline
     * (METHOD section 4: same arc length as the SG, from the proximal landing
     * position); throws if the range leaves the curve.
     */
    Centreline
    sub_curve(const double       s_begin,
              const double       length,
              const unsigned int n_points) const;

    /** Write "x,y,z,s" lines with a header (mm). */
    void
    write_csv(const std::string &filename) const;

    /**
     * Read a centreline CSV (read_point_csv(), modules/core/point_csv.h):
     * one point per line, x, y, z in mm and optionally a fourth column (the
     * arc length s that write_csv() writes, or a lumen diameter), which is
     * ignored; an optional header line. Throws with the file name (and line)
     * if the file is missing, malformed or has fewer than two points.
     */
    static Centreline
    read_csv(const std::string &filename);

  private:
    Tensor<1, 3>            hint;
    Polyline                curve;
    std::vector<CurveFrame> frames;
  };
} // namespace evar
