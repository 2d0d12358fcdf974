#include <deal.II/base/exceptions.h>

#include <morphing/curve_frames.h>

#include <cmath>
#include <limits>

namespace evar
{
  std::vector<CurveFrame>
  rotation_minimising_frames(const ControlCurve &curve, const CurveFrame &first)
  {
    return rotation_minimising_frames(curve.tangents(), first);
  }



  DiscreteTorsion
  discrete_torsion(const ControlCurve            &curve,
                   const std::vector<CurveFrame> &frames)
  {
    const unsigned int n = curve.n_points();
    AssertThrow(frames.size() == n,
                ExcMessage("discrete_torsion(): one frame per point needed."));
    DiscreteTorsion result;
    result.tau.resize(n);
    for (unsigned int j = 0; j < n; ++j)
      {
        const unsigned int a     = (j == 0 ? 0 : j - 1);
        const unsigned int b     = (j == n - 1 ? n - 1 : j + 1);
        const double       scale = (b - a == 2 ? 0.5 : 1.);
        const Tensor<1, 3> dc    = scale * (curve.point(b) - curve.point(a));
        const Tensor<1, 3> db =
          scale * (frames[b].binormal - frames[a].binormal);
        const double n_db = frames[j].normal * db;
        result.tau[j]     = -n_db / dc.norm();
        result.accumulated += std::abs(n_db);
      }
    return result;
  }



  std::vector<double>
  curvature_radii(const std::vector<Point<3>> &x)
  {
    const unsigned int  n = x.size();
    const auto          t = curve_tangents(x);
    std::vector<double> r(n, std::numeric_limits<double>::infinity());
    if (n < 3)
      return r;
    for (unsigned int j = 1; j + 1 < n; ++j)
      {
        const double ds =
          0.5 * (x[j + 1].distance(x[j]) + x[j].distance(x[j - 1]));
        const double dt = (t[j + 1] - t[j - 1]).norm();
        if (dt > 0.)
          r[j] = 2. * ds / dt;
      }
    r[0]     = r[1];
    r[n - 1] = r[n - 2];
    return r;
  }
} // namespace evar
