// Frictional mortar contact (METHOD (E4), (E5)): contact/mortar_contact.h.
#include <deal.II/base/mpi.h>

#include <deal.II/numerics/rtree.h>

#include <Sacado.hpp>
#include <contact/mortar_contact.h>
#include <contact/mortar_segment.h>
#include <modules/core/checkpoint.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iomanip>
#include <iostream>
#include <limits>
#include <sstream>

namespace evar
{
  namespace contact
  {
    namespace
    {
      /**
       * Contact candidates: growth of a slave face (about its centre) for
       * the overlap test of candidate_pair(), and the largest opening, in
       * slave face sizes, at which a master face is still a candidate.
       */
      constexpr double pair_growth     = 1.5;
      constexpr double pair_gap_margin = 0.5;
      /**
       * The wider test of the pairs that enter the sparsity pattern when it
       * is rebuilt (growth, opening in slave face sizes, and the growth of
       * the slave faces' search boxes, in face diameters): the hysteresis
       * of the pattern. A pair moves into the candidates above from within
       * these in the Newton iterations and steps that follow, and the pattern
       * (and with it the direct solver's analysis and factors) stays; it is
       * rebuilt, from the current state, only when a candidate falls outside
       * it.
       */
      constexpr double pattern_growth        = 2.;
      constexpr double pattern_gap_margin    = 1.;
      constexpr double pattern_search_growth = 1.;

      /**
       * Whether a slave face fs (its grown copy fg, outward unit normal ns at
       * its centre, size h) and a master face fm that are in each other's
       * search boxes can touch before the next search: they face each other
       * (assemble() skips the others), the master is not further than
       * pair_gap_margin h in front of the slave, and the grown slave
       * overlaps the master in projection on its auxiliary plane. The
       * grown overlap contains the pair's own, so every pair that assemble()
       * integrates is kept; the margin is the hysteresis of the pattern
       * (a pair that slides into overlap is in it before it overlaps).
       * Only these pairs enter the sparsity pattern: a box candidate that
       * cannot touch only added fill to the direct solver's factors.
       */
      bool
      candidate_pair(const BilinearFace<double> &fs,
                     const BilinearFace<double> &fg,
                     const Tensor<1, 3>         &ns,
                     const BilinearFace<double> &fm,
                     const double                h,
                     const double                gap_margin = pair_gap_margin)
      {
        const Tensor<1, 2> mid({0.5, 0.5});
        if (ns * fm.unit_normal(mid) >= 0.)
          return false;
        const Tensor<1, 3> c     = fs.point(mid);
        double             front = std::numeric_limits<double>::max();
        for (const auto &x : fm.x)
          front = std::min(front, (x - c) * ns);
        if (front > gap_margin * h)
          return false;
        try
          {
            return !segment_integration_points(fg, fm, 0).empty();
          }
        catch (const std::exception &)
          {
            return true; // no projection of the grown face: keep it, assemble()
                         // decides
          }
      }
    } // namespace

    void
    MortarContact::declare_parameters(ParameterHandler &prm)
    {
      MortarInterface::declare_parameters(prm);
      prm.declare_entry(
        "Friction coefficient",
        "0",
        Patterns::Double(0.),
        "Coulomb coefficient mu (METHOD (E5): 0.4); 0: frictionless.");
      prm.declare_entry(
        "Tangential penalty ratio",
        "0.1",
        Patterns::Double(0.),
        "eps_t / eps_n of the tangential (stick) penalty. Stiffer sticking (ratio 1) "
        "made Newton cycle between stick and slip in tests/mpi/mortar_contact_patch.cc; "
        "0.1 converges quadratically there and gives the sliding force mu N within 1 %.");
      prm.declare_entry(
        "Pattern margin",
        "true",
        Patterns::Bool(),
        "Whether the sparsity pattern also holds the pairs of a wider search than the "
        "contact candidates (slave faces grown to twice their size, openings up to "
        "one face size): a pattern is rebuilt, and the direct solver analyses it "
        "anew, only when a candidate falls outside it, not whenever a pair slides "
        "or closes into the candidates. false: the pattern holds the candidates of "
        "its last rebuild only.");
    }

