#pragma once

#include <deal.II/base/mpi.h>
#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>

#include <vector>

namespace evar
{
  using namespace dealii;

  /**
   * The plane and least-squares circle of one ring of points (a graft ring,
   * a stent limb) and the measures of METHOD section 6 taken from them:
   * diameter, ovality and the buckling measure. Lengths in mm.
   *
   * Plane: through the centroid of the points, normal to the given direction
   * or, without one, to the direction of least spread (the smallest
   * eigenvector of the points' covariance). In-plane distances r_i are those
   * of the points projected onto the plane, measured from the circle centre.
   *
   * Circle: the geometric least-squares circle in the plane, minimising
   * \f$\sum_i (r_i - R)^2\f$ over the centre c and radius R (Gauss-Newton from
   * the algebraic (Kasa) fit; for points on a circle both are exact).
   */
  struct RingFit
  {
    unsigned int n_points = 0;
    Point<3>     centroid;
    /** Unit normal of the ring plane. */
    Tensor<1, 3> normal;
    /** Centre of the least-squares circle (in the plane). */
    Point<3> centre;
    /** Radius R of the least-squares circle. */
    double radius = 0.;
    /** Mean, smallest and largest r_i. */
    double mean_radius = 0., min_radius = 0., max_radius = 0.;
    /** Buckling measure: \f$\max_i |r_i - R|\f$ (0 for a circle). */
    double max_deviation = 0.;
    /** Largest distance of a point from the plane (0 for a planar ring). */
    double max_out_of_plane = 0.;

    /** Mean diameter 2 mean(r_i). */
    double
    mean_diameter() const
    {
      return 2. * mean_radius;
    }
    /** Ovality (d_max - d_min) / d_mean with d = 2 r_i: 0 for a circle,
     * 2(a-b)/d_mean for an ellipse. */
    double
    ovality() const
    {
      return mean_radius > 0. ? (max_radius - min_radius) / mean_radius : 0.;
    }
  };

  /**
   * Fit every ring of points, in parallel: @p local_points[k] holds the
   * points of ring k that this rank contributes (every point on exactly one
   * rank, e.g. the locally owned nodes); every rank passes the same number of
   * rings. @p normals: empty (planes from the points) or one direction per
   * ring (a zero tensor: from the points). Only sums, minima and maxima are
   * reduced over @p comm (a few doubles per ring and Gauss-Newton iteration);
   * no points are gathered. Every rank gets every ring's fit. A ring with no
   * point anywhere gets n_points = 0 and zeros; one with fewer than three
   * points gets its centroid and the mean distance as radius. Collective.
   */
  std::vector<RingFit>
  fit_rings(const std::vector<std::vector<Point<3>>> &local_points,
            const std::vector<Tensor<1, 3>>          &normals,
            const MPI_Comm                            comm);
} // namespace evar
