#include <deal.II/base/data_out_base.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/utilities.h>

#include <alesph/base/exceptions.h>
#include <alesph/io/atomic_file.h>
#include <alesph/solver/solver.h>

#include <cmath>
#include <filesystem>
#include <string>

// Particle output for ParaView (README, "Output"), with the fields at the
// particles' current positions, in G - Output/Format:
// - vtu: one VTU per rank and output time, a PVTU that joins them, and the
//   .pvd time series;
// - hdf5 (ours): one HDF5 file per output time that all ranks write
//   together (deal.II's DataOutBase::write_hdf5_parallel, the particles as
//   vertices), and the XDMF time series solution.xdmf.
// Every file is written atomically (io/atomic_file.h): a killed run leaves
// no torn output, and a series file names only complete files.

namespace alesph
{
  using namespace dealii;

  namespace
  {
    /** The entries of @p records (the .pvd and .xdmf series of a run, kept
     * in one list: the checkpoint's record "pvd") whose file name ends in
     * @p extension: one format's series (a resumed run may have changed
     * G - Output/Format). */
    std::vector<std::pair<double, std::string>>
    series_of(const std::vector<std::pair<double, std::string>> &records,
              const std::string                                 &extension)
    {
      std::vector<std::pair<double, std::string>> series;
      for (const auto &record : records)
        if (record.second.size() >= extension.size() &&
            record.second.compare(record.second.size() - extension.size(),
                                  extension.size(),
                                  extension) == 0)
          series.push_back(record);
      return series;
    }

    /**
     * The XDMF time series of the HDF5 files @p series (time, file name in
     * the output directory) to @p out: one Grid of @p n_particles vertices
     * (Polyvertex) per file, with the data sets of @p filter (their names
     * and sizes, the same in every file of a run). The entries are deal.II's
     * XDMFEntry; the frame around them is the one of
     * DataOutInterface::write_xdmf_file(), which needs a DataOut.
     */
    void
    write_xdmf(std::ostream                                      &out,
               const std::vector<std::pair<double, std::string>> &series,
               const std::uint64_t                                n_particles,
               const DataOutBase::DataOutFilter                  &filter)
    {
      out << "<?xml version=\"1.0\" ?>\n"
          << "<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n"
          << "<Xdmf Version=\"2.0\">\n"
          << "  <Domain>\n"
          << "    <Grid Name=\"CellTime\" GridType=\"Collection\" "
             "CollectionType=\"Temporal\">\n";
      for (const auto &[time, file] : series)
        {
          // mesh and fields in one file; dim 0 (vertices) in 3d
          XDMFEntry entry(file, file, time, n_particles, n_particles, 0, 3);
          for (unsigned int i = 0; i < filter.n_data_sets(); ++i)
            entry.add_attribute(filter.get_data_set_name(i),
                                filter.get_data_set_dim(i));
          out << entry.get_xdmf_content(3, ReferenceCells::Vertex);
        }
      out << "    </Grid>\n"
          << "  </Domain>\n"
          << "</Xdmf>\n";
    }
  } // namespace

  void
  Solver::check_output_parameters() const
  {
    if (!prm.write_vtu || prm.output_format != "hdf5")
      return;
    // deal.II's HDF5 writer reads the first patch of every rank, and its
    // filter counts no cell on a rank without one: every rank must own a
    // particle (the partition does not change during a run)
    const unsigned int n = pair_graph.n_owned;
    if (Utilities::MPI::min(n, comm) == 0)
      throw InputError(
        "G - Output/Format",
        prm.output_format,
        "vtu, or fewer MPI ranks (" +
          std::to_string(Utilities::MPI::sum(n == 0 ? 1u : 0u, comm)) +
          " of the " + std::to_string(Utilities::MPI::n_mpi_processes(comm)) +
          " ranks own no particle, and deal.II's HDF5 writer needs at least "
          "one on every rank)");
  }