    void
    MortarContact::parse_parameters(ParameterHandler &prm)
    {
      MortarInterface::parse_parameters(prm);
      friction_coefficient = prm.get_double("Friction coefficient");
      tangential_ratio     = prm.get_double("Tangential penalty ratio");
      pattern_margin       = prm.get_bool("Pattern margin");
      // The master faces of the pattern's wider search (update_pairs()).
      exchange_growth = pattern_margin ? pattern_search_growth : 0.5;
    }

    bool
    MortarContact::update_pairs(const SolidSystem<3> &system, const bool)
    {
      // R-tree of the master faces' search boxes, queried by each slave face.
      std::vector<std::pair<BoundingBox<3>, unsigned int>> leaves;
      for (unsigned int i = 0; i < master_faces.size(); ++i)
        leaves.emplace_back(master_faces[i].search_box(), i);
      const auto tree = pack_rtree(leaves);
      // The pairs of the slave faces with an owned node that pass
      // candidate_pair() with the slave face grown by @p growth and the
      // opening @p gap_margin, among the masters in its search box grown by
      // @p search_growth.
      const auto collect =
        [&](const double search_growth,
            const double growth,
            const double gap_margin,
            std::set<std::pair<unsigned int,
                               std::array<types::global_dof_index, 4>>> &out) {
          for (unsigned int s = 0; s < slave_faces.size(); ++s)
            {
              bool has_owned_node = false;
              for (unsigned int v = 0; v < 4; ++v)
                has_owned_node |= system.locally_owned_dofs.is_element(
                  slave_faces[s].dofs[3 * v]);
              if (!has_owned_node)
                continue;
              std::vector<std::pair<BoundingBox<3>, unsigned int>> hits;
              tree.query(boost::geometry::index::intersects(
                           slave_faces[s].search_box(search_growth)),
                         std::back_inserter(hits));
              const auto fs = bilinear<double>(slave_faces[s].x);
              // The slave face grown about its centre: the same auxiliary
              // plane (centre and normal unchanged), its projection scaled
              // about the projected centre, so its overlap with a master
              // contains the slave face's own.
              std::array<Point<3>, 4> grown = slave_faces[s].x;
              Point<3>                centre;
              for (const auto &p : grown)
                centre += 0.25 * p;
              for (auto &p : grown)
                p = centre + growth * (p - centre);
              const auto         fg = bilinear<double>(grown);
              const Tensor<1, 2> mid({0.5, 0.5});
              const auto         ns = fs.unit_normal(mid);
              for (const auto &h : hits)
                {
                  const SurfaceFace &m = master_faces[h.second];
                  if (m.body == slave_faces[s].body)
                    continue;
                  if (candidate_pair(fs,
                                     fg,
                                     ns,
                                     bilinear<double>(m.x),
                                     slave_faces[s].size,
                                     gap_margin))
                    out.emplace(s, m.key());
                }
            }
        };
      pairs.clear();
      collect(0.5, pair_growth, pair_gap_margin, pairs);
      pair_list.assign(pairs.begin(), pairs.end());
      node_pairs.clear();
      for (unsigned int k = 0; k < pair_list.size(); ++k)
        {
          const SurfaceFace &f = slave_faces[pair_list[k].first];
          for (unsigned int v = 0; v < 4; ++v)
            if (system.locally_owned_dofs.is_element(f.dofs[3 * v]))
              node_pairs[f.dofs[3 * v]].emplace_back(k, v);
        }
      // Keep the pattern as long as it covers the current pairs; a new one
      // holds the wider pairs as well.
      bool changed = false;
      for (const auto &p : pairs)
        if (previous_pairs.count(p) == 0)
          {
            changed = true;
            break;
          }
      if (changed)
        {
          previous_pairs = pairs;
          if (pattern_margin)
            collect(pattern_search_growth,
                    pattern_growth,
                    pattern_gap_margin,
                    previous_pairs);
        }
      return changed;
    }

