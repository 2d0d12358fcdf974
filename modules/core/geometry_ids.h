#pragma once

#include <deal.II/base/types.h>

#include <set>
#include <string>

/**
 * @file
 * Every body (material) id and boundary id of the evar meshes, in one place
 * (METHOD section 1: bodies Ao = wall + ILT (+ calcification as a field), G,
 * S; surfaces used by (E1)-(E5) and by the fixation force of section 6).
 *
 * Body ids are cell material ids. Calcification is not a body: it is the
 * Hounsfield field (E21) superposed on wall and ILT cells.
 *
 * Boundary ids are face ids on the boundary of each body; 0 is never used on
 * purpose, so a face that was missed by a generator or an importer shows up
 * as 0 and the tests catch it.
 *
 * Graft outer surface: it is split by the stent limbs so the fixation force
 * (section 6) can integrate over the graft outer surface covered by a limb.
 * A graft outer face whose axial centre lies within the axial extent of limb
 * k (k = 0 most proximal, counted along the SG centreline C_I) has id
 * graft_outer_limb(k); every other graft outer face has id graft_outer. The
 * whole graft outer surface (contact slave, (E4)) is the union, test it
 * with is_graft_outer().
 */
namespace evar
{
  namespace BodyIds
  {
    constexpr dealii::types::material_id wall  = 1;
    constexpr dealii::types::material_id ilt   = 2;
    constexpr dealii::types::material_id stent = 3;
    constexpr dealii::types::material_id graft = 4;
  } // namespace BodyIds

  namespace BoundaryIds
  {
    /**
     * Vessel luminal surface (pressure (E1), contact master (E4)). From the
     * pressure switch on (METHOD 4.4) the part covered by the placed SG has
     * id lumen_covered instead.
     */
    constexpr dealii::types::boundary_id lumen = 1;
    /**
     * Vessel luminal surface covered by the SG (set by the pressure switch
     * stage: zero pressure, the sac is excluded; still a contact master).
     */
    constexpr dealii::types::boundary_id lumen_covered = 5;
    /** Vessel abluminal surface (Robin springs k_ex, (E2)). */
    constexpr dealii::types::boundary_id abluminal = 2;
    /** Vessel proximal cut face (Robin springs k_io, (E2)). */
    constexpr dealii::types::boundary_id inlet = 3;
    /** Vessel distal cut face (Robin springs k_io, (E2)). */
    constexpr dealii::types::boundary_id outlet = 4;
    /** Graft luminal surface (pressure (E1), tying master side (E3)). */
    constexpr dealii::types::boundary_id graft_luminal = 10;
    /** Graft outer surface not covered by any stent limb (contact slave (E4)).
     */
    constexpr dealii::types::boundary_id graft_outer = 11;
    /** The two annular end faces of the graft tube (traction free). */
    constexpr dealii::types::boundary_id graft_end = 12;
    /** Stent wire exterior face, lying on the graft luminal surface (tying
     * (E3)). */
    constexpr dealii::types::boundary_id stent_exterior = 20;
    /** Stent wire interior face (towards the SG axis, traction free). */
    constexpr dealii::types::boundary_id stent_interior = 21;
    /** Stent wire lateral faces (traction free). */
    constexpr dealii::types::boundary_id stent_lateral = 22;
    /** First id of the per-limb graft outer regions: limb k has id
     * graft_outer_limb_first + k. */
    constexpr dealii::types::boundary_id graft_outer_limb_first = 100;
    /** Largest number of stent limbs the id range supports. */
    constexpr unsigned int max_limbs = 100;

    /** Graft outer region covered by stent limb k (0 = most proximal). */
    constexpr dealii::types::boundary_id
    graft_outer_limb(const unsigned int k)
    {
      return graft_outer_limb_first + k;
    }

    /** Whether @p id is part of the graft outer surface (any limb region or none). */
    constexpr bool
    is_graft_outer(const dealii::types::boundary_id id)
    {
      return id == graft_outer || (id >= graft_outer_limb_first &&
                                   id < graft_outer_limb_first + max_limbs);
    }
  } // namespace BoundaryIds

  /** A short name of a body id ("wall", "ilt", "stent", "graft"), for output
   * and messages. */
  std::string
  body_name(const dealii::types::material_id id);

  /** A short name of a boundary id ("lumen", ..., "graft_outer_limb_3"). */
  std::string
  boundary_name(const dealii::types::boundary_id id);

  /** Body id from its name (the inverse of body_name()); throws on an unknown
   * name. */
  dealii::types::material_id
  body_id_from_name(const std::string &name);

  /** Boundary id from its name (the inverse of boundary_name()); throws on an
   * unknown name. */
  dealii::types::boundary_id
  boundary_id_from_name(const std::string &name);

  /**
   * The boundary ids of a surface list as written in a parameter file: a
   * comma-separated list whose items are boundary ids (numbers) or surface
   * names of the evar geometry:
   * 'vessel lumen' (1 and 5), 'vessel lumen uncovered' (1), 'vessel lumen
   * covered' (5), 'vessel abluminal' (2), 'vessel inlet' (3),
   * 'vessel outlet' (4), 'graft luminal' (10), 'graft outer' (11 and every
   * limb region 100..199), 'graft outer under limb k' (k = 1 most proximal:
   * 99 + k), 'graft ends' (12), 'stent exterior' (20), 'stent interior'
   * (21), 'stent lateral' (22). An unknown name stops with a message naming
   * @p parameter and the known names.
   */
  std::set<dealii::types::boundary_id>
  parse_surfaces(const std::string &list, const std::string &parameter);

  /** One line per surface name with its ids, for parameter documentation. */
  std::string
  surface_names_documentation();
} // namespace evar