  void
  Solver::write_output()
  {
    TimerOutput::Scope scope(computing_timer, "output");
    const unsigned int n    = pair_graph.n_owned;
    const unsigned int rank = Utilities::MPI::this_mpi_process(comm);
    const unsigned int size = Utilities::MPI::n_mpi_processes(comm);

    std::vector<std::string> names = {"displacement",
                                      "displacement",
                                      "displacement",
                                      "velocity",
                                      "velocity",
                                      "velocity",
                                      "pressure",
                                      "von_mises_stress",
                                      "J",
                                      "particle_id"};
    if (form.thermal)
      names.push_back("temperature");
    if (form.plastic)
      names.push_back("plastic_strain");
    const bool dummies = static_cast<bool>(the_scene.dummy_region);
    if (dummies)
      names.push_back("dummy");
    if (form.ale)
      {
        names.push_back("J_Psi");
        for (unsigned int i = 0; i < 3; ++i)
          names.push_back("material_displacement");
      }
    std::vector<
      std::tuple<unsigned int,
                 unsigned int,
                 std::string,
                 DataComponentInterpretation::DataComponentInterpretation>>
      vectors = {{0,
                  2,
                  "displacement",
                  DataComponentInterpretation::component_is_part_of_vector},
                 {3,
                  5,
                  "velocity",
                  DataComponentInterpretation::component_is_part_of_vector}};
    if (form.ale) // Psi - chi, the last three entries
      vectors.emplace_back(
        names.size() - 3,
        names.size() - 1,
        "material_displacement",
        DataComponentInterpretation::component_is_part_of_vector);

    std::vector<DataOutBase::Patch<0, 3>> patches(n);
    for (unsigned int a = 0; a < n; ++a)
      {
        auto         &patch = patches[a];
        const double *x     = position(a);
        const double *v     = velocity(a);
        double        P[9];
        first_piola(a, P);
        const double *Fa  = deformation_gradient(a);
        const double  Ja  = jacobian(a);
        patch.vertices[0] = Point<3>(x[0], x[1], x[2]);
        patch.patch_index = a;
        patch.data.reinit(names.size(), 1);
        // displacement of the material point at the node, Phi - Psi
        const double *X = material_point(a);
        for (unsigned int i = 0; i < 3; ++i)
          {
            patch.data(i, 0)     = x[i] - X[i];
            patch.data(3 + i, 0) = v[i];
          }
        // Cauchy stress sigma = P F^T / J; pressure = tr(sigma) / 3 (mean
        // stress, positive in tension, = kappa (J - 1) for (85))
        double sigma[9];
        for (unsigned int i = 0; i < 3; ++i)
          for (unsigned int j = 0; j < 3; ++j)
            {
              double sum = 0;
              for (unsigned int k = 0; k < 3; ++k)
                sum += P[3 * i + k] * Fa[3 * j + k];
              sigma[3 * i + j] = sum / Ja;
            }
        const double pm = (sigma[0] + sigma[4] + sigma[8]) / 3.;
        double       dd = 0;
        for (unsigned int i = 0; i < 9; ++i)
          {
            const double d = sigma[i] - ((i % 4 == 0) ? pm : 0.);
            dd += d * d;
          }
        patch.data(6, 0) = pm;
        patch.data(7, 0) = std::sqrt(1.5 * dd);
        patch.data(8, 0) = Ja;
        patch.data(9, 0) = pair_graph.lattice_id[a];
        unsigned int row = 10;
        if (form.thermal)
          patch.data(row++, 0) = temperature(a);
        if (form.plastic)
          patch.data(row++, 0) = plastic_strain(a);
        if (dummies)
          patch.data(row++, 0) = is_dummy(a);
        if (form.ale)
          {
            patch.data(row++, 0) = material_jacobian(a);
            for (unsigned int i = 0; i < 3; ++i)
              patch.data(row++, 0) =
                material_position(a)[i] - pair_graph.chi[3 * a + i];
          }
      }

    last_output_time = t;
    const std::string base =
      "solution_" + Utilities::int_to_string(output_number, 4);
    const std::string directory = prm.output_directory + "/";
    const std::string tag       = std::to_string(rank);
    std::string       error;

    if (prm.output_format == "hdf5")
      {
        check_output_parameters();

        // The file is written by all ranks under a temporary name, synced
        // by every rank (HDF5 closes it without an fsync), and renamed by
        // rank 0 once all are done; only then is it named in the XDMF
        // series, which is itself written atomically. A kill at any moment
        // thus leaves only complete .h5 files under their final names, and
        // an XDMF file that names only files that exist.
        const std::string file      = base + ".h5";
        const std::string temporary = directory + file + ".tmp";
        // (not filtered: particles that share a position stay apart; the
        // vectors as three components, as XDMF wants them)
        DataOutBase::DataOutFilter filter(
          DataOutBase::DataOutFilterFlags(false, true));
        DataOutBase::write_filtered_data(patches, names, vectors, filter);
        try
          {
            DataOutBase::write_hdf5_parallel(patches, filter, temporary, comm);
          }
        catch (const std::exception &)
          {
            // (deal.II's ExcIO says no more than that HDF5 failed, and
            // HDF5's own messages on the standard error seldom say why:
            // a full disk is the usual reason, so give the free space)
            std::error_code ec;
            const auto      space = std::filesystem::space(directory, ec);
            error = "cannot write output file '" + full_path(directory + file) +
                    "': the HDF5 library failed to write '" + temporary +
                    "' (its messages above; " +
                    (ec ? std::string("the free space is unknown") :
                          std::to_string(space.available) +
                            " bytes are free on its file system") +
                    ")";
          }
        try
          {
            if (error.empty())
              sync_file(temporary);
          }
        catch (const OutputError &e)
          {
            error = e.what();
          }
        // (collective, and a barrier: every rank's data is on the disk)
        try
          {
            throw_output_error_on_all_ranks(error, comm);
          }
        catch (const OutputError &)
          {
            // a failed write leaves no temporary behind (as
            // write_file_atomically() does)
            std::error_code ignored;
            if (rank == 0)
              std::filesystem::remove(temporary, ignored);
            throw;
          }
        if (rank == 0)
          try
            {
              rename_onto(temporary, directory + file);
              pvd_records.emplace_back(t, file);
              write_file_atomically(directory + "solution.xdmf",
                                    tag,
                                    [&](std::ostream &out) {
                                      write_xdmf(out,
                                                 series_of(pvd_records, ".h5"),
                                                 pair_graph.n_global,
                                                 filter);
                                    });
            }
          catch (const OutputError &e)
            {
              error = e.what();
            }
        throw_output_error_on_all_ranks(error, comm);
        ++output_number;
        return;
      }

    DataOutBase::VtkFlags flags;
    flags.time  = t;
    flags.cycle = step_number;

    // Each file is written under a temporary name and renamed when complete
    // (write_file_atomically), and a file is written only once those it
    // names exist: the pieces on every rank, then the PVTU joining them, then
    // the .pvd listing it. A kill at any moment thus leaves only complete
    // files under the final names, and a .pvd that names only files that
    // exist. A write that fails on any rank stops every rank (OutputError).
    try
      {
        write_file_atomically(
          directory + base + "." + Utilities::int_to_string(rank, 3) + ".vtu",
          tag,
          [&](std::ostream &out) {
            DataOutBase::write_vtu(patches, names, vectors, flags, out);
          });
      }
    catch (const OutputError &e)
      {
        error = e.what();
      }
    throw_output_error_on_all_ranks(error, comm);

    if (rank == 0)
      try
        {
          std::vector<std::string> pieces;
          for (unsigned int r = 0; r < size; ++r)
            pieces.push_back(base + "." + Utilities::int_to_string(r, 3) +
                             ".vtu");
          write_file_atomically(directory + base + ".pvtu",
                                tag,
                                [&](std::ostream &out) {
                                  DataOutBase::write_pvtu_record(
                                    out, pieces, names, vectors, flags);
                                });
          pvd_records.emplace_back(t, base + ".pvtu");
          write_file_atomically(
            directory + "solution.pvd", tag, [&](std::ostream &out) {
              DataOutBase::write_pvd_record(out,
                                            series_of(pvd_records, ".pvtu"));
            });
        }
      catch (const OutputError &e)
        {
          error = e.what();
        }
    throw_output_error_on_all_ranks(error, comm);
    ++output_number;
  }

} // namespace alesph