    std::vector<types::global_dof_index>
    MortarContact::node_variables(
      const std::vector<std::pair<unsigned int, unsigned int>> &around) const
    {
      std::vector<types::global_dof_index> d;
      for (const auto &pa : around)
        {
          const auto &s = slave_faces[pair_list[pa.first].first];
          const auto &m =
            master_faces[master_index.at(pair_list[pa.first].second)];
          d.insert(d.end(), s.dofs.begin(), s.dofs.end());
          d.insert(d.end(), m.dofs.begin(), m.dofs.end());
        }
      std::sort(d.begin(), d.end());
      d.erase(std::unique(d.begin(), d.end()), d.end());
      return d;
    }

    void
    MortarContact::add_sparsity_entries(
      const SolidSystem<3>              &system,
      TrilinosWrappers::SparsityPattern &sp) const
    {
      // A node's pressure and friction traction couple every coordinate of
      // the pairs around it: of the pattern's pairs (previous_pairs, a
      // superset of the current ones; add_coupled_dofs() has kept those
      // whose master face is known).
      std::map<types::global_dof_index, std::vector<types::global_dof_index>>
        around;
      for (const auto &p : previous_pairs)
        {
          const SurfaceFace &f = slave_faces[p.first];
          const SurfaceFace &m = master_faces[master_index.at(p.second)];
          for (unsigned int v = 0; v < 4; ++v)
            if (system.locally_owned_dofs.is_element(f.dofs[3 * v]))
              {
                auto &d = around[f.dofs[3 * v]];
                d.insert(d.end(), f.dofs.begin(), f.dofs.end());
                d.insert(d.end(), m.dofs.begin(), m.dofs.end());
              }
        }
      for (auto &node : around)
        {
          auto &d = node.second;
          std::sort(d.begin(), d.end());
          d.erase(std::unique(d.begin(), d.end()), d.end());
          for (const auto row : d)
            sp.add_entries(row, d.begin(), d.end(), true);
        }
    }

