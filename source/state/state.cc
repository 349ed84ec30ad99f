#include <alesph/discretisation/huge_pages.h>
#include <alesph/state/state.h>

#include <cstring>
#include <stdexcept>

namespace alesph
{
  void
  State::reinit(const PairGraph &graph, const FieldLayout &layout)
  {
    field_layout         = layout;
    n_owned_nodes        = graph.n_owned;
    const unsigned int n = n_owned_nodes;
    graph.reinit_vector(nodes, layout.node_size);
    if (layout.gradient_size > 0)
      graph.reinit_vector(gradients, layout.gradient_size);
    else
      gradients.reinit(0);
    if (layout.solved_motion)
      graph.reinit_vector(material, layout.material_size);
    else
      material.reinit(0);
    if (layout.ale && layout.plastic)
      graph.reinit_vector(plastic_ghosted, 10);
    else
      plastic_ghosted.reinit(0);

    const auto sized = [n](std::vector<double> &v,
                           const unsigned int   components,
                           const bool           exists,
                           const double         value = 0.) {
      if (exists)
        {
          memory::reserve_huge(v, components * n);
          v.assign(components * n, value);
        }
      else
        v.clear();
    };
    sized(momentum, 3, true);
    sized(F_phi, 9, !layout.classical);
    sized(F, 9, true);
    sized(J, 1, true, 1.);
    sized(force, 3, true);
    sized(F_psi, 9, layout.ale && !layout.shifting);
    sized(J_psi, 1, layout.ale, 1.);
    sized(material_position, 3, layout.ale);
    sized(rate_J_psi, 1, layout.ale);
    sized(ale_gradients, 18, layout.ale);
    sized(entropy, 1, layout.thermal);
    sized(rate_entropy, 1, layout.thermal);
    sized(temperature_gradient, 3, layout.thermal);
    sized(material_momentum, 3, layout.solved_motion);
    sized(material_force, 3, layout.solved_motion);
    sized(plastic_gradient, 30, layout.ale && layout.plastic);
    plastic.assign(layout.plastic ? n : 0, HenckyPlasticity::State());
    plastic_trial = plastic_base = plastic;
    sized(plastic_step_dissipation, 1, layout.plastic);

    owned_evolved.clear();
    const auto add = [&](const char *name, std::vector<double> &v) {
      owned_evolved.push_back({name, &v, {}});
    };
    add("momentum", momentum);
    if (!layout.classical && !layout.eulerian) // (22): F_Phi = I
      add("F_phi", F_phi);
    if (layout.ale)
      {
        if (!layout.shifting) // (20): F_bar_Psi, a history field
          add("F_psi", F_psi);
        if (!layout.updated_reference) // (20c): J_Psi = det F_bar_Psi
          add("J_psi", J_psi);
        add("material_position", material_position);
        if (layout.solved_motion)
          add("material_momentum", material_momentum);
      }
    if (layout.thermal)
      add("entropy", entropy);
    for (const auto &f : owned_evolved)
      if (!layout.has_field(f.name))
        throw std::logic_error("alesph: State and FieldLayout disagree on '" +
                               f.name + "'");
    memory::reserve_huge(position_base, 3 * n);
    position_base.assign(3 * n, 0.);
  }

  void
  State::save_base()
  {
    for (auto &f : owned_evolved)
      f.base = *f.values;
    const unsigned int s = field_layout.node_size, o = field_layout.position;
    const double      *x = nodes.begin();
    for (unsigned int a = 0; a < n_owned_nodes; ++a)
      for (unsigned int i = 0; i < 3; ++i)
        position_base[3 * a + i] = x[s * a + o + i];
    if (field_layout.plastic)
      plastic_base = plastic;
  }

  void
  State::restore_base()
  {
    for (auto &f : owned_evolved)
      *f.values = f.base;
    const unsigned int s = field_layout.node_size, o = field_layout.position;
    double            *x = nodes.begin();
    for (unsigned int a = 0; a < n_owned_nodes; ++a)
      for (unsigned int i = 0; i < 3; ++i)
        x[s * a + o + i] = position_base[3 * a + i];
    if (field_layout.plastic)
      plastic = plastic_base;
  }

  const std::vector<double> &
  State::base(const std::string &name) const
  {
    if (name == "position")
      return position_base;
    for (const auto &f : owned_evolved)
      if (f.name == name)
        return f.base;
    throw std::logic_error("alesph: no evolved field '" + name + "'");
  }

  namespace
  {
    void
    append(std::vector<char> &out, const void *data, const std::size_t bytes)
    {
      const char *c = static_cast<const char *>(data);
      out.insert(out.end(), c, c + bytes);
    }

    void
    append_field(std::vector<char> &out,
                 const std::string &name,
                 const void        *data,
                 const std::size_t  bytes)
    {
      const std::uint64_t name_size = name.size(), size = bytes;
      append(out, &name_size, sizeof(name_size));
      append(out, name.data(), name.size());
      append(out, &size, sizeof(size));
      append(out, data, bytes);
    }

