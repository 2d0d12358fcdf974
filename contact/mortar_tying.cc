// Mortar tying (METHOD (E3)): contact/mortar_tying.h.
#include <deal.II/base/mpi.h>

#include <deal.II/numerics/rtree.h>

#include <contact/mortar_segment.h>
#include <contact/mortar_tying.h>

#include <iomanip>
#include <sstream>

namespace evar
{
  namespace contact
  {
    bool
    MortarTying::update_pairs(const SolidSystem<3> &, const bool first)
    {
      if (first)
        setup_tying();
      // Pairs are fixed; they change only if a master face is missing.
      const bool changed = pairs != previous_pairs;
      previous_pairs     = pairs;
      return changed;
    }

    void
    MortarTying::setup_tying()
    {
      tying_points.clear();
      pairs.clear();
      unprojected_pairs = 0;
      std::vector<std::pair<BoundingBox<3>, unsigned int>> leaves;
      for (unsigned int i = 0; i < master_faces.size(); ++i)
        leaves.emplace_back(master_faces[i].search_box(), i);
      const auto tree = pack_rtree(leaves);
      for (unsigned int s = 0; s < slave_faces.size(); ++s)
        {
          std::vector<std::pair<BoundingBox<3>, unsigned int>> hits;
          tree.query(boost::geometry::index::intersects(
                       slave_faces[s].search_box()),
                     std::back_inserter(hits));
          const auto fs = bilinear<double>(slave_faces[s].x);
          for (const auto &h : hits)
            {
              const SurfaceFace &m = master_faces[h.second];
              if (m.body == slave_faces[s].body)
                continue;
              const auto         fm = bilinear<double>(m.x);
              const Tensor<1, 2> centre({0.5, 0.5});
              // Only faces that face each other are tied (not, e.g., the
              // graft's luminal face and a wire's side face).
              if (fs.unit_normal(centre) * fm.unit_normal(centre) >= 0.)
                continue;
              std::vector<MortarPoint<double>> pts;
              try
                {
                  pts = segment_integration_points(fs, fm, segment_degree);
                }
              catch (const std::exception &)
                {
                  // The slave's points do not project along its normal onto
                  // the master face (a face at a steep angle, far outside
                  // the slave face's reach): the faces are not in contact.
                  ++unprojected_pairs;
                  continue;
                }
              for (const auto &p : pts)
                {
                  TyingPoint t;
                  t.slave_face = s;
                  t.master_key = m.key();
                  t.slave_xi   = p.slave_xi;
                  t.master_xi  = p.master_xi;
                  t.weight     = p.weight;
                  t.offset     = fs.point(p.slave_xi) - fm.point(p.master_xi);
                  // Only surfaces in contact are tied: points whose offset is
                  // more than a tenth of the face size apart are not.
                  if (t.offset.norm() <=
                      0.1 * std::min(slave_faces[s].size, m.size))
                    tying_points.push_back(t);
                }
              if (!tying_points.empty() &&
                  tying_points.back().slave_face == s &&
                  tying_points.back().master_key == m.key())
                pairs.emplace(s, m.key());
            }
        }
    }

    void
    MortarTying::add_sparsity_entries(
      const SolidSystem<3> &,
      TrilinosWrappers::SparsityPattern &sp) const
    {
      for (const auto &p : pairs)
        {
          const auto &s = slave_faces[p.first];
          const auto &m = master_faces[master_index.at(p.second)];
          std::vector<types::global_dof_index> d(s.dofs.begin(), s.dofs.end());
          d.insert(d.end(), m.dofs.begin(), m.dofs.end());
          std::sort(d.begin(), d.end());
          for (const auto row : d)
            sp.add_entries(row, d.begin(), d.end(), true);
        }
    }