    bool
    MortarContact::assemble(const SolidSystem<3> &,
                            const AffineConstraints<double> &,
                            const AffineConstraints<double> &,
                            TrilinosWrappers::SparseMatrix *matrix,
                            TrilinosWrappers::MPI::Vector  &rhs,
                            TrilinosWrappers::MPI::Vector  &residual)
    {
      contact_points.clear();


      // Mortar integrals of every pair that overlaps, first in plain numbers:
      // many candidate pairs (neighbours in the search boxes) do not overlap,
      // and most slave nodes are open (a gap > 0): for those the contact law
      // adds nothing, so only the pairs around nodes that are closed, or
      // within a margin of it, are evaluated again with derivatives by the
      // pair's 24 coordinates (the expensive part). The AD pass decides
      // activity itself (node_contact()) from the same integrals, so the
      // margin only has to cover round-off between the two passes.
      std::vector<PairIntegrals<double>> plain(pair_list.size());
      unprojected_pairs = 0;
      for (unsigned int k = 0; k < pair_list.size(); ++k)
        {
          const SurfaceFace &s = slave_faces[pair_list[k].first];
          const SurfaceFace &m =
            master_faces[master_index.at(pair_list[k].second)];
          const auto fs = bilinear<double>(s.x), fm = bilinear<double>(m.x);
          // Only faces that face each other can touch.
          const Tensor<1, 2> centre({0.5, 0.5});
          if (fs.unit_normal(centre) * fm.unit_normal(centre) >= 0.)
            continue;
          try
            {
              pair_integrals(
                fs, fm, s.x_old, m.x_old, segment_degree, plain[k]);
            }
          catch (const std::exception &)
            {
              // A candidate pair whose integration points do not project
              // along the slave normal onto the master face (faces far
              // apart or at a steep angle, e.g. a crimped SG in a bent
              // neck when contact is switched on) has no mortar segment:
              // it does not touch. Faces that do touch project.
              plain[k]         = PairIntegrals<double>();
              plain[k].overlap = false;
              ++unprojected_pairs;
            }
        }
      // The contact law in plain numbers at each owned slave node that is
      // closed or within a margin of it: its pressure and traction, which
      // the pairs' linearisation below needs (pair_linearisation()).
      std::vector<bool> needed(pair_list.size(), false);
      // Per closed node: its law (penalties, tolerance), friction history
      // and the law's plain-number values; the pass with derivatives below
      // uses the same law and history.
      struct ClosedNode
      {
        PairLaw         law;
        Tensor<1, 3>    history;
        NodeLaw<double> values;
      };
      std::map<types::global_dof_index, ClosedNode> closed_nodes;
      std::vector<std::pair<const PairIntegrals<double> *, unsigned int>>
        plain_around;
      for (const auto &node : node_pairs)
        {
          double G = 0., A = 0., size = 0.;
          plain_around.clear();
          for (const auto &pa : node.second)
            if (plain[pa.first].overlap)
              {
                G += plain[pa.first].gap[pa.second];
                A += plain[pa.first].area[pa.second];
                size = slave_faces[pair_list[pa.first].first].size;
                plain_around.emplace_back(&plain[pa.first], pa.second);
              }
          // node_contact()'s test is g <= 1e-10 size; the margin is 1e-6 size.
          if (A > 0. && G / A <= 1e-6 * size)
            {
              ClosedNode       c;
              NodeLaw<double> &nl  = c.values;
              PairLaw         &law = c.law;
              const auto      &s =
                slave_faces[pair_list[node.second[0].first].first];
              law.eps_n          = std::numeric_limits<double>::max();
              law.segment_degree = segment_degree;
              for (const auto &pa : node.second)
                if (plain[pa.first].overlap)
                  {
                    const SurfaceFace &ps =
                      slave_faces[pair_list[pa.first].first];
                    const SurfaceFace &pm =
                      master_faces[master_index.at(pair_list[pa.first].second)];
                    law.eps_n = std::min(law.eps_n, pair_penalty(ps, pm));
                    law.active_tolerance = 1e-10 * ps.size;
                  }
              law.eps_t = tangential_ratio * law.eps_n;
              law.mu    = friction_coefficient;
              if (history.size() > 0)
                for (unsigned int d = 0; d < 3; ++d)
                  c.history[d] = history[s.dofs[3 * node.second[0].second + d]];
              if (!node_law_values(plain_around, c.history, law, nl))
                {
                  nl.pn = 0.;
                  nl.t  = Tensor<1, 3>();
                }
              closed_nodes.emplace(node.first, c);
              for (const auto &pa : node.second)
                needed[pa.first] = plain[pa.first].overlap;
            }
        }
      // Only the needed pairs get AD integrals (each is 56 numbers with 24
      // derivatives: allocating and zeroing them for every candidate cost
      // about a tenth of the contact assembly).
      std::vector<unsigned int> slot(pair_list.size(),
                                     numbers::invalid_unsigned_int);
      unsigned int              n_needed = 0;
      for (unsigned int k = 0; k < pair_list.size(); ++k)
        if (needed[k])
          slot[k] = n_needed++;
      std::vector<PairLinearisation> ad_integrals(n_needed);
      // The node whose local matrix takes a loaded pair's force derivative
      // (each pair once).
      std::vector<types::global_dof_index> block_node(
        n_needed, numbers::invalid_dof_index);
      const auto integrals = [&](const unsigned int k) -> PairLinearisation & {
        Assert(slot[k] != numbers::invalid_unsigned_int, ExcInternalError());
        return ad_integrals[slot[k]];
      };
      for (unsigned int k = 0; k < pair_list.size(); ++k)
        if (needed[k])
          {
            const SurfaceFace &s = slave_faces[pair_list[k].first];
            const SurfaceFace &m =
              master_faces[master_index.at(pair_list[k].second)];
            BilinearFace<PairAD> as, am;
            for (unsigned int v = 0; v < 4; ++v)
              for (unsigned int d = 0; d < 3; ++d)
                {
                  as.x[v][d] = PairAD(24, 3 * v + d, s.x[v][d]);
                  am.x[v][d] = PairAD(24, 12 + 3 * v + d, m.x[v][d]);
                }
            // The pressures and tractions of the slave vertices this rank
            // owns (the other ranks add their vertices' part).
            std::array<double, 4>       p{};
            std::array<Tensor<1, 3>, 4> t;
            for (unsigned int v = 0; v < 4; ++v)
              {
                const auto it = closed_nodes.find(s.dofs[3 * v]);
                if (it != closed_nodes.end())
                  {
                    p[v] = it->second.values.pn;
                    t[v] = it->second.values.t;
                    if (p[v] != 0. || t[v].norm_square() != 0.)
                      block_node[slot[k]] =
                        std::min(block_node[slot[k]] ==
                                     numbers::invalid_dof_index ?
                                   it->first :
                                   block_node[slot[k]],
                                 it->first);
                  }
              }
            try
              {
                pair_linearisation(
                  as, am, s.x_old, m.x_old, segment_degree, p, t, integrals(k));
              }
            catch (const std::exception &)
              {
                // Projected in plain numbers, not here (round-off at a steep
                // angle): as above.
                integrals(k)         = PairLinearisation();
                integrals(k).overlap = false;
                block_node[slot[k]]  = numbers::invalid_dof_index;
                ++unprojected_pairs;
              }
          }

      // The contact law at each owned slave node.
      std::vector<double>                             R_local;
      FullMatrix<double>                              K_local;
      std::vector<NodePair>                           around;
      std::map<types::global_dof_index, unsigned int> position;
      for (const auto &node : node_pairs)
        {
          const auto closed = closed_nodes.find(node.first);
          if (closed == closed_nodes.end())
            continue; // open: nothing to add (node_contact() would return
                      // false)
          const auto V = node_variables(node.second);
          position.clear();
          for (unsigned int k = 0; k < V.size(); ++k)
            position[V[k]] = k;
          std::vector<bool> is_constrained(V.size(), false);
          around.clear();
          ContactPoint cp;
          for (const auto &pa : node.second)
            {
              if (!needed[pa.first] || !integrals(pa.first).overlap)
                continue;
              const SurfaceFace &s = slave_faces[pair_list[pa.first].first];
              const SurfaceFace &m =
                master_faces[master_index.at(pair_list[pa.first].second)];
              NodePair np;
              np.linearisation = &integrals(pa.first);
              np.values        = &plain[pa.first];
              np.a             = pa.second;
              for (unsigned int i = 0; i < 12; ++i)
                {
                  np.var[i]                      = position.at(s.dofs[i]);
                  np.var[12 + i]                 = position.at(m.dofs[i]);
                  is_constrained[np.var[i]]      = s.constrained[i];
                  is_constrained[np.var[12 + i]] = m.constrained[i];
                }
              around.push_back(np);
              if (cp.areas.empty())
                {
                  cp.boundary = s.boundary;
                  for (unsigned int d = 0; d < 3; ++d)
                    {
                      cp.dofs[d] = s.dofs[3 * pa.second + d];
                      cp.x[d]    = s.x[pa.second][d];
                    }
                }
              cp.areas.emplace_back(s.boundary,
                                    integrals(pa.first).area[pa.second].val());
            }
          if (around.empty())
            continue;
          R_local.assign(V.size(), 0.);
          if (matrix)
            K_local.reinit(V.size(), V.size());
          const bool active = node_contact(around,
                                           V.size(),
                                           closed->second.history,
                                           closed->second.law,
                                           R_local,
                                           matrix ? &K_local : nullptr,
                                           cp);
          if (active)
            contact_points.push_back(cp);
          // The derivative of the pair integrals at fixed nodal pressures and
          // tractions, for the pairs this node takes.
          bool has_block = false;
          for (const auto &np : around)
            {
              const unsigned int k = static_cast<unsigned int>(
                np.linearisation - ad_integrals.data());
              if (block_node[k] == node.first && np.linearisation->loaded)
                {
                  has_block = true;
                  if (matrix)
                    add_pair_force_derivative(*np.linearisation,
                                              np.var,
                                              K_local);
                }
            }
          if (!active && !has_block)
            continue;

          std::vector<types::global_dof_index> rows;
          std::vector<double>                  r, minus_r;
          for (unsigned int i = 0; i < V.size(); ++i)
            if (!is_constrained[i])
              {
                rows.push_back(V[i]);
                r.push_back(R_local[i]);
                minus_r.push_back(-R_local[i]);
                if (matrix)
                  matrix->add(
                    V[i], V.size(), V.data(), &K_local(i, 0), true, true);
              }
          if (!rows.empty() && active)
            {
              rhs.add(rows, minus_r);
              residual.add(rows, r);
            }
        }
      if (std::getenv("EVAR_CONTACT_DEBUG"))
        {
          unsigned int n_slip = 0;
          double       pmin = 1e300, pmax = -1e300;
          for (const auto &cp : contact_points)
            {
              n_slip += cp.slip;
              pmin = std::min(pmin, cp.pressure);
              pmax = std::max(pmax, cp.pressure);
            }
          std::cerr << "      [contact debug] active " << contact_points.size()
                    << " slip " << n_slip << " p in [" << pmin << ", " << pmax
                    << "]" << std::endl;
        }
      return true;
    }