    std::size_t
    read_field(const std::vector<char> &in,
               std::size_t              pos,
               const std::string       &name,
               void                    *data,
               const std::size_t        bytes)
    {
      const auto read = [&](void *to, const std::size_t n) {
        if (pos + n > in.size())
          throw std::runtime_error("alesph: state data end before field '" +
                                   name + "'");
        std::memcpy(to, in.data() + pos, n);
        pos += n;
      };
      std::uint64_t name_size = 0, size = 0;
      read(&name_size, sizeof(name_size));
      std::string stored(name_size, ' ');
      read(stored.data(), name_size);
      read(&size, sizeof(size));
      if (stored != name || size != bytes)
        throw std::runtime_error(
          "alesph: state data hold field '" + stored + "' (" +
          std::to_string(size) + " bytes) where '" + name + "' (" +
          std::to_string(bytes) + " bytes) was expected");
      read(data, bytes);
      return pos;
    }
  } // namespace

  void
  State::serialize(std::vector<char> &out, const bool derived) const
  {
    for (const auto &f : owned_evolved)
      append_field(out,
                   f.name,
                   f.values->data(),
                   f.values->size() * sizeof(double));
    std::vector<double> x(3 * n_owned_nodes);
    const unsigned int  s = field_layout.node_size, o = field_layout.position;
    for (unsigned int a = 0; a < n_owned_nodes; ++a)
      for (unsigned int i = 0; i < 3; ++i)
        x[3 * a + i] = nodes.local_element(s * a + o + i);
    append_field(out, "position", x.data(), x.size() * sizeof(double));
    if (field_layout.plastic)
      append_field(out,
                   "plastic_state",
                   plastic.data(),
                   plastic.size() * sizeof(HenckyPlasticity::State));
    if (derived)
      {
        append_field(out,
                     "nodes",
                     nodes.begin(),
                     std::size_t(n_owned_nodes) * field_layout.node_size *
                       sizeof(double));
        append_field(out, "F", F.data(), F.size() * sizeof(double));
        append_field(out, "J", J.data(), J.size() * sizeof(double));
        // the solved motion's material stress records (42)-(46), derived
        // like the nodes: without them a resumed run's first stage had no
        // material forces (50) (the resume does not re-evaluate the state)
        if (field_layout.solved_motion)
          append_field(out,
                       "material",
                       material.begin(),
                       std::size_t(n_owned_nodes) * field_layout.material_size *
                         sizeof(double));
      }
  }

  std::size_t
  State::deserialize(const std::vector<char> &in,
                     std::size_t              pos,
                     const bool               derived)
  {
    for (auto &f : owned_evolved)
      pos = read_field(
        in, pos, f.name, f.values->data(), f.values->size() * sizeof(double));
    std::vector<double> x(3 * n_owned_nodes);
    pos = read_field(in, pos, "position", x.data(), x.size() * sizeof(double));
    const unsigned int s = field_layout.node_size, o = field_layout.position;
    for (unsigned int a = 0; a < n_owned_nodes; ++a)
      for (unsigned int i = 0; i < 3; ++i)
        nodes.local_element(s * a + o + i) = x[3 * a + i];
    if (field_layout.plastic)
      pos = read_field(in,
                       pos,
                       "plastic_state",
                       plastic.data(),
                       plastic.size() * sizeof(HenckyPlasticity::State));
    if (derived)
      {
        pos = read_field(in,
                         pos,
                         "nodes",
                         nodes.begin(),
                         std::size_t(n_owned_nodes) * field_layout.node_size *
                           sizeof(double));
        pos = read_field(in, pos, "F", F.data(), F.size() * sizeof(double));
        pos = read_field(in, pos, "J", J.data(), J.size() * sizeof(double));
        if (field_layout.solved_motion)
          pos = read_field(in,
                           pos,
                           "material",
                           material.begin(),
                           std::size_t(n_owned_nodes) *
                             field_layout.material_size * sizeof(double));
      }
    return pos;
  }
  std::vector<std::pair<std::string, std::size_t>>
  State::memory_breakdown() const
  {
    const auto bytes = [](const auto &v) { return v.size() * sizeof(v[0]); };
    // the vectors' values (owned and ghost) and their import buffers;
    // the partitioners are the graph's and counted there
    const auto ghosted = [](const Vector &v) -> std::size_t {
      const auto &p = v.get_partitioner();
      if (!p || v.size() == 0)
        return 0;
      return sizeof(double) * (std::size_t(p->locally_owned_size()) +
                               p->n_ghost_indices() + p->n_import_indices());
    };
    std::size_t owned =
      bytes(momentum) + bytes(F_phi) + bytes(F_psi) + bytes(J_psi) +
      bytes(material_position) + bytes(entropy) + bytes(material_momentum) +
      bytes(F) + bytes(J) + bytes(plastic) + bytes(plastic_trial) +
      bytes(plastic_step_dissipation) + bytes(force) + bytes(rate_J_psi) +
      bytes(rate_entropy) + bytes(ale_gradients) + bytes(temperature_gradient) +
      bytes(material_force) + bytes(plastic_gradient);
    std::size_t base = bytes(position_base) + bytes(plastic_base);
    for (const auto &f : owned_evolved)
      base += bytes(f.base);
    return {{"ghosted_vectors",
             ghosted(nodes) + ghosted(gradients) + ghosted(material) +
               ghosted(plastic_ghosted)},
            {"owned_fields", owned},
            {"base_state", base}};
  }
} // namespace alesph
