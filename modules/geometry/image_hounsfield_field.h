#pragma once

#include <deal.II/base/function.h>
#include <deal.II/base/point.h>

#include <array>
#include <string>
#include <vector>

namespace evar
{
  using namespace dealii;

  /**
   * A regular, axis-aligned 3D image of scalar values: n[0] x n[1] x n[2]
   * samples at origin + (i spacing[0], j spacing[1], k spacing[2]) (mm),
   * x fastest (the VTK STRUCTURED_POINTS layout).
   */
  struct ScalarImage
  {
    Point<3>                    origin;
    std::array<double, 3>       spacing{{1., 1., 1.}};
    std::array<unsigned int, 3> n{{0, 0, 0}};
    std::vector<float>          values;

    /** Upper corner origin + (n - 1) spacing. */
    Point<3>
    upper() const;
  };

  /**
   * Read a legacy VTK file ("# vtk DataFile Version ...", ASCII or BINARY,
   * DATASET STRUCTURED_POINTS with DIMENSIONS, ORIGIN and SPACING or
   * ASPECT_RATIO, POINT_DATA with one SCALARS array of 1 component of type
   * unsigned_char, char, short, unsigned_short, int, unsigned_int, float or
   * double; BINARY data big-endian as the format prescribes). This is the
   * volume format 3D Slicer ("Save", file format .vtk), VTK/ParaView and
   * ITK write without extra libraries. Throws naming @p filename and
   * @p parameter if the file is missing, truncated or not of this kind.
   */
  ScalarImage
  read_vtk_structured_points(const std::string &filename,
                             const std::string &parameter);

  /** Write @p image as legacy VTK STRUCTURED_POINTS (BINARY float, or ASCII). */
  void
  write_vtk_structured_points(const ScalarImage &image,
                              const std::string &filename,
                              const std::string &array_name = "hounsfield",
                              const bool         binary     = true);

  /**
   * Hounsfield field h(x) (HU, (E21)) from a CT volume: trilinear
   * interpolation of a ScalarImage read by read_vtk_structured_points(). A
   * point outside the image takes the value at the nearest point of the
   * image box; covers() tells whether a point lies inside (the surface
   * vessel checks that the image covers every mesh vertex).
   */
  class ImageHounsfieldField : public Function<3>
  {
  public:
    ImageHounsfieldField(const std::string &filename,
                         const std::string &parameter);
    explicit ImageHounsfieldField(ScalarImage image);

    double
    value(const Point<3> &p, const unsigned int component = 0) const override;

    /** Whether @p p lies in the image box, up to @p tolerance (mm). */
    bool
    covers(const Point<3> &p, const double tolerance = 1e-6) const;

    const ScalarImage &
    image() const
    {
      return img;
    }

  private:
    ScalarImage img;
  };
} // namespace evar
