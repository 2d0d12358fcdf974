#pragma once
// Meshes of several separate blocks (bodies touching without sharing nodes)
// and field checks for the mortar coupling tests.
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/tria.h>

#include <contact/mortar_contact.h>
#include <contact/mortar_tying.h>
#include <modules/solver/simulation.h>

#include <functional>
#include <vector>

namespace evar::test_tools
{
  using namespace dealii;

  struct Block
  {
    Point<3>                  lo, hi;
    std::vector<unsigned int> cells; // per direction
    types::material_id        material;
  };

  /**
   * The blocks as one triangulation whose blocks share no vertex (coincident
   * interface nodes stay separate), vertices moved by @p transform(X, block).
   */
  inline void
  make_blocks(Triangulation<3>         &tria,
              const std::vector<Block> &blocks,
              const std::function<Point<3>(const Point<3> &, unsigned int)>
                &transform = {})
  {
    std::vector<Point<3>>    vertices;
    std::vector<CellData<3>> cells;
    for (unsigned int b = 0; b < blocks.size(); ++b)
      {
        Triangulation<3> t;
        GridGenerator::subdivided_hyper_rectangle(t,
                                                  blocks[b].cells,
                                                  blocks[b].lo,
                                                  blocks[b].hi);
        const unsigned int offset = vertices.size();
        for (const auto &v : t.get_vertices())
          vertices.push_back(transform ? transform(v, b) : v);
        for (const auto &cell : t.active_cell_iterators())
          {
            CellData<3> c;
            for (unsigned int i = 0; i < 8; ++i)
              c.vertices[i] = cell->vertex_index(i) + offset;
            c.material_id = blocks[b].material;
            cells.push_back(c);
          }
      }
    tria.create_triangulation(vertices, cells, SubCellData());
  }

  /** Boundary id of every boundary face from its centre and its cell's
   * material. */
  inline void
  set_boundary_ids(
    Triangulation<3>                                            &tria,
    const std::function<types::boundary_id(const Point<3> &,
                                           types::material_id)> &id)
  {
    for (const auto &cell : tria.active_cell_iterators())
      for (const auto f : cell->face_indices())
        if (cell->face(f)->at_boundary())
          cell->face(f)->set_boundary_id(
            id(cell->face(f)->center(), cell->material_id()));
  }

  /** The mortar coupling (MortarContact or MortarTying) named @p name of a simulation. */
  template <typename MortarType = contact::MortarContact>
  inline MortarType &
  coupling(Simulation &sim, const std::string &name)
  {
    for (auto &c : sim.system().couplings)
      if (c->name == name)
        return dynamic_cast<MortarType &>(*c);
    throw std::runtime_error("no coupling " + name);
  }
} // namespace evar::test_tools