    void
    MortarContact::commit_step(const SolidSystem<3> &system)
    {
      MortarInterface::commit_step(system);
      const MPI_Comm comm = system.mpi_communicator;
      if (friction_coefficient == 0.)
        return;
      // Nodal history: the tangential traction of the converged step at the
      // owned slave nodes (zero where not in contact).
      TrilinosWrappers::MPI::Vector h(system.locally_owned_dofs, comm);
      for (const auto &cp : contact_points)
        for (unsigned int d = 0; d < 3; ++d)
          h[cp.dofs[d]] = cp.tangential[d];
      h.compress(VectorOperation::insert);
      history.reinit(system.locally_owned_dofs,
                     system.locally_relevant_dofs,
                     comm);
      history = h;
    }

    void
    MortarContact::save_checkpoint(CheckpointOut &out) const
    {
      MortarInterface::save_checkpoint(out);
      const bool present = history.size() > 0;
      out.write(present);
      if (present)
        out.write_vector(history);
    }

    void
    MortarContact::load_checkpoint(CheckpointIn &in)
    {
      MortarInterface::load_checkpoint(in);
      const bool present = in.read<bool>();
      history.clear();
      if (present)
        in.read_vector(history); // ghosted: owned and locally relevant dofs
    }

    void
    MortarContact::nodal_fields(const SolidSystem<3>          &system,
                                TrilinosWrappers::MPI::Vector &traction,
                                TrilinosWrappers::MPI::Vector &state) const
    {
      const MPI_Comm                comm = system.mpi_communicator;
      TrilinosWrappers::MPI::Vector t(system.locally_owned_dofs, comm),
        s(system.locally_owned_dofs, comm);
      for (const auto &cp : contact_points)
        {
          for (unsigned int d = 0; d < 3; ++d)
            t[cp.dofs[d]] = -cp.pressure * cp.normal[d] + cp.tangential[d];
          s[cp.dofs[0]] = cp.gap;
          s[cp.dofs[1]] = cp.pressure;
          s[cp.dofs[2]] = cp.slip ? 1. : 0.;
        }
      t.compress(VectorOperation::insert);
      s.compress(VectorOperation::insert);
      traction.reinit(system.locally_owned_dofs,
                      system.locally_relevant_dofs,
                      comm);
      state.reinit(system.locally_owned_dofs,
                   system.locally_relevant_dofs,
                   comm);
      traction = t;
      state    = s;
    }

