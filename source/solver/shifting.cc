#include <deal.II/base/mpi.h>

#include <alesph/base/tensor_ops.h>
#include <alesph/operators/internal_forces.h>
#include <alesph/operators/particle_shifting.h>
#include <alesph/solver/solver.h>

#include <cmath>
#include <type_traits>

// The velocity-shifting form (19) (doc/forms.md): its shifting law, W from
// c, and its force loop, kept out of stage.cc so that the other forms'
// stage code compiles (and rounds) as before.

namespace alesph
{
  using namespace dealii;

  double
  Solver::velocity_shifting_forces()
  {
    const auto run = [&](auto thermal) {
      constexpr bool T = decltype(thermal)::value;
      using N          = NodeLayout<true, T>;
      using G          = GradientLayout<T>;
      return pair_loops::
        internal_forces<N::size, G::size, N::upwind_metric, true>(
          pair_graph,
          fields.nodes.begin(),
          N::size,
          fields.gradients.begin(),
          G::size,
          stabilisation,
          fields.force.data());
    };
    return form.thermal ? run(std::true_type()) : run(std::false_type());
  }

  void
  Solver::shifted_material_velocity(const unsigned int a,
                                    const double      *F,
                                    double            *W) const
  {
    // W = -F^{-1} c (§4.1; (8) with F_Psi = I), none on the dummy
    // particles; tangential on the faces (Algorithm 1 step 9), so that no
    // mass crosses the free surface
    double Finv[9];
    tensor::invert(F, Finv);
    const double *c = &shift_velocity[3 * a];
    for (unsigned int i = 0; i < 3; ++i)
      W[i] = boundary.is_dummy(a) ?
               0. :
               -(Finv[3 * i] * c[0] + Finv[3 * i + 1] * c[1] +
                 Finv[3 * i + 2] * c[2]);
    boundary.make_tangential(a, W);
  }

  void
  Solver::update_shifting_velocity()
  {
    // The Fickian law (doc/forms.md; ours in this form, the law of SPH
    // particle shifting): c_a = A h |v_a| (grad C_a - F_a^-T grad C_a^0),
    // with grad C at the positions of t^n; the particles move with
    // v_hat = v - c (19e), i.e. down the concentration gradient relative
    // to the material (Fickian diffusion of the particles). The subtracted F^-T
    // grad C^0 is the lattice's own gradient (non-zero within 2h of a face)
    // carried by the deformation: zero c for a rigid motion of the lattice (the
    // patch test), and no push across a free surface
    const FieldLayout &l = fields.layout();
    const unsigned int n = pair_graph.n_owned;
    fields.nodes.update_ghost_values();
    pair_loops::concentration_gradient(pair_graph,
                                       Kernel(Kernel::parse(prm.kernel),
                                              shift_h),
                                       fields.nodes.begin(),
                                       l.node_size,
                                       l.position,
                                       shift_velocity.data());
    const double rho   = model.density();
    const auto   speed = [&](const unsigned int a) {
      const double *v = fields.node(a) + l.velocity;
      return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    };
    // U: |v_a| (local) or the body's largest |v| (maximum)
    double U_max = 0.;
    if (prm.shifting_scale == "maximum")
      {
        for (unsigned int a = 0; a < n; ++a)
          if (!boundary.is_dummy(a))
            U_max = std::max(U_max, speed(a));
        U_max = Utilities::MPI::max(U_max, comm);
      }
    for (unsigned int a = 0; a < n; ++a)
      {
        double       *node = fields.node(a);
        const double *v    = node + l.velocity;
        const double *Fa   = &fields.F[9 * a];
        const double  U    = prm.shifting_scale == "maximum" ? U_max : speed(a);
        double        Finv[9];
        tensor::invert(Fa, Finv);
        const double *g0 = &reference_concentration_gradient[3 * a];
        double       *c  = &shift_velocity[3 * a];
        const double  s  = prm.shifting_coefficient * shift_h * U;
        for (unsigned int i = 0; i < 3; ++i) // F^-T grad C^0
          c[i] = s * (c[i] - (Finv[i] * g0[0] + Finv[3 + i] * g0[1] +
                              Finv[6 + i] * g0[2]));
        // the derived node data of t^n with the new W: v_hat = v + F W,
        // H_Psi^T W = W, the upwinding's w = W, P_chi = P + rho v (x) W
        // (P from the old P_chi and W)
        double *W = node + l.material_velocity;
        double  W_old[3];
        for (unsigned int i = 0; i < 3; ++i)
          W_old[i] = W[i];
        shifted_material_velocity(a, Fa, W);
        for (unsigned int i = 0; i < 3; ++i)
          {
            node[l.v_hat + i] =
              v[i] +
              (Fa[3 * i] * W[0] + Fa[3 * i + 1] * W[1] + Fa[3 * i + 2] * W[2]);
            node[l.transport + i] = W[i];
            for (unsigned int j = 0; j < 3; ++j)
              node[l.flux + 3 * i + j] += rho * v[i] * (W[j] - W_old[j]);
          }
        pair_loops::upwind_metric(fields.material_deformation(a),
                                  fields.J_psi[a],
                                  W,
                                  rho,
                                  node + l.upwind_metric);
      }
  }
} // namespace alesph
