// SPH discretisation: kernel normalisation, neighbour lists against a brute
// force search, and the corrected gradient exact for linear fields at
// interior and boundary particles (DESIGN §4), on 1 and 2 ranks; the
// exchange of a subset of the ghost rows (RowExchange, multirate's levels).

#include <alesph/base/tensor_ops.h>
#include <alesph/discretisation/row_exchange.h>
#include <alesph/discretisation/sph_graph_builder.h>
#include <alesph/operators/gradient.h>
#include <alesph/operators/internal_forces.h>

#include <cstdlib>
#include <iostream>

#include "linear_field.h"
#include "tests.h"

using namespace alesph;
using namespace dealii;

namespace
{
  /**
   * Largest relative error of the corrected gradient of the linear field
   * f = A chi + c, at interior and at boundary particles (global).
   */
  std::pair<double, double>
  linear_gradient_error(const PairGraph &g, MPI_Comm comm)
  {
    const std::vector<double> e = testing::linear_field_gradient_errors(g);
    double                    err_interior = 0, err_boundary = 0;
    for (unsigned int a = 0; a < g.n_owned; ++a)
      {
        double &target = g.faces[a] ? err_boundary : err_interior;
        target         = std::max(target, e[a]);
      }
    return {Utilities::MPI::max(err_interior, comm),
            Utilities::MPI::max(err_boundary, comm)};
  }

  /**
   * Largest difference, relative to the largest entry, between the
   * gradients of the nonlinear field f = (sin, cos, sin)(chi . k) on two
   * graphs of the same lattice and numbering (global).
   */
  double
  gradient_difference(const PairGraph &g1, const PairGraph &g2, MPI_Comm comm)
  {
    std::vector<std::vector<double>> grads;
    for (const PairGraph *g : {&g1, &g2})
      {
        LinearAlgebra::distributed::Vector<double> f;
        g->reinit_vector(f, 3);
        for (unsigned int a = 0; a < g->n_owned; ++a)
          {
            const double *x            = &g->chi[3 * a];
            const double  s            = 1.3 * x[0] - 0.7 * x[1] + 2.1 * x[2];
            f.local_element(3 * a)     = std::sin(s);
            f.local_element(3 * a + 1) = std::cos(2. * s);
            f.local_element(3 * a + 2) = std::sin(s) * x[1];
          }
        f.update_ghost_values();
        grads.emplace_back(9 * g->n_owned);
        pair_loops::velocity_gradient(*g, f.begin(), 3, grads.back().data(), 9);
      }
    double diff = 0, scale = 0;
    for (std::size_t i = 0; i < grads[0].size(); ++i)
      {
        diff  = std::max(diff, std::abs(grads[0][i] - grads[1][i]));
        scale = std::max(scale, std::abs(grads[0][i]));
      }
    return Utilities::MPI::max(diff, comm) / Utilities::MPI::max(scale, comm);
  }

  void
  check_kernel(const Kernel::Type type, const std::string &name)
  {
    const double h = 0.37;
    Kernel       k(type, h);
    // integral of W over R^3 by composite Simpson on [0, 2h]
    const unsigned int n  = 4000;
    const double       dr = k.support_radius() / n;
    double             I  = 0;
    for (unsigned int i = 0; i <= n; ++i)
      {
        const double r = i * dr;
        const double w = (i == 0 || i == n) ? 1. : (i % 2 ? 4. : 2.);
        I += w * 4. * M_PI * r * r * k.value(r);
      }
    I *= dr / 3.;
    double max_fd = 0;
    for (double r = 0.01 * h; r < 1.99 * h; r += 0.013 * h)
      {
        const double e  = 1e-6 * h;
        const double fd = (k.value(r + e) - k.value(r - e)) / (2 * e);
        max_fd          = std::max(max_fd,
                          std::abs(fd - k.derivative(r)) /
                            std::abs(k.derivative(0.5 * h)));
      }
    deallog << name << ": integral over R^3 equals 1 to 1e-10: "
            << testing::yes_no(std::abs(I - 1.) < 1e-10)
            << ", derivative matches finite differences to 1e-6: "
            << testing::yes_no(max_fd < 1e-6) << ", zero outside 2h: "
            << testing::yes_no(k.value(2. * h) == 0. && k.value(3 * h) == 0.)
            << std::endl;
  }