    void
    MortarContact::output_fields(const SolidSystem<3>     &system,
                                 std::vector<OutputField> &fields) const
    {
      OutputField traction, state;
      nodal_fields(system, traction.values, state.values);
      std::string name = this->name.empty() ? "contact" : this->name;
      std::replace(name.begin(), name.end(), ' ', '_');
      traction.component_names =
        std::vector<std::string>(3, name + "_traction");
      state.component_names = {name + "_gap",
                               name + "_pressure",
                               name + "_slip"};
      fields.push_back(std::move(traction));
      fields.push_back(std::move(state));
    }

    double
    MortarContact::normal_force(const std::set<types::boundary_id> &ids,
                                const MPI_Comm                      comm) const
    {
      double f = 0.;
      for (const auto &cp : contact_points)
        for (const auto &a : cp.areas)
          if (ids.empty() || ids.count(a.first))
            f += cp.pressure * a.second;
      return Utilities::MPI::sum(f, comm);
    }

    double
    MortarContact::largest_normal_pressure(
      const SolidSystem<3>               &system,
      const std::set<types::boundary_id> &ids) const
    {
      double p = 0.;
      for (const auto &cp : contact_points)
        for (const auto &a : cp.areas)
          if ((ids.empty() || ids.count(a.first)) && a.second > 0.)
            p = std::max(p, cp.pressure);
      return Utilities::MPI::max(p, system.mpi_communicator);
    }

