#include <deal.II/base/data_out_base.h>
#include <deal.II/base/hdf5.h>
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
//   together, straight from the particle arrays (a hyperslab of each
//   dataset per rank, collective MPI-IO through deal.II's HDF5 wrappers),
//   and the XDMF time series solution.xdmf. The datasets are those of
//   deal.II's DataOutBase::write_hdf5_parallel for vertices (nodes, cells,
//   one per field, doubles), which this path replaced: that writer's
//   DataOutFilter cost 5-6 s of each output at 5e6 particles
//   (doc/large_runs.md).
// Every file is written atomically (io/atomic_file.h): a killed run leaves
// no torn output, and a series file names only complete files.

namespace alesph
{
  using namespace dealii;

  namespace
  {
    /** What one output field holds (Solver::write_output()). */
    enum class OutputQuantity
    {
      displacement, // Phi - Psi: the material point's displacement
      velocity,
      pressure, // tr(sigma) / 3, positive in tension
      von_mises_stress,
      jacobian,
      particle_id,
      temperature,
      plastic_strain,
      dummy,
      material_jacobian,    // J_Psi
      material_velocity,    // W
      material_displacement // Psi - chi
    };

    /** One output field: its name in the files and its components. */
    struct OutputField
    {
      OutputQuantity quantity;
      std::string    name;
      unsigned int   n_components;
    };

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
     * (Polyvertex) per file, with the datasets @p fields (the same in every
     * file of a run). The entries are deal.II's XDMFEntry; the frame around
     * them is the one of DataOutInterface::write_xdmf_file(), which needs a
     * DataOut.
     */
    void
    write_xdmf(std::ostream                                      &out,
               const std::vector<std::pair<double, std::string>> &series,
               const std::uint64_t                                n_particles,
               const std::vector<OutputField>                    &fields)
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
          for (const auto &field : fields)
            entry.add_attribute(field.name, field.n_components);
          out << entry.get_xdmf_content(3, ReferenceCells::Vertex);
        }
      out << "    </Grid>\n"
          << "  </Domain>\n"
          << "</Xdmf>\n";
    }
  } // namespace

  void
  Solver::write_output()
  {
    TimerOutput::Scope scope(computing_timer, "output");
    const unsigned int n    = pair_graph.n_owned;
    const unsigned int rank = Utilities::MPI::this_mpi_process(comm);
    const unsigned int size = Utilities::MPI::n_mpi_processes(comm);

    using Q                         = OutputQuantity;
    std::vector<OutputField> fields = {{Q::displacement, "displacement", 3},
                                       {Q::velocity, "velocity", 3},
                                       {Q::pressure, "pressure", 1},
                                       {Q::von_mises_stress,
                                        "von_mises_stress",
                                        1},
                                       {Q::jacobian, "J", 1},
                                       {Q::particle_id, "particle_id", 1}};
    if (form.thermal)
      fields.push_back({Q::temperature, "temperature", 1});
    if (form.plastic)
      fields.push_back({Q::plastic_strain, "plastic_strain", 1});
    if (the_scene.dummy_region)
      fields.push_back({Q::dummy, "dummy", 1});
    if (form.ale)
      {
        fields.push_back({Q::material_jacobian, "J_Psi", 1});
        fields.push_back({Q::material_velocity, "material_velocity", 3});
        fields.push_back(
          {Q::material_displacement, "material_displacement", 3});
      }

    // Cauchy stress sigma = P F^T / J: pressure = tr(sigma) / 3 (mean
    // stress, positive in tension, = kappa (J - 1) for (85)) and the von
    // Mises stress sqrt(3/2 dev sigma : dev sigma), both of one pass
    std::vector<double> stress(2 * n);
    for (unsigned int a = 0; a < n; ++a)
      {
        double P[9];
        first_piola(a, P);
        const double *Fa = deformation_gradient(a);
        const double  Ja = jacobian(a);
        double        sigma[9];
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
        stress[2 * a]     = pm;
        stress[2 * a + 1] = std::sqrt(1.5 * dd);
      }

    // The values of @p field at the owned particles to @p out, particle by
    // particle (n x n_components)
    const auto fill = [&](const OutputField &field, double *out) {
      switch (field.quantity)
        {
          case Q::displacement: // of the material point at the node
            for (unsigned int a = 0; a < n; ++a)
              {
                const double *x = position(a);
                const double *X = material_point(a);
                for (unsigned int i = 0; i < 3; ++i)
                  out[3 * a + i] = x[i] - X[i];
              }
            break;
          case Q::velocity:
            for (unsigned int a = 0; a < n; ++a)
              for (unsigned int i = 0; i < 3; ++i)
                out[3 * a + i] = velocity(a)[i];
            break;
          case Q::pressure:
            for (unsigned int a = 0; a < n; ++a)
              out[a] = stress[2 * a];
            break;
          case Q::von_mises_stress:
            for (unsigned int a = 0; a < n; ++a)
              out[a] = stress[2 * a + 1];
            break;
          case Q::jacobian:
            for (unsigned int a = 0; a < n; ++a)
              out[a] = jacobian(a);
            break;
          case Q::particle_id:
            for (unsigned int a = 0; a < n; ++a)
              out[a] = pair_graph.lattice_id[a];
            break;
          case Q::temperature:
            for (unsigned int a = 0; a < n; ++a)
              out[a] = temperature(a);
            break;
          case Q::plastic_strain:
            for (unsigned int a = 0; a < n; ++a)
              out[a] = plastic_strain(a);
            break;
          case Q::dummy:
            for (unsigned int a = 0; a < n; ++a)
              out[a] = is_dummy(a);
            break;
          case Q::material_jacobian:
            for (unsigned int a = 0; a < n; ++a)
              out[a] = material_jacobian(a);
            break;
          case Q::material_velocity: // W = dPsi/dt at fixed chi (6)
            for (unsigned int a = 0; a < n; ++a)
              for (unsigned int i = 0; i < 3; ++i)
                out[3 * a + i] = this->fields.node(
                  a)[this->fields.layout().material_velocity + i];
            break;
          case Q::material_displacement:
            for (unsigned int a = 0; a < n; ++a)
              for (unsigned int i = 0; i < 3; ++i)
                out[3 * a + i] =
                  material_position(a)[i] - pair_graph.chi[3 * a + i];
            break;
        }
    };

    last_output_time = t;
    const std::string base =
      "solution_" + Utilities::int_to_string(output_number, 4);
    const std::string directory = prm.output_directory + "/";
    const std::string tag       = std::to_string(rank);
    std::string       error;

    if (prm.output_format == "hdf5")
      {
        // The file is written by all ranks under a temporary name, synced
        // by every rank (HDF5 closes it without an fsync), and renamed by
        // rank 0 once all are done; only then is it named in the XDMF
        // series, which is itself written atomically. A kill at any moment
        // thus leaves only complete .h5 files under their final names, and
        // an XDMF file that names only files that exist.
        const std::string file      = base + ".h5";
        const std::string temporary = directory + file + ".tmp";
        // this rank's first row: the particles of the ranks before it
        std::uint64_t       offset = 0;
        const std::uint64_t owned  = n;
        MPI_Exscan(&owned, &offset, 1, MPI_UINT64_T, MPI_SUM, comm);
        if (rank == 0)
          offset = 0; // (MPI_Exscan leaves rank 0's result undefined)
        const std::uint64_t n_global = Utilities::MPI::sum(owned, comm);
        try
          {
            // (collective: every rank creates every dataset and writes its
            // rows of it, none if it owns no particle)
            HDF5::File h5(temporary, HDF5::File::FileAccessMode::create, comm);
            std::vector<double> values;
            values.reserve(3 * std::size_t(n));
            const auto write = [&](const std::string &name,
                                   const unsigned int n_components,
                                   const auto        &data) {
              using Number = typename std::decay_t<decltype(data)>::value_type;
              auto dataset = h5.create_dataset<Number>(name,
                                                       {hsize_t(n_global),
                                                        hsize_t(n_components)});
              if (n > 0)
                dataset.write_hyperslab(
                  data,
                  std::vector<hsize_t>{hsize_t(offset), 0},
                  std::vector<hsize_t>{hsize_t(n), hsize_t(n_components)});
              else
                dataset.template write_none<Number>();
            };
            // the particles as vertices: positions and the vertex numbers
            values.resize(3 * std::size_t(n));
            for (unsigned int a = 0; a < n; ++a)
              for (unsigned int i = 0; i < 3; ++i)
                values[3 * a + i] = position(a)[i];
            write("nodes", 3, values);
            {
              std::vector<unsigned int> cells(n);
              for (unsigned int a = 0; a < n; ++a)
                cells[a] = static_cast<unsigned int>(offset + a);
              write("cells", 1, cells);
            }
            for (const auto &field : fields)
              {
                values.resize(field.n_components * std::size_t(n));
                fill(field, values.data());
                write(field.name, field.n_components, values);
              }
          }
        catch (const std::exception &)
          {
            // (deal.II's HDF5 wrappers say no more than that HDF5 failed,
            // and HDF5's own messages on the standard error seldom say
            // why: a full disk is the usual reason, so give the free space)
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
                                                 n_global,
                                                 fields);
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

    // VTU: one patch (a vertex) per particle, the fields as its data
    std::vector<std::string> names;
    std::vector<
      std::tuple<unsigned int,
                 unsigned int,
                 std::string,
                 DataComponentInterpretation::DataComponentInterpretation>>
      vectors;
    for (const auto &field : fields)
      {
        if (field.n_components == 3)
          vectors.emplace_back(
            names.size(),
            names.size() + 2,
            field.name,
            DataComponentInterpretation::component_is_part_of_vector);
        for (unsigned int c = 0; c < field.n_components; ++c)
          names.push_back(field.name);
      }
    std::vector<DataOutBase::Patch<0, 3>> patches(n);
    for (unsigned int a = 0; a < n; ++a)
      {
        auto         &patch = patches[a];
        const double *x     = position(a);
        patch.vertices[0]   = Point<3>(x[0], x[1], x[2]);
        patch.patch_index   = a;
        patch.data.reinit(names.size(), 1);
      }
    {
      std::vector<double> values(3 * std::size_t(n));
      unsigned int        row = 0;
      for (const auto &field : fields)
        {
          fill(field, values.data());
          for (unsigned int a = 0; a < n; ++a)
            for (unsigned int c = 0; c < field.n_components; ++c)
              patches[a].data(row + c, 0) = values[field.n_components * a + c];
          row += field.n_components;
        }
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
