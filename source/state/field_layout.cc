#include <alesph/state/field_layout.h>

#include <stdexcept>

namespace alesph
{
  namespace
  {
    template <bool ALE, bool THERMAL>
    void
    set_offsets(FieldLayout &l)
    {
      using N             = NodeLayout<ALE, THERMAL>;
      using G             = GradientLayout<THERMAL>;
      l.node_size         = N::size;
      l.gradient_size     = G::size;
      l.velocity          = N::velocity;
      l.flux              = N::flux;
      l.position          = N::position;
      l.velocity_gradient = G::velocity_gradient;
      constexpr auto no   = FieldLayout::invalid_offset;
      l.v_hat             = ALE ? N::v_hat : no;
      l.material_velocity = ALE ? N::material_velocity : no;
      l.transport         = ALE ? N::transport : no;
      l.upwind_metric     = ALE ? N::upwind_metric : no;
      l.temperature       = THERMAL ? N::temperature : no;
      l.entropy           = THERMAL ? N::entropy : no;
      l.heat_flux         = THERMAL ? G::heat_flux : no;
    }
  } // namespace

  FieldLayout::FieldLayout(const bool ale,
                           const bool thermal,
                           const bool plastic,
                           const bool solved_motion,
                           const bool classical,
                           const bool shifting,
                           const bool updated_reference,
                           const bool eulerian)
      : ale(ale)
      , thermal(thermal)
      , plastic(plastic)
      , solved_motion(ale && solved_motion)
      , classical(classical)
      , shifting(shifting)
      , updated_reference(updated_reference)
      , eulerian(eulerian)
  {
    if ((updated_reference || eulerian) &&
        (!ale || solved_motion || shifting || (updated_reference && eulerian)))
      throw std::logic_error(
        "alesph: the updated reference and Eulerian forms are ALE forms of "
        "their own, without a solved motion or a shifting law");
    if (classical && (ale || thermal))
      throw std::logic_error(
        "alesph: the classical formulation is total Lagrangian and "
        "isothermal");
    if (shifting && (!ale || solved_motion))
      throw std::logic_error(
        "alesph: the velocity-shifting form is ALE with a shifting law, not "
        "a solved motion");
    if (ale)
      thermal ? set_offsets<true, true>(*this) :
                set_offsets<true, false>(*this);
    else
      thermal ? set_offsets<false, true>(*this) :
                set_offsets<false, false>(*this);

    using K         = FieldKind;
    using B         = FieldBlock;
    const auto node = [&](const char        *name,
                          const unsigned int n,
                          const K            kind,
                          const unsigned int offset) {
      field_list.push_back(
        {name, n, kind, B::nodes, offset, false, kind == K::evolved});
    };
    const auto owned = [&](const char        *name,
                           const unsigned int n,
                           const K            kind,
                           const bool         convected = false) {
      field_list.push_back({name,
                            n,
                            kind,
                            B::owned,
                            0,
                            convected,
                            kind == K::evolved || kind == K::history});
    };
    // the unknowns of (47), then what the stages derive from them
    owned("momentum", 3, K::evolved);
    if (!classical) // the classical form derives F from the positions
      // (22): F_Phi = I, the constant identity
      owned("F_phi", 9, eulerian ? K::derived : K::evolved);
    // (22): chi = x, the positions stay the lattice's
    node("position", 3, eulerian ? K::derived : K::evolved, position);
    if (ale)
      {
        if (!shifting) // (19): F_Psi = I, not carried
          // (20): F_bar_Psi, set by its law, not evolved
          owned("F_psi", 9, updated_reference ? K::history : K::evolved);
        // (20c): J_Psi = det F_bar_Psi
        owned("J_psi", 1, updated_reference ? K::derived : K::evolved);
        owned("material_position", 3, K::evolved);
        if (this->solved_motion)
          owned("material_momentum", 3, K::evolved);
      }
    if (thermal)
      owned("entropy", 1, K::evolved);
    if (plastic)
      {
        owned("plastic_state", 10, K::history, ale);
        owned("plastic_trial", 10, K::derived);
        owned("plastic_step_dissipation", 1, K::derived);
      }
    node("velocity", 3, K::derived, velocity);
    node(ale ? "flux_P_chi" : "first_piola", 9, K::derived, flux);
    if (ale)
      {
        node("v_hat", 3, K::derived, v_hat);
        node("material_velocity", 3, K::derived, material_velocity);
        node("transport", 3, K::derived, transport);
        node("upwind_metric", 10, K::derived, upwind_metric);
      }
    if (thermal)
      {
        node("temperature", 1, K::derived, temperature);
        node("entropy_X", 1, K::derived, entropy);
      }
    owned("F", 9, K::derived);
    owned("J", 1, K::derived);
    if (classical)
      {
        // no upwinding, so no grad v and no gradient block
        gradient_size     = 0;
        velocity_gradient = invalid_offset;
      }
    else
      field_list.push_back({"velocity_gradient",
                            9,
                            K::rate,
                            B::gradients,
                            velocity_gradient,
                            false,
                            false});
    if (thermal)
      field_list.push_back(
        {"heat_flux", 3, K::rate, B::gradients, heat_flux, false, false});
    owned("force", 3, K::rate);
    if (ale)
      {
        owned("rate_J_psi", 1, K::rate);
        owned("ale_gradients", 18, K::rate);
        if (this->solved_motion)
          {
            using M       = MaterialLayout;
            material_size = M::size;
            const auto material =
              [&](const char *name, const unsigned int n, const unsigned o) {
                field_list.push_back(
                  {name, n, K::derived, B::material, o, false, false});
              };
            material("material_stress", 9, M::stress);
            material("spring_factor", 1, M::spring);
            material("referential_density", 1, M::density);
            material("material_point", 3, M::position);
            owned("material_force", 3, K::rate);
          }
        if (plastic)
          owned("plastic_gradient", 30, K::rate);
      }
    if (thermal)
      {
        owned("rate_entropy", 1, K::rate);
        owned("temperature_gradient", 3, K::rate);
      }
  }

  const FieldInfo &
  FieldLayout::field(const std::string &name) const
  {
    for (const auto &f : field_list)
      if (f.name == name)
        return f;
    throw std::logic_error("alesph: this formulation has no field '" + name +
                           "'");
  }

  bool
  FieldLayout::has_field(const std::string &name) const
  {
    for (const auto &f : field_list)
      if (f.name == name)
        return true;
    return false;
  }
} // namespace alesph
