// The State and its FieldLayout (doc/architecture.md, "State"):
// - per formulation the ghosted fields tile the node and gradient vectors
//   without gaps or overlaps, at the offsets the pair loops use as
//   compile-time constants (NodeLayout, GradientLayout), and only the fields
//   the formulation needs exist;
// - save_base() / restore_base() bring back every evolved and history field
//   (the position Phi in the node vector included) bit for bit, and leave
//   the derived ones alone;
// - serialize() / deserialize() round-trip a solver's state after some
//   steps bit for bit, and a state of another formulation is refused with
//   the name of the field that differs.

#include <alesph/solver/solver.h>

#include <random>
#include <stdexcept>

#include "tests.h"

using namespace alesph;
using namespace dealii;

namespace
{
  template <bool ALE, bool THERMAL>
  bool
  offsets_agree(const FieldLayout &l)
  {
    using N = NodeLayout<ALE, THERMAL>;
    using G = GradientLayout<THERMAL>;
    bool ok = l.node_size == N::size && l.gradient_size == G::size &&
              l.velocity == N::velocity && l.flux == N::flux &&
              l.position == N::position &&
              l.velocity_gradient == G::velocity_gradient;
    if (ALE)
      ok = ok && l.v_hat == N::v_hat &&
           l.material_velocity == N::material_velocity &&
           l.transport == N::transport;
    else
      ok = ok && l.v_hat == FieldLayout::invalid_offset;
    if (THERMAL)
      ok = ok && l.temperature == N::temperature && l.entropy == N::entropy &&
           l.heat_flux == G::heat_flux;
    else
      ok = ok && l.temperature == FieldLayout::invalid_offset;
    return ok;
  }

  /** Every slot of each ghosted block is covered by exactly one field. */
  bool
  tiles(const FieldLayout &l)
  {
    std::vector<int> nodes(l.node_size, 0), gradients(l.gradient_size, 0),
      material(l.material_size, 0);
    for (const auto &f : l.fields())
      {
        if (f.block == FieldBlock::owned)
          continue;
        auto &slots =
          f.block == FieldBlock::nodes ?
            nodes :
            (f.block == FieldBlock::gradients ? gradients : material);
        for (unsigned int c = 0; c < f.n_components; ++c)
          {
            if (f.offset + c >= slots.size())
              return false;
            ++slots[f.offset + c];
          }
      }
    for (const int s : nodes)
      if (s != 1)
        return false;
    for (const int s : gradients)
      if (s != 1)
        return false;
    for (const int s : material)
      if (s != 1)
        return false;
    return true;
  }

  std::vector<char>
  serialized(const State &s)
  {
    std::vector<char> out;
    s.serialize(out);
    return out;
  }
} // namespace

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  testing::initlog();
  std::ostream quiet(nullptr);

  // layouts of the formulations
  for (const bool ale : {false, true})
    for (const bool thermal : {false, true})
      for (const bool plastic : {false, true})
        for (const bool solved : {false, true})
          {
            if ((plastic && thermal) || (solved && !ale))
              continue;
            const FieldLayout l(ale, thermal, plastic, solved);
            const bool agree = ale ? (thermal ? offsets_agree<true, true>(l) :
                                                offsets_agree<true, false>(l)) :
                                     (thermal ? offsets_agree<false, true>(l) :
                                                offsets_agree<false, false>(l));
            const bool only_needed =
              l.has_field("F_psi") == ale && l.has_field("J_psi") == ale &&
              l.has_field("entropy") == thermal &&
              l.has_field("heat_flux") == thermal &&
              l.has_field("plastic_state") == plastic &&
              l.has_field("material_momentum") == solved &&
              l.has_field("plastic_gradient") == (plastic && ale) &&
              l.material_size == (solved ? MaterialLayout::size : 0u);
            bool flags = true; // evolved and history fields are checkpointed
            for (const auto &f : l.fields())
              flags =
                flags && f.checkpointed == (f.kind == FieldKind::evolved ||
                                            f.kind == FieldKind::history);
            flags =
              flags && (!plastic || l.field("plastic_state").convected == ale);
            deallog << "layout ale=" << ale << " thermal=" << thermal
                    << " plastic=" << plastic << " solved=" << solved << ": "
                    << l.node_size << " + " << l.gradient_size << " + "
                    << l.material_size << " ghosted doubles per node"
                    << ", offsets = compile-time constants: "
                    << testing::yes_no(agree)
                    << ", fields tile the ghosted blocks: "
                    << testing::yes_no(tiles(l)) << ", only the needed fields: "
                    << testing::yes_no(only_needed)
                    << ", evolved and history checkpointed: "
                    << testing::yes_no(flags) << std::endl;
          }

  // a solver's state: save/restore and serialisation
  const std::vector<std::vector<std::string>> runs = {
    {"A - Scene/Scene=twisting_column"},
    {"A - Scene/Scene=twisting_column",
     "C - Discretisation/Formulation=ale",
     "B - Material/Model=mie_gruneisen",
     "I - ALE motion/Period=0.1"}};
  std::vector<char> ale_thermal_state, tl_state;
  for (auto sets : runs)
    {
      sets.push_back("G - Output/Write VTU=false");
      sets.push_back("D - Time/Maximum steps=4");
      const RunParameters prm = testing::parameters(sets);
      Solver              solver(prm, MPI_COMM_WORLD, quiet);
      solver.setup();
      for (unsigned int k = 0; k < 4; ++k)
        solver.step();
      const State            &s    = solver.state();
      const std::vector<char> data = serialized(s);

      // a fresh state on the same graph and layout reads it back
      State copy;
      copy.reinit(solver.graph(), s.layout());
      const bool        differs_before = serialized(copy) != data;
      const std::size_t read           = copy.deserialize(data);
      const bool round_trip = read == data.size() && serialized(copy) == data;

      // save_base / restore_base on that copy, with every field perturbed
      copy.save_base();
      std::mt19937                           rng(3);
      std::uniform_real_distribution<double> u(-1, 1);
      for (auto *v : {&copy.momentum,
                      &copy.F_phi,
                      &copy.F_psi,
                      &copy.J_psi,
                      &copy.material_position,
                      &copy.entropy,
                      &copy.F})
        for (double &x : *v)
          x += u(rng);
      for (unsigned int i = 0; i < copy.nodes.locally_owned_size(); ++i)
        copy.nodes.local_element(i) += u(rng);
      const std::vector<double> F_perturbed = copy.F;
      copy.restore_base();
      const bool restored     = serialized(copy) == data;
      const bool derived_left = copy.F == F_perturbed;

      deallog << prm.formulation << ", " << prm.material
              << ": serialised state differs from a fresh one: "
              << testing::yes_no(differs_before)
              << ", reads back bit for bit: " << testing::yes_no(round_trip)
              << ", restore_base brings back every evolved field: "
              << testing::yes_no(restored)
              << ", and leaves the derived F: " << testing::yes_no(derived_left)
              << std::endl;
      (s.layout().ale ? ale_thermal_state : tl_state) = data;

      if (!s.layout().ale)
        continue;
      // the total Lagrangian layout refuses the ALE state, naming a field
      State other;
      other.reinit(solver.graph(), FieldLayout(false, false, false));
      std::string message;
      try
        {
          other.deserialize(data);
        }
      catch (const std::exception &e)
        {
          message = e.what();
        }
      deallog << "a total Lagrangian state refuses the ALE one, naming the "
                 "field: "
              << testing::yes_no(message.find("'position'") !=
                                   std::string::npos ||
                                 message.find("'F_psi'") != std::string::npos)
              << std::endl;
    }
}