    double
    MortarContact::contact_area(const SolidSystem<3>               &system,
                                const std::set<types::boundary_id> &ids) const
    {
      double area = 0.;
      for (const auto &cp : contact_points)
        if (cp.pressure > 0.)
          for (const auto &a : cp.areas)
            if (ids.empty() || ids.count(a.first))
              area += a.second;
      return Utilities::MPI::sum(area, system.mpi_communicator);
    }

    Tensor<1, 3>
    MortarContact::total_force(const std::set<types::boundary_id> &ids,
                               const MPI_Comm                      comm) const
    {
      // The contact force on the slave: sum_j (-p_j int N_j n dA + t_j A_j),
      // exactly the negative of the slave rows of the residual (for a node
      // in a region, its share of A_j in the region).
      Tensor<1, 3> f;
      for (const auto &cp : contact_points)
        {
          double share = 0.;
          for (const auto &a : cp.areas)
            if (ids.empty() || ids.count(a.first))
              share += a.second;
          if (cp.weight > 0.)
            f += (share / cp.weight) * (-cp.pressure * cp.weighted_normal +
                                        cp.weight * cp.tangential);
        }
      return Utilities::MPI::sum(f, comm);
    }

    double
    MortarContact::max_penetration(const MPI_Comm comm) const
    {
      double g = 0.;
      for (const auto &cp : contact_points)
        g = std::max(g, -cp.gap);
      return Utilities::MPI::max(g, comm);
    }

    void
    MortarContact::add_results(
      const SolidSystem<3>                        &system,
      std::vector<std::pair<std::string, double>> &results) const
    {
      const MPI_Comm comm   = system.mpi_communicator;
      unsigned int   n_slip = 0;
      for (const auto &cp : contact_points)
        n_slip += cp.slip ? 1 : 0;
      results.emplace_back("active_nodes",
                           Utilities::MPI::sum(contact_points.size(), comm));
      results.emplace_back("slipping_nodes", Utilities::MPI::sum(n_slip, comm));
      results.emplace_back("max_penetration", max_penetration(comm));
      results.emplace_back("normal_force", normal_force({}, comm));
    }

    std::string
    MortarContact::report(const SolidSystem<3> &system) const
    {
      const MPI_Comm     comm = system.mpi_communicator;
      std::ostringstream out;
      out << std::setprecision(12);
      unsigned int n_slip = 0;
      for (const auto &cp : contact_points)
        n_slip += cp.slip ? 1 : 0;
      out << "contact, " << Utilities::MPI::sum(contact_points.size(), comm)
          << " active points (" << Utilities::MPI::sum(n_slip, comm)
          << " slipping), max penetration " << max_penetration(comm)
          << " mm, normal force " << normal_force({}, comm) << " N";
      const unsigned int n_unprojected =
        Utilities::MPI::sum(unprojected_pairs, comm);
      if (n_unprojected > 0)
        out << "; " << n_unprojected
            << " candidate pairs did not project (not touching)";
      return out.str();
    }

    EVAR_REGISTER_COUPLING(
      MortarContact,
      "mortar contact",
      "Frictional contact of the slave surface against the master surface, nodal mortar "
      "penalty with Coulomb friction (METHOD (E4), (E5)): graft outer against vessel lumen.")
  } // namespace contact
} // namespace evar
