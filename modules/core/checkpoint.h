#pragma once

#include <deal.II/base/index_set.h>
#include <deal.II/base/tensor.h>

#include <deal.II/dofs/dof_handler.h>

#include <deal.II/grid/cell_id.h>

#include <deal.II/lac/trilinos_vector.h>

#include <boost/archive/binary_iarchive.hpp>
#include <boost/archive/binary_oarchive.hpp>
#include <boost/serialization/array.hpp>
#include <boost/serialization/map.hpp>
#include <boost/serialization/set.hpp>
#include <boost/serialization/string.hpp>
#include <boost/serialization/utility.hpp>
#include <boost/serialization/vector.hpp>

#include <array>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace evar
{
  using namespace dealii;

  /**
   * Checkpoints (doc/architecture.md, "Checkpoint and restart"): every rank
   * writes what it owns into its own file of a checkpoint directory, keyed
   * by something that does not depend on the partition, so that a restart
   * on another number of ranks picks what it owns:
   *  - a dof by its DofKey, the smallest (CellId, cell-local dof index) of
   *    the cells that hold it (every cell at an owned dof is owned or ghost,
   *    so the owner computes the same key on any partition);
   *  - a cell by its CellId (partition-independent by construction).
   * Values that every rank holds alike (a scalar, a curve state) are written
   * by every rank and read from the first file.
   */
  using DofKey = std::pair<CellId::binary_type, unsigned int>;

  /** The format of the checkpoint files; a restart refuses any other. */
  constexpr unsigned int checkpoint_format_version =
    4; // 2: the mortar couplings split (contact history after the interface
       // state); 3: cell ids of the fully distributed triangulation (the
       // serial mesh's coarse cells, not p4est's tree order); 4: the linear
       // predictor's last motion

  /** Exit code of a run stopped by SIGTERM/SIGINT after writing a checkpoint.
   */
  constexpr int stop_exit_code = 3;

  /** The DofKey of every locally owned dof, in the order of the IndexSet. */
  std::vector<DofKey>
  owned_dof_keys(const DoFHandler<3> &dof_handler);

  /**
   * One rank's checkpoint file (a boost binary archive). Plugins write their
   * state through it in save_checkpoint() and read it back, in the same
   * order, in load_checkpoint() (CheckpointIn).
   */
  class CheckpointOut
  {
  public:
    /** Opens @p file_name and writes the key table of the owned dofs of @p dof_handler. */
    CheckpointOut(const std::string   &file_name,
                  const DoFHandler<3> &dof_handler);
    ~CheckpointOut();

    /** A value every rank holds alike (anything boost::serialization writes).
     */
    template <typename T>
    void
    write(const T &value)
    {
      *archive << value;
    }

    /** The locally owned entries of a distributed vector (ghosted or not). */
    void
    write_vector(const TrilinosWrappers::MPI::Vector &v);

    /** Values at locally owned dofs (an entry at another dof is an error). */
    template <typename T>
    void
    write_dof_map(const std::map<types::global_dof_index, T> &values)
    {
      std::vector<std::pair<unsigned long long, T>> entries;
      for (const auto &e : values)
        {
          AssertThrow(owned.is_element(e.first),
                      ExcMessage("CheckpointOut::write_dof_map: dof " +
                                 std::to_string(e.first) +
                                 " is not locally owned."));
          entries.emplace_back(owned.index_within_set(e.first), e.second);
        }
      *archive << entries;
    }

    /** Values per cell (this rank's cells; keyed by CellId). */
    template <typename T>
    void
    write_cell_map(const std::map<CellId, T> &values)
    {
      std::vector<std::pair<CellId::binary_type, T>> entries;
      for (const auto &e : values)
        entries.emplace_back(e.first.template to_binary<3>(), e.second);
      *archive << entries;
    }

    /** Flush and close; throws if the file could not be written. */
    void
    close();

  private:
    std::string                                      name;
    std::ofstream                                    file;
    std::unique_ptr<boost::archive::binary_oarchive> archive;
    IndexSet                                         owned;
  };

  /**
   * The checkpoint files of every rank that wrote (or only this rank's own
   * file when the partition is the same), read in lockstep: read() returns
   * the first file's value, read_vector()/read_dof_map()/read_cell_map()
   * take from every file the entries this rank owns.
   */
  class CheckpointIn
  {
  public:
    CheckpointIn(const std::vector<std::string> &file_names,
                 const DoFHandler<3>            &dof_handler);
    ~CheckpointIn();

    template <typename T>
    void
    read(T &value)
    {
      for (unsigned int i = 0; i < archives.size(); ++i)
        if (i == 0)
          *archives[i] >> value;
        else
          {
            T other;
            *archives[i] >> other;
          }
    }

    template <typename T>
    T
    read()
    {
      T value{};
      read(value);
      return value;
    }

    /**
     * Sets the locally owned entries of @p v (and its ghosts, if it has
     * any) from the files; collective; throws if an owned dof is missing.
     * An empty @p v becomes a ghosted vector (owned and locally relevant dofs).
     */
    void
    read_vector(TrilinosWrappers::MPI::Vector &v);

    /** The entries at this rank's owned dofs. */
    template <typename T>
    void
    read_dof_map(std::map<types::global_dof_index, T> &values)
    {
      values.clear();
      for (unsigned int i = 0; i < archives.size(); ++i)
        {
          std::vector<std::pair<unsigned long long, T>> entries;
          *archives[i] >> entries;
          for (const auto &e : entries)
            {
              const types::global_dof_index dof = translation[i].at(e.first);
              if (dof != numbers::invalid_dof_index)
                values[dof] = e.second;
            }
        }
    }

    /** The entries of this rank's locally owned cells. */
    template <typename T>
    void
    read_cell_map(std::map<CellId, T> &values)
    {
      values.clear();
      for (unsigned int i = 0; i < archives.size(); ++i)
        {
          std::vector<std::pair<CellId::binary_type, T>> entries;
          *archives[i] >> entries;
          for (const auto &e : entries)
            {
              const CellId id(e.first);
              if (owned_cells.count(id))
                values[id] = e.second;
            }
        }
    }

    bool
    owns(const CellId &id) const
    {
      return owned_cells.count(id) > 0;
    }

    /** The number of files read (1 when the partition is the one that wrote).
     */
    unsigned int
    n_files() const
    {
      return archives.size();
    }

  private:
    std::vector<CellId::binary_type>
    open(const std::string                               &file_name,
         const std::map<DofKey, types::global_dof_index> &mine);

    std::vector<std::string>                                      names;
    std::vector<std::unique_ptr<std::ifstream>>                   files;
    std::vector<std::unique_ptr<boost::archive::binary_iarchive>> archives;
    /** Per file: the writer's owned index -> this rank's owned dof, or invalid.
     */
    std::vector<std::vector<types::global_dof_index>> translation;
    IndexSet                                          owned, relevant;
    MPI_Comm                                          comm;
    std::set<CellId>                                  owned_cells;
  };

  /** Thrown on every rank (together) after a SIGTERM/SIGINT checkpoint;
   * apps/evar exits with stop_exit_code. */
  class StopRequested : public std::runtime_error
  {
  public:
    using std::runtime_error::runtime_error;
  };

  /** Installs the SIGTERM and SIGINT handlers: they only set a flag
   * (stop_signal_received()). */
  void
  install_stop_signal_handlers();

  /** The signal received on this rank (0: none). */
  int
  stop_signal_received();
} // namespace evar
