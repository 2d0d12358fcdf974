#include <deal.II/base/exceptions.h>

#include <modules/geometry/image_hounsfield_field.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <map>
#include <sstream>

namespace evar
{
  Point<3>
  ScalarImage::upper() const
  {
    Point<3> p = origin;
    for (unsigned int d = 0; d < 3; ++d)
      p[d] += (n[d] - 1.) * spacing[d];
    return p;
  }

  namespace
  {
    /** Big-endian bytes of a scalar of @p size bytes to host (little-endian) order. */
    void
    from_big_endian(const char *in, char *out, const unsigned int size)
    {
      for (unsigned int i = 0; i < size; ++i)
        out[i] = in[size - 1 - i];
    }

    template <typename T>
    double
    read_binary(const char *p)
    {
      T x;
      from_big_endian(p, reinterpret_cast<char *>(&x), sizeof(T));
      return static_cast<double>(x);
    }
  } // namespace

  ScalarImage
  read_vtk_structured_points(const std::string &filename,
                             const std::string &parameter)
  {
    const std::string where =
      "VTK volume '" + filename + "' (parameter '" + parameter + "')";
    std::ifstream in(filename, std::ios::binary);
    AssertThrow(
      !filename.empty() && in,
      ExcMessage(where + " does not exist or cannot be read. Check the path."));
    const auto fail = [&](const std::string &what) {
      AssertThrow(false, ExcMessage(where + ": " + what));
    };
    std::string line;
    std::getline(in, line);
    if (line.rfind("# vtk DataFile", 0) != 0)
      {
        // Formats a user may well have: say what to do with them.
        const bool xml = line.find("<?xml") != std::string::npos ||
                         line.find("<VTKFile") != std::string::npos;
        const bool  nrrd = line.rfind("NRRD", 0) == 0;
        std::string magic(4, '\0');
        in.clear();
        in.seekg(344);
        in.read(&magic[0], 4);
        const bool nifti =
          in && (magic.rfind("n+1", 0) == 0 || magic.rfind("ni1", 0) == 0 ||
                 magic.rfind("n+2", 0) == 0);
        fail(std::string("not a legacy VTK file (the first line must start "
                         "with '# vtk DataFile')") +
             (xml ?
                ": it is VTK XML (.vti), which is not read (see "
                "doc/patient.md: its Direction would be lost). Resample the "
                "volume to an axis-aligned grid and save it as legacy .vtk "
                "STRUCTURED_POINTS." :
              nrrd || nifti ?
                std::string(": it is ") + (nrrd ? "NRRD" : "NIfTI") +
                  ". Convert it to legacy .vtk STRUCTURED_POINTS, "
                  "axis aligned (doc/patient.md: 3D Slicer's Resample "
                  "Scalar Volume, then Save as .vtk)." :
                std::string(".")));
      }
    std::getline(in, line); // title
    std::string format;
    in >> format;
    if (format != "ASCII" && format != "BINARY")
      fail("the third line must be ASCII or BINARY, not '" + format + "'.");
    ScalarImage img;
    std::string word, type;
    bool        have_dims = false, have_scalars = false;
    std::size_t n_points = 0;
    while (!have_scalars && in >> word)
      {
        if (word == "DATASET")
          {
            in >> word;
            if (word != "STRUCTURED_POINTS")
              fail("DATASET " + word +
                   " is not supported; save the volume as STRUCTURED_POINTS "
                   "(a regular image).");
          }
        else if (word == "DIMENSIONS")
          {
            in >> img.n[0] >> img.n[1] >> img.n[2];
            have_dims = true;
          }
        else if (word == "ORIGIN")
          in >> img.origin[0] >> img.origin[1] >> img.origin[2];
        else if (word == "SPACING" || word == "ASPECT_RATIO")
          in >> img.spacing[0] >> img.spacing[1] >> img.spacing[2];
        else if (word == "POINT_DATA")
          in >> n_points;
        else if (word == "CELL_DATA")
          fail(
            "CELL_DATA is not supported; the Hounsfield values must be POINT_DATA.");
        else if (word == "SCALARS")
          {
            std::getline(in, line);
            std::istringstream ls(line);
            std::string        name;
            unsigned int       n_comp = 1;
            ls >> name >> type;
            if (!(ls >> n_comp))
              n_comp = 1;
            if (n_comp != 1)
              fail("SCALARS with " + std::to_string(n_comp) +
                   " components; need 1.");
            have_scalars = true;
            // Optional LOOKUP_TABLE line.
            const auto pos = in.tellg();
            std::getline(in, line);
            if (line.rfind("LOOKUP_TABLE", 0) != 0)
              in.seekg(pos);
          }
      }
    if (!in || !have_dims || !have_scalars)
      fail("no DIMENSIONS or no SCALARS section (truncated file?).");
    const std::size_t n = std::size_t(img.n[0]) * img.n[1] * img.n[2];
    if (n == 0 || (n_points != 0 && n_points != n))
      fail("DIMENSIONS give " + std::to_string(n) + " points but POINT_DATA " +
           std::to_string(n_points) + ".");
    for (unsigned int d = 0; d < 3; ++d)
      if (!(img.spacing[d] > 0.) || img.n[d] < 2)
        fail("every SPACING must be > 0 and every DIMENSION >= 2.");
    const std::map<std::string, unsigned int> sizes = {{"unsigned_char", 1},
                                                       {"char", 1},
                                                       {"short", 2},
                                                       {"unsigned_short", 2},
                                                       {"int", 4},
                                                       {"unsigned_int", 4},
                                                       {"float", 4},
                                                       {"double", 8}};
    if (sizes.count(type) == 0)
      fail("SCALARS type '" + type + "' is not supported.");
    img.values.resize(n);
    if (format == "ASCII")
      {
        for (std::size_t i = 0; i < n; ++i)
          {
            double x;
            if (!(in >> x) || !std::isfinite(x))
              fail("value " + std::to_string(i + 1) + " of " +
                   std::to_string(n) + " is missing or not a finite number.");
            img.values[i] = x;
          }
      }
    else
      {
        const unsigned int size = sizes.at(type);
        std::vector<char>  raw(n * size);
        in.read(raw.data(), raw.size());
        if (static_cast<std::size_t>(in.gcount()) != raw.size())
          fail("the binary data end after " +
               std::to_string(in.gcount() / size) + " of " + std::to_string(n) +
               " values (truncated file?).");
        for (std::size_t i = 0; i < n; ++i)
          {
            const char *p = raw.data() + i * size;
            double      x = 0.;
            if (type == "unsigned_char")
              x = static_cast<unsigned char>(*p);
            else if (type == "char")
              x = static_cast<signed char>(*p);
            else if (type == "short")
              x = read_binary<std::int16_t>(p);
            else if (type == "unsigned_short")
              x = read_binary<std::uint16_t>(p);
            else if (type == "int")
              x = read_binary<std::int32_t>(p);
            else if (type == "unsigned_int")
              x = read_binary<std::uint32_t>(p);
            else if (type == "float")
              x = read_binary<float>(p);
            else
              x = read_binary<double>(p);
            if (!std::isfinite(x))
              fail("value " + std::to_string(i + 1) +
                   " is not a finite number.");
            img.values[i] = x;
          }
      }
    return img;
  }