    bool
    MortarTying::assemble(const SolidSystem<3> &,
                          const AffineConstraints<double> &,
                          const AffineConstraints<double> &,
                          TrilinosWrappers::SparseMatrix *matrix,
                          TrilinosWrappers::MPI::Vector  &rhs,
                          TrilinosWrappers::MPI::Vector  &residual)
    {
      std::array<types::global_dof_index, 24> dofs;
      std::array<bool, 24>                    constrained;
      std::array<double, 24>                  R;
      FullMatrix<double>                      K(24, 24);
      const auto gather = [&](const SurfaceFace &s, const SurfaceFace &m) {
        for (unsigned int i = 0; i < 12; ++i)
          {
            dofs[i]             = s.dofs[i];
            dofs[12 + i]        = m.dofs[i];
            constrained[i]      = s.constrained[i];
            constrained[12 + i] = m.constrained[i];
          }
      };

      tying_normal_force = 0.;
      // Tying points are stored pair by pair.
      std::size_t k = 0;
      while (k < tying_points.size())
        {
          const TyingPoint  &first = tying_points[k];
          const SurfaceFace &s     = slave_faces[first.slave_face];
          const auto         it    = master_index.find(first.master_key);
          AssertThrow(
            it != master_index.end(),
            ExcMessage(
              "Mortar tying '" + name +
              "': a tied master face is no longer near its slave face "
              "(the tied surfaces separated by more than a face size)."));
          const SurfaceFace &m   = master_faces[it->second];
          const double       eps = pair_penalty(s, m);
          gather(s, m);
          R.fill(0.);
          K = 0.;
          for (; k < tying_points.size() &&
                 tying_points[k].slave_face == first.slave_face &&
                 tying_points[k].master_key == first.master_key;
               ++k)
            {
              const TyingPoint &t  = tying_points[k];
              const auto        Ns = shape(t.slave_xi), Nm = shape(t.master_xi);
              std::array<double, 8> N;
              for (unsigned int a = 0; a < 4; ++a)
                {
                  N[a]     = Ns[a];
                  N[4 + a] = -Nm[a];
                }
              Tensor<1, 3> jump = -t.offset;
              for (unsigned int a = 0; a < 4; ++a)
                jump += Ns[a] * s.x[a] - Nm[a] * m.x[a];
              // Normal tie force on the slave, -eps w jump along -n (n the
              // slave's outward normal, towards the master): positive
              // pushes the slave away from the master (compression).
              tying_normal_force +=
                eps * t.weight *
                (jump * bilinear<double>(s.x).unit_normal(t.slave_xi));
              for (unsigned int a = 0; a < 8; ++a)
                for (unsigned int d = 0; d < 3; ++d)
                  {
                    R[3 * a + d] += eps * t.weight * N[a] * jump[d];
                    for (unsigned int b = 0; b < 8; ++b)
                      K(3 * a + d, 3 * b + d) += eps * t.weight * N[a] * N[b];
                  }
            }
          distribute(dofs, constrained, R, &K, matrix, rhs, residual);
        }
      return true;
    }

    double
    MortarTying::normal_force(const std::set<types::boundary_id> &,
                              const MPI_Comm comm) const
    {
      return Utilities::MPI::sum(tying_normal_force, comm);
    }

    std::string
    MortarTying::report(const SolidSystem<3> &system) const
    {
      const MPI_Comm     comm = system.mpi_communicator;
      std::ostringstream out;
      out << std::setprecision(12);
      out << "tying, " << Utilities::MPI::sum(tying_points.size(), comm)
          << " mortar points";
      const unsigned int n_unprojected =
        Utilities::MPI::sum(unprojected_pairs, comm);
      if (n_unprojected > 0)
        out << "; " << n_unprojected
            << " facing pairs did not project (not tied)";
      return out.str();
    }

    EVAR_REGISTER_COUPLING(
      MortarTying,
      "mortar tying",
      "Tying of slave and master current positions by a penalty on the mortar integral "
      "(METHOD (E3)): stent exterior to graft luminal surface.")
  } // namespace contact
} // namespace evar
