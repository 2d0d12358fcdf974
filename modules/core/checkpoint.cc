#include <deal.II/base/exceptions.h>
#include <deal.II/base/mpi.h>

#include <deal.II/dofs/dof_tools.h>

#include <deal.II/fe/fe.h>

#include <modules/core/checkpoint.h>

#include <csignal>

namespace evar
{
  std::vector<DofKey>
  owned_dof_keys(const DoFHandler<3> &dof_handler)
  {
    const IndexSet     &owned = dof_handler.locally_owned_dofs();
    const DofKey        none{CellId::binary_type{{~0u, ~0u, ~0u, ~0u}}, ~0u};
    std::vector<DofKey> keys(owned.n_elements(), none);
    std::vector<CellId> key_cells(owned.n_elements());
    std::vector<bool>   set(owned.n_elements(), false);
    std::vector<types::global_dof_index> dofs(
      dof_handler.get_fe().dofs_per_cell);
    for (const auto &cell : dof_handler.active_cell_iterators())
      if (cell->is_locally_owned() || cell->is_ghost())
        {
          cell->get_dof_indices(dofs);
          const CellId id = cell->id();
          for (unsigned int i = 0; i < dofs.size(); ++i)
            if (owned.is_element(dofs[i]))
              {
                const auto k = owned.index_within_set(dofs[i]);
                if (!set[k] || id < key_cells[k] ||
                    (id == key_cells[k] && i < keys[k].second))
                  {
                    set[k]       = true;
                    key_cells[k] = id;
                    keys[k]      = DofKey(id.template to_binary<3>(), i);
                  }
              }
        }
    for (unsigned int k = 0; k < keys.size(); ++k)
      AssertThrow(set[k],
                  ExcMessage(
                    "Checkpoint: an owned dof on no owned or ghost cell."));
    return keys;
  }

  CheckpointOut::CheckpointOut(const std::string   &file_name,
                               const DoFHandler<3> &dof_handler)
    : name(file_name)
    , file(file_name, std::ios::binary | std::ios::trunc)
    , owned(dof_handler.locally_owned_dofs())
  {
    AssertThrow(file.good(),
                ExcMessage("Cannot write the checkpoint file '" + file_name +
                           "'."));
    archive = std::make_unique<boost::archive::binary_oarchive>(file);
    unsigned int version = checkpoint_format_version;
    *archive << version;
    const auto keys = owned_dof_keys(dof_handler);
    *archive << keys;
    std::vector<CellId::binary_type> cells;
    for (const auto &cell : dof_handler.active_cell_iterators())
      if (cell->is_locally_owned())
        cells.push_back(cell->id().template to_binary<3>());
    *archive << cells;
  }

  CheckpointOut::~CheckpointOut() = default;

  void
  CheckpointOut::write_vector(const TrilinosWrappers::MPI::Vector &v)
  {
    std::vector<double> values;
    values.reserve(owned.n_elements());
    for (const auto dof : owned)
      values.push_back(v[dof]);
    *archive << values;
  }

  void
  CheckpointOut::close()
  {
    archive.reset();
    file.flush();
    AssertThrow(file.good(),
                ExcMessage("Writing the checkpoint file '" + name +
                           "' failed (disk full?)."));
    file.close();
  }