  void
  check_graph(const Lattice &lattice, const std::string &name, MPI_Comm comm)
  {
    for (const auto corr : {SphGraphParameters::Correction::mixed,
                            SphGraphParameters::Correction::gradient,
                            SphGraphParameters::Correction::none})
      {
        SphGraphParameters gp;
        gp.correction = corr;
        SphGraphDiagnostics diag;
        const PairGraph     g       = build_sph_graph(lattice, gp, comm, &diag);
        const double        support = 2. * g.h;

        // neighbour lists against brute force over the whole lattice
        unsigned int mismatches = 0;
        for (unsigned int a = 0; a < g.n_owned; ++a)
          {
            const auto &xa = lattice.position[g.lattice_id[a]];
            std::vector<global_dof_index> brute;
            for (std::size_t b = 0; b < lattice.size(); ++b)
              if (b != g.lattice_id[a] &&
                  xa.distance(lattice.position[b]) < support)
                brute.push_back(b);
            if (brute != diag.neighbours[a])
              ++mismatches;
          }
        const unsigned int checked = Utilities::MPI::sum(g.n_owned, comm);
        mismatches                 = Utilities::MPI::sum(mismatches, comm);

        // gradient of a linear field f = A chi + c
        const auto [err_interior, err_boundary] =
          linear_gradient_error(g, comm);
        const char *cname =
          corr == SphGraphParameters::Correction::mixed ?
            "mixed" :
            (corr == SphGraphParameters::Correction::gradient ? "gradient" :
                                                                "none");
        deallog << name << ", correction " << cname << ": "
                << "neighbour lists equal brute force for all " << checked
                << " particles: " << testing::yes_no(mismatches == 0)
                << std::endl;
        deallog << name << ", correction " << cname
                << ": gradient of a linear field exact to 1e-12 at interior "
                   "particles: "
                << testing::yes_no(err_interior < 1e-12)
                << ", at boundary particles: "
                << testing::yes_no(err_boundary < 1e-12) << std::endl;

        // a lean graph (no per-pair vectors, no full list): the gradient
        // over the force loop's lists equals the full list's to round-off
        gp.all_pair_vectors  = false;
        const PairGraph lean = build_sph_graph(lattice, gp, comm);
        const auto [lean_interior, lean_boundary] =
          linear_gradient_error(lean, comm);
        const double diff = gradient_difference(g, lean, comm);
        deallog << name << ", correction " << cname
                << ", lean graph: no full list: "
                << testing::yes_no(!lean.has_full_list() && g.has_full_list())
                << ", gradient equals the full list's to 1e-13: "
                << testing::yes_no(diff < 1e-13)
                << ", linear exactness as with the full list: "
                << testing::yes_no(
                     (lean_interior < 1e-12) == (err_interior < 1e-12) &&
                     (lean_boundary < 1e-12) == (err_boundary < 1e-12))
                << std::endl;
        if (std::getenv("ALESPH_TEST_VERBOSE"))
          std::cerr << name << " " << cname << " lean diff " << diff
                    << std::endl;
      }
  }
} // namespace

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  testing::initlog();

  check_kernel(Kernel::Type::wendland_c2, "wendland_c2");
  check_kernel(Kernel::Type::cubic_spline, "cubic_spline");

  // anisotropic box lattice, spacings 0.2, 0.25, 1/6, large enough for
  // several background cells per direction (ghost particles on 2 ranks)
  const unsigned int n[3] = {16, 13, 19};
  check_graph(Lattice::box(Point<3>(0, 0, 0), Point<3>(3, 3, 3), n),
              "box 16x13x19",
              MPI_COMM_WORLD);
  check_graph(Lattice::cylinder(1., 4., 6, 17, true),
              "quarter cylinder",
              MPI_COMM_WORLD);

  // boundary-consistent pair vectors: antisymmetric, linear exactness kept,
  // interior particles closed (the discrete boundary area on the boundary)
  for (const bool cylinder : {false, true})
    {
      const Lattice lattice =
        cylinder ? Lattice::cylinder(1., 4., 6, 17, true) :
                   Lattice::box(Point<3>(0, 0, 0), Point<3>(3, 3, 3), n);
      SphGraphParameters gp;
      gp.boundary_consistent = true;
      const PairGraph g      = build_sph_graph(lattice, gp, MPI_COMM_WORLD);
      const double    area   = g.dx * g.dx;
      double          anti = 0, closure = 0, total[3] = {0, 0, 0};
      for (std::size_t k = 0; k < g.n_pairs(); ++k)
        for (unsigned int i = 0; i < 3; ++i)
          anti =
            std::max(anti, std::abs(g.c_ab[3 * k + i] + g.c_ba[3 * k + i]));
      for (unsigned int a = 0; a < g.n_owned; ++a)
        for (unsigned int i = 0; i < 3; ++i)
          {
            if (g.faces[a] == 0)
              closure = std::max(closure, std::abs(g.boundary_area[3 * a + i]));
            total[i] += g.boundary_area[3 * a + i];
          }
      anti              = Utilities::MPI::max(anti, MPI_COMM_WORLD);
      closure           = Utilities::MPI::max(closure, MPI_COMM_WORLD);
      double total_norm = 0;
      for (auto &x : total)
        {
          x = Utilities::MPI::sum(x, MPI_COMM_WORLD);
          total_norm += x * x;
        }
      const auto   errors = linear_gradient_error(g, MPI_COMM_WORLD);
      const double err    = std::max(errors.first, errors.second);
      deallog << (cylinder ? "quarter cylinder" : "box 16x13x19")
              << ", boundary-consistent pairs: C_ba = -C_ab: "
              << testing::yes_no(anti == 0.)
              << ", gradient of a linear field exact to 1e-12: "
              << testing::yes_no(err < 1e-12)
              << ", interior particles closed to 1e-12 dx^2: "
              << testing::yes_no(closure < 1e-12 * area)
              << ", boundary areas sum to zero (closed surface): "
              << testing::yes_no(std::sqrt(total_norm) < 1e-10 * area)
              << std::endl;
    }

  // RowExchange: rows of width 5 and then 9 with one set-up; the chosen
  // ghost rows (those of odd global index) get their owners' values, the
  // others keep what they held
  {
    const PairGraph g =
      build_sph_graph(Lattice::box(Point<3>(0, 0, 0), Point<3>(3, 3, 3), n),
                      SphGraphParameters(),
                      MPI_COMM_WORLD);
    const auto               &part = *g.partitioner;
    std::vector<unsigned int> chosen;
    for (unsigned int b = g.n_owned; b < g.n_total(); ++b)
      if (part.local_to_global(b) % 2 == 1)
        chosen.push_back(b);
    RowExchange exchange;
    exchange.reinit(part, chosen);
    bool equal = true, untouched = true;
    for (const unsigned int width : {5u, 9u})
      {
        std::vector<double> data(width * g.n_total(), -1.);
        const auto value = [&](const unsigned int a, const unsigned int k) {
          return 1e3 * double(part.local_to_global(a)) + k + 0.25;
        };
        for (unsigned int a = 0; a < g.n_owned; ++a)
          for (unsigned int k = 0; k < width; ++k)
            data[width * a + k] = value(a, k);
        exchange.exchange(data.data(), width);
        for (unsigned int b = g.n_owned; b < g.n_total(); ++b)
          for (unsigned int k = 0; k < width; ++k)
            if (part.local_to_global(b) % 2 == 1)
              equal = equal && data[width * b + k] == value(b, k);
            else
              untouched = untouched && data[width * b + k] == -1.;
      }
    const unsigned int received =
      Utilities::MPI::sum(exchange.n_received(), MPI_COMM_WORLD);
    deallog << "row exchange of the odd ghosts, widths 5 and 9: rows "
               "received on some rank: "
            << testing::yes_no(received > 0) << ", equal to their owners': "
            << testing::yes_no(Utilities::MPI::min(int(equal), MPI_COMM_WORLD))
            << ", the other ghost rows untouched: "
            << testing::yes_no(
                 Utilities::MPI::min(int(untouched), MPI_COMM_WORLD))
            << std::endl;
  }

  // volumes of the lattices sum to the body's volume
  const auto cyl = Lattice::cylinder(1., 2., 6, 9, false);
  double     vol = 0;
  for (const double v : cyl.volume)
    vol += v;
  deallog << "cylinder particle volumes sum to pi R^2 H to 1e-12: "
          << testing::yes_no(std::abs(vol - 2. * M_PI) < 1e-12 * 2 * M_PI)
          << std::endl;
}
