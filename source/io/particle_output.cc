#include <deal.II/base/data_out_base.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/utilities.h>

#include <alesph/io/atomic_file.h>
#include <alesph/solver/solver.h>

#include <cmath>
#include <string>

// Particle output for ParaView (README, "Output"): one VTU per rank and
// output time, a PVTU that joins them, and the .pvd time series, with the
// fields at the particles' current positions. Every file is written
// atomically (io/atomic_file.h): a killed run leaves no torn output.

namespace alesph
{
  using namespace dealii;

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
    DataOutBase::VtkFlags flags;
    flags.time  = t;
    flags.cycle = step_number;
    const std::string base =
      "solution_" + Utilities::int_to_string(output_number, 4);
    const std::string directory = prm.output_directory + "/";
    const std::string tag       = std::to_string(rank);

    // Each file is written under a temporary name and renamed when complete
    // (write_file_atomically), and a file is written only once those it
    // names exist: the pieces on every rank, then the PVTU joining them, then
    // the .pvd listing it. A kill at any moment thus leaves only complete
    // files under the final names, and a .pvd that names only files that
    // exist. A write that fails on any rank stops every rank (OutputError).
    std::string error;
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
              DataOutBase::write_pvd_record(out, pvd_records);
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