  CheckpointIn::CheckpointIn(const std::vector<std::string> &file_names,
                             const DoFHandler<3>            &dof_handler)
    : owned(dof_handler.locally_owned_dofs())
    , comm(dof_handler.get_communicator())
  {
    DoFTools::extract_locally_relevant_dofs(dof_handler, relevant);
    for (const auto &cell : dof_handler.active_cell_iterators())
      if (cell->is_locally_owned())
        owned_cells.insert(cell->id());
    std::map<DofKey, types::global_dof_index> mine;
    {
      const auto   keys = owned_dof_keys(dof_handler);
      unsigned int k    = 0;
      for (const auto dof : owned)
        mine[keys[k++]] = dof;
    }
    // The partition that wrote is this one: this rank's own file holds
    // exactly what it owns. Otherwise every file, keeping the owned entries.
    const unsigned int n_ranks =
      Utilities::MPI::n_mpi_processes(dof_handler.get_communicator());
    const unsigned int rank =
      Utilities::MPI::this_mpi_process(dof_handler.get_communicator());
    if (file_names.size() == n_ranks)
      {
        const auto cells = open(file_names[rank], mine);
        bool       same  = translation[0].size() == owned.n_elements() &&
                    cells.size() == owned_cells.size();
        for (const auto dof : translation[0])
          same = same && dof != numbers::invalid_dof_index;
        for (const auto &c : cells)
          same = same && owned_cells.count(CellId(c)) > 0;
        if (same)
          return;
        archives.clear();
        files.clear();
        translation.clear();
        names.clear();
      }
    for (const auto &n : file_names)
      open(n, mine);
  }

  std::vector<CellId::binary_type>
  CheckpointIn::open(const std::string                               &n,
                     const std::map<DofKey, types::global_dof_index> &mine)
  {
    names.push_back(n);
    files.push_back(std::make_unique<std::ifstream>(n, std::ios::binary));
    AssertThrow(files.back()->good(),
                ExcMessage("Cannot read the checkpoint file '" + n + "'."));
    std::vector<CellId::binary_type> cells;
    try
      {
        archives.push_back(
          std::make_unique<boost::archive::binary_iarchive>(*files.back()));
        unsigned int version = 0;
        *archives.back() >> version;
        AssertThrow(version == checkpoint_format_version,
                    ExcMessage(
                      "The checkpoint file '" + n + "' has format version " +
                      std::to_string(version) + "; this evar reads version " +
                      std::to_string(checkpoint_format_version) + "."));
        std::vector<DofKey> keys;
        *archives.back() >> keys;
        std::vector<types::global_dof_index> t(keys.size(),
                                               numbers::invalid_dof_index);
        for (unsigned int k = 0; k < keys.size(); ++k)
          {
            const auto it = mine.find(keys[k]);
            if (it != mine.end())
              t[k] = it->second;
          }
        translation.push_back(std::move(t));
        *archives.back() >> cells;
      }
    catch (const boost::archive::archive_exception &e)
      {
        AssertThrow(false,
                    ExcMessage("The checkpoint file '" + n +
                               "' is damaged: " + e.what()));
      }
    return cells;
  }

  CheckpointIn::~CheckpointIn() = default;

  void
  CheckpointIn::read_vector(TrilinosWrappers::MPI::Vector &v)
  {
    if (v.size() == 0)
      v.reinit(owned, relevant, comm);
    TrilinosWrappers::MPI::Vector owned_values(owned, comm);
    std::vector<bool>             found(owned.n_elements(), false);
    for (unsigned int i = 0; i < archives.size(); ++i)
      {
        std::vector<double> values;
        *archives[i] >> values;
        AssertThrow(values.size() == translation[i].size(),
                    ExcMessage("The checkpoint file '" + names[i] +
                               "' is damaged (vector length)."));
        for (unsigned int k = 0; k < values.size(); ++k)
          if (translation[i][k] != numbers::invalid_dof_index)
            {
              owned_values[translation[i][k]]                  = values[k];
              found[owned.index_within_set(translation[i][k])] = true;
            }
      }
    for (const bool f : found)
      AssertThrow(
        f,
        ExcMessage(
          "The checkpoint does not hold every dof of this mesh (another mesh or degree?)."));
    owned_values.compress(VectorOperation::insert);
    v = owned_values;
  }

  namespace
  {
    volatile std::sig_atomic_t received_signal = 0;

    extern "C" void
    on_stop_signal(int signal)
    {
      received_signal = signal;
    }
  } // namespace

  void
  install_stop_signal_handlers()
  {
    std::signal(SIGTERM, on_stop_signal);
    std::signal(SIGINT, on_stop_signal);
  }

  int
  stop_signal_received()
  {
    return received_signal;
  }
} // namespace evar