  void
  write_vtk_structured_points(const ScalarImage &image,
                              const std::string &filename,
                              const std::string &array_name,
                              const bool         binary)
  {
    std::ofstream out(filename, std::ios::binary);
    AssertThrow(out,
                ExcMessage("Cannot write the VTK file '" + filename + "'."));
    out << "# vtk DataFile Version 3.0\nevar Hounsfield volume, mm and HU\n"
        << (binary ? "BINARY" : "ASCII") << "\nDATASET STRUCTURED_POINTS\n"
        << std::setprecision(17) << "DIMENSIONS " << image.n[0] << ' '
        << image.n[1] << ' ' << image.n[2] << "\nORIGIN " << image.origin[0]
        << ' ' << image.origin[1] << ' ' << image.origin[2] << "\nSPACING "
        << image.spacing[0] << ' ' << image.spacing[1] << ' '
        << image.spacing[2] << "\nPOINT_DATA " << image.values.size()
        << "\nSCALARS " << array_name << " float 1\nLOOKUP_TABLE default\n";
    if (binary)
      for (const float v : image.values)
        {
          char b[4], r[4];
          std::memcpy(b, &v, 4);
          for (unsigned int i = 0; i < 4; ++i)
            r[i] = b[3 - i];
          out.write(r, 4);
        }
    else
      for (std::size_t i = 0; i < image.values.size(); ++i)
        out << image.values[i] << ((i + 1) % image.n[0] == 0 ? '\n' : ' ');
    AssertThrow(out,
                ExcMessage("Writing the VTK file '" + filename + "' failed."));
  }

  ImageHounsfieldField::ImageHounsfieldField(const std::string &filename,
                                             const std::string &parameter)
    : img(read_vtk_structured_points(filename, parameter))
  {}

  ImageHounsfieldField::ImageHounsfieldField(ScalarImage image)
    : img(std::move(image))
  {}

  bool
  ImageHounsfieldField::covers(const Point<3> &p, const double tolerance) const
  {
    const Point<3> hi = img.upper();
    for (unsigned int d = 0; d < 3; ++d)
      if (p[d] < img.origin[d] - tolerance || p[d] > hi[d] + tolerance)
        return false;
    return true;
  }

  double
  ImageHounsfieldField::value(const Point<3> &p, const unsigned int) const
  {
    std::array<unsigned int, 3> i0;
    std::array<double, 3>       f;
    for (unsigned int d = 0; d < 3; ++d)
      {
        const double x = std::clamp((p[d] - img.origin[d]) / img.spacing[d],
                                    0.,
                                    img.n[d] - 1.);
        i0[d]          = std::min(static_cast<unsigned int>(x), img.n[d] - 2);
        f[d]           = x - i0[d];
      }
    double h = 0.;
    for (unsigned int c = 0; c < 8; ++c)
      {
        double      w   = 1.;
        std::size_t idx = 0, stride = 1;
        for (unsigned int d = 0; d < 3; ++d)
          {
            const bool hi = c & (1u << d);
            w *= hi ? f[d] : 1. - f[d];
            idx += (i0[d] + (hi ? 1 : 0)) * stride;
            stride *= img.n[d];
          }
        h += w * img.values[idx];
      }
    return h;
  }
} // namespace evar
