#include <deal.II/base/mpi.h>
#include <deal.II/base/symmetric_tensor.h>

#include <alesph/base/exceptions.h>
#include <alesph/base/tensor_ops.h>
#include <alesph/solver/solver.h>

#include <algorithm>
#include <cmath>
#include <sstream>

// The reference update of the updated reference form (20) (ours where the
// paper is silent; the re-referencing of its refs. [33, 37], Refachinho de
// Campos et al. CMAME 392 (2022) 114680, Lee et al. Comput. Part. Mech. 10
// (2023) 1493; doc/forms.md, "The reference update"): when it is due, the
// current positions become the referential configuration chi, the pair
// graph (neighbours, the corrections (49), the pseudo-area vectors) is
// built again on them, and the state is re-based on it, F and v unchanged
// per particle.

namespace alesph
{
  using namespace dealii;

  double
  Solver::largest_reference_stretch() const
  {
    // max_a max(sigma_max(F_Phi), 1 / sigma_min(F_Phi)) - 1: to first
    // order, every pair distance of a's neighbourhood is its referential
    // distance times a number in [sigma_min, sigma_max]
    double worst = 1.;
    for (unsigned int a = 0; a < pair_graph.n_owned; ++a)
      {
        const double         *Fp = &fields.F_phi[9 * a];
        SymmetricTensor<2, 3> C;
        for (unsigned int i = 0; i < 3; ++i)
          for (unsigned int j = i; j < 3; ++j)
            for (unsigned int k = 0; k < 3; ++k)
              C[i][j] += Fp[3 * k + i] * Fp[3 * k + j];
        const auto   e     = eigenvalues(C); // descending
        const double s_max = std::sqrt(std::max(e[0], 0.));
        const double s_min = std::sqrt(std::max(e[2], 0.));
        worst = std::max({worst, s_max, s_min > 0. ? 1. / s_min : 1e300});
      }
    return Utilities::MPI::max(worst, comm) - 1.;
  }

  bool
  Solver::reference_update_due()
  {
    if (form.variant != Formulation::Variant::updated_reference ||
        (prm.reference_update_interval == 0 &&
         prm.reference_update_stretch == 0.))
      return false;
    if (prm.reference_update_interval > 0 &&
        step_number >= reference_step + prm.reference_update_interval)
      return true;
    return prm.reference_update_stretch > 0. &&
           largest_reference_stretch() > prm.reference_update_stretch;
  }

  Solver::ReferenceUpdate
  Solver::make_reference_update() const
  {
    AssertThrow(form.variant == Formulation::Variant::updated_reference &&
                  pair_graph.n_global == the_scene.lattice.size(),
                ExcInternalError());
    // every rank holds the whole lattice: the current positions x and the
    // volumes J_Phi Omega of the new referential configuration, per
    // lattice id (a sum of one non-zero entry per id: exact)
    const std::size_t   N = the_scene.lattice.size();
    std::vector<double> data(4 * N, 0.);
    for (unsigned int a = 0; a < pair_graph.n_owned; ++a)
      {
        const std::size_t id = pair_graph.lattice_id[a];
        for (unsigned int i = 0; i < 3; ++i)
          data[4 * id + i] = position(a)[i];
        data[4 * id + 3] =
          tensor::det(&fields.F_phi[9 * a]) * pair_graph.volume[a];
      }
    Utilities::MPI::sum(data, comm, data);
    ReferenceUpdate u;
    u.lattice = the_scene.lattice; // faces, dx, geometry: the scene's
    if (reference)
      u.lattice = reference->lattice;
    for (std::size_t i = 0; i < N; ++i)
      {
        u.lattice.position[i] =
          Point<3>(data[4 * i], data[4 * i + 1], data[4 * i + 2]);
        u.lattice.volume[i] = data[4 * i + 3];
      }
    // the probes stay on their particles
    const unsigned int  nq = the_scene.probes.size();
    std::vector<double> ids(nq, -1.);
    for (unsigned int q = 0; q < nq; ++q)
      if (probes.owns(q))
        ids[q] = double(pair_graph.lattice_id[probes.node(q)]);
    Utilities::MPI::max(ids, comm, ids);
    u.probe_ids.resize(nq);
    for (unsigned int q = 0; q < nq; ++q)
      u.probe_ids[q] = global_dof_index(ids[q]);
    u.count = reference_updates + 1;
    u.step  = step_number;
    return u;
  }

  void
  Solver::rebase_reference()
  {
    // chi_new = x: F_Phi,new = I, F_bar_Psi,new = F_bar_Psi F_Phi^{-1} =
    // F^{-1} (F = F_Phi F_bar_Psi^{-1} unchanged), J_Psi,new = J_Psi /
    // J_Phi = det F_bar_Psi,new, and the densities per referential volume
    // divided by J_Phi (Omega_new = J_Phi Omega): the momentum J_Psi rho_X
    // v and the entropy J_Psi eta_X. Mass, momenta and energies per
    // particle are unchanged up to round-off.
    for (unsigned int a = 0; a < pair_graph.n_owned; ++a)
      {
        double      *Fp    = &fields.F_phi[9 * a];
        double      *Fb    = &fields.F_psi[9 * a];
        const double J_phi = tensor::det(Fp);
        double       Fp_inv[9], Fb_new[9];
        tensor::invert(Fp, Fp_inv);
        tensor::mult(Fb, Fp_inv, Fb_new);
        for (unsigned int i = 0; i < 9; ++i)
          {
            Fb[i] = Fb_new[i];
            Fp[i] = i % 4 == 0 ? 1. : 0.;
          }
        for (unsigned int i = 0; i < 3; ++i)
          fields.momentum[3 * a + i] /= J_phi;
        if (form.thermal)
          fields.entropy[a] /= J_phi;
      }
    // v, J_Psi, F, P and P H_bar_Psi of the re-based state (a return at
    // dt = 0 from the committed plastic state, as after a restored step)
    plastic_stage_dt = 0.;
    dispatch_derived();
  }

  std::unique_ptr<Solver>
  continue_on_updated_reference(Solver              &solver,
                                const RunParameters &parameters,
                                MPI_Comm             comm,
                                std::ostream        &log)
  {
    Solver::ReferenceUpdate u       = solver.make_reference_update();
    const Solver::Snapshot  s       = solver.snapshot();
    const double            stretch = solver.largest_reference_stretch();
    const double            t       = solver.time();
    auto next = std::make_unique<Solver>(parameters, comm, log);
    if (Utilities::MPI::this_mpi_process(comm) == 0)
      log << "alesph: reference update " << u.count << " at step " << u.step
          << " (t = " << t << " s, largest stretch of F_Phi " << stretch
          << "): chi := x, the pair graph built on it" << std::endl;
    next->set_reference(std::move(u));
    next->allow_repartition(true);
    next->setup();
    next->restore(s);
    next->rebase_reference();
    return next;
  }
} // namespace alesph
