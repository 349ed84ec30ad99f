#include <deal.II/base/utilities.h>

#include <alesph/base/exceptions.h>
#include <alesph/scenes/scene_tools.h>

#include <cmath>
#include <iostream>
#include <map>
#include <sstream>

namespace alesph::scene_tools
{
  using namespace dealii;

  Probe
  probe(const std::string &name,
        const Point<3>    &p,
        const Point<3>    &axis_point,
        const unsigned int axis)
  {
    Probe pr;
    pr.name                 = name;
    pr.point                = p;
    pr.axis_point           = axis_point;
    pr.axis_direction[axis] = 1.;
    return pr;
  }

  LambdaVectorFunction::LambdaVectorFunction(
    std::function<void(const Point<3> &, double, double *)> f)
      : Function<3>(3)
      , f(std::move(f))
  {
  }

  double
  LambdaVectorFunction::value(const Point<3>    &p,
                              const unsigned int component) const
  {
    double v[3];
    f(p, this->get_time(), v);
    return v[component];
  }

  std::shared_ptr<FunctionParser<3>>
  parse_vector_function(const std::string           &parameter,
                        const std::string           &expressions,
                        const bool                   time_dependent,
                        const std::vector<Point<3>> &samples,
                        const unsigned int           n_components)
  {
    const std::string allowed =
      (n_components == 1 ? std::string("one muParser expression") :
                           (n_components == 3 ? std::string("three") :
                                                std::to_string(n_components)) +
                             " muParser expressions") +
      " in x, y, z" + std::string(time_dependent ? ", t" : "") +
      (n_components > 1 ? " separated by ';'" : "");
    auto f = std::make_shared<FunctionParser<3>>(n_components);
    // deal.II prints muParser's report to std::cerr before it throws: keep
    // it out of the output, and its gist in the one message
    std::ostringstream report;
    struct Redirect
    {
      std::streambuf *saved;
      ~Redirect()
      {
        std::cerr.rdbuf(saved);
      }
    } redirect{std::cerr.rdbuf(report.rdbuf())};
    bool parsed = true;
    try
      {
        f->initialize(time_dependent ? "x,y,z,t" : "x,y,z",
                      expressions,
                      std::map<std::string, double>{{"pi", M_PI}},
                      time_dependent);
      }
    catch (...)
      {
        parsed = false;
      }
    if (!parsed)
      {
        // "Message:  <Missing parenthesis>", "Formula:  <sin(x >", ...
        std::string        gist, line;
        std::istringstream lines(report.str());
        while (std::getline(lines, line))
          for (const std::string key : {"Message:", "Formula:", "Position:"})
            if (line.rfind(key, 0) == 0)
              {
                const auto open = line.find('<'), close = line.rfind('>');
                if (open != std::string::npos && close > open)
                  gist +=
                    (gist.empty() ? "" : ", ") + key.substr(0, key.size() - 1) +
                    " " +
                    Utilities::trim(line.substr(open + 1, close - open - 1));
              }
        throw InputError(parameter,
                         expressions,
                         allowed + (gist.empty() ?
                                      std::string() :
                                      " (muParser: " + gist + ")"));
      }
    // finite at t = 0 on the body: 1/0, sqrt(-1), log(0) ... refused here
    // rather than as a NaN in the first step
    f->set_time(0.);
    for (const auto &X : samples)
      for (unsigned int c = 0; c < n_components; ++c)
        {
          double value;
          try
            {
              value = f->value(X, c);
            }
          catch (...)
            {
              throw InputError(parameter, expressions, allowed);
            }
          if (!std::isfinite(value))
            {
              std::ostringstream where;
              where << allowed << ", finite on the body at t = 0 (component "
                    << c + 1 << " is " << value << " at x, y, z = " << X[0]
                    << ", " << X[1] << ", " << X[2] << ")";
              throw InputError(parameter, expressions, where.str());
            }
        }
    return f;
  }

  std::function<Tensor<1, 3>(const Point<3> &)>
  initial_velocity(const std::string           &parameter,
                   const std::string           &expressions,
                   const std::vector<Point<3>> &samples)
  {
    auto v0 = parse_vector_function(parameter, expressions, false, samples);
    return [v0](const Point<3> &X) {
      return Tensor<1, 3>({v0->value(X, 0), v0->value(X, 1), v0->value(X, 2)});
    };
  }

  void
  declare_faces(ParameterDeclarations::Section &section,
                const std::vector<std::string> &names,
                FaceConditionParameters        *faces)
  {
    for (unsigned int f = 0; f < names.size(); ++f)
      {
        ParameterDeclarations::Section s(section, "Face " + names[f]);
        s.add("Condition",
              faces[f].type,
              "free",
              "Condition on the particles of this face: free "
              "(traction-free) | clamped (v = 0) | roller (zero normal "
              "velocity) | velocity (prescribed, strong) | traction (the "
              "boundary traction t_B of (47a), weak).",
              Patterns::Selection("free|clamped|roller|velocity|traction"));
        s.add("Velocity",
              faces[f].velocity,
              "0; 0; 0",
              "Prescribed velocity [m/s] for Condition = velocity: three "
              "muParser expressions in x, y, z (referential position) and t, "
              "separated by ';'.",
              Patterns::Anything());
        s.add("Traction",
              faces[f].traction,
              "0; 0; 0",
              "Boundary traction t_B [Pa] per unit referential area for "
              "Condition = traction: three muParser expressions in x, y, z "
              "(material point) and t, separated by ';'.",
              Patterns::Anything());
        s.add("Thermal condition",
              faces[f].thermal,
              "insulated",
              "Thermal scenes: insulated (no heat flux) | temperature "
              "(prescribed, strong) | heat_flux (the outward boundary heat "
              "flux Q_B of (47e), weak).",
              Patterns::Selection("insulated|temperature|heat_flux"));
        s.add("Heat flux",
              faces[f].heat_flux,
              "0",
              "Outward heat flux Q_B [W/m^2] for Thermal condition = "
              "heat_flux (negative: heat flows in): one muParser expression "
              "in x, y, z (material point) and t.",
              Patterns::Anything());
        s.add("Temperature",
              faces[f].temperature,
              "293.15",
              "Prescribed temperature [K] for Thermal condition = "
              "temperature, > 0.",
              Patterns::Double(),
              positive());
      }
  }

  std::vector<FaceCondition>
  make_faces(const std::string              &section,
             const std::vector<std::string> &names,
             const FaceConditionParameters  *params,
             const unsigned int              n,
             const Lattice                  &lattice,
             const RunParameters            &prm)
  {
    std::vector<FaceCondition> faces(n);
    for (unsigned int f = 0; f < n; ++f)
      {
        const auto       &p    = params[f];
        const std::string face = section + "/Face " + names[f];
        if (p.thermal != "insulated" && !prm.is_thermal())
          throw InputError(face + "/Thermal condition",
                           p.thermal,
                           "insulated with the isothermal B - Material/Model "
                           "= " +
                             prm.material +
                             " (a prescribed temperature or heat flux needs "
                             "a thermal model: mie_gruneisen or "
                             "thermo_plasticity)");
        // the face's particles, where a prescribed velocity must be finite
        faces[f].name = face + "/Condition";
        std::vector<Point<3>> on_face;
        if (p.type == "velocity" || p.type == "traction" ||
            p.thermal == "heat_flux")
          for (unsigned int a = 0; a < lattice.size(); ++a)
            if (lattice.faces[a] & (1u << f))
              on_face.push_back(lattice.position[a]);
        if (p.type == "free")
          faces[f].type = FaceCondition::Type::free;
        else if (p.type == "clamped")
          faces[f].type = FaceCondition::Type::clamped;
        else if (p.type == "roller")
          faces[f].type = FaceCondition::Type::roller;
        else if (p.type == "traction")
          {
            faces[f].type     = FaceCondition::Type::free;
            faces[f].traction = parse_vector_function(face + "/Traction",
                                                      p.traction,
                                                      true,
                                                      on_face);
          }
        else
          {
            faces[f].type     = FaceCondition::Type::velocity;
            faces[f].velocity = parse_vector_function(face + "/Velocity",
                                                      p.velocity,
                                                      true,
                                                      on_face);
          }
        faces[f].prescribed_temperature = p.thermal == "temperature";
        faces[f].temperature            = p.temperature;
        if (p.thermal == "heat_flux")
          faces[f].heat_flux = parse_vector_function(
            face + "/Heat flux", p.heat_flux, true, on_face, 1);
      }
    return faces;
  }

  void
  declare_angular_velocity(ParameterDeclarations &declarations, double &omega0)
  {
    ParameterDeclarations::Section s(declarations, "A - Scene");
    s.add("Angular velocity",
          omega0,
          "105",
          "Omega_0 of the column scenes twisting_column and rotating_column "
          "[rad/s].",
          Patterns::Double());
  }

  void
  declare_box_particles(ParameterDeclarations       &declarations,
                        std::array<unsigned int, 3> &particles)
  {
    ParameterDeclarations::Section s(declarations, "E - Box");
    s.add("Particles per direction",
          particles,
          "5, 25, 5",
          "Particles along x, y, z of the box and of the manufactured scene's "
          "unit cube (a vertex lattice, >= 2 each).",
          Patterns::List(Patterns::Integer(2), 3, 3));
  }

  SceneSize
  box_size(const Point<3>                    &lo,
           const Point<3>                    &hi,
           const std::array<unsigned int, 3> &n)
  {
    SceneSize size;
    size.particles = 1.;
    size.volume    = 1.;
    for (unsigned int i = 0; i < 3; ++i)
      {
        size.particles *= n[i];
        size.volume *= hi[i] - lo[i];
        size.largest_spacing =
          std::max(size.largest_spacing, (hi[i] - lo[i]) / (n[i] - 1.));
      }
    size.parameter = "E - Box/Particles per direction";
    size.value     = std::to_string(n[0]) + ", " + std::to_string(n[1]) + ", " +
                 std::to_string(n[2]);
    return size;
  }

  std::array<unsigned int, 3>
  column_particles(const std::string &resolution)
  {
    // 625 = 5 x 25 x 5, 1715 = 7 x 35 x 7, 3969 = 9 x 49 x 9 (vertex lattices
    // with particles on the surface; M1 and M3 have equal spacing in all
    // directions, 0.25 m and 0.125 m).
    if (resolution == "M1")
      return {{5, 25, 5}};
    if (resolution == "M2")
      return {{7, 35, 7}};
    if (resolution == "M3")
      return {{9, 49, 9}};
    // finer than the paper, for convergence and work-precision studies
    // (spacing 1/12 and 1/16 m)
    if (resolution == "M4")
      return {{13, 73, 13}};
    if (resolution == "M5")
      return {{17, 97, 17}};
    throw InputError("A - Scene/Resolution",
                     resolution,
                     "M1 | M2 | M3 | M4 | M5 for the column scenes");
  }

  Lattice
  column(const std::string &resolution, const double y0)
  {
    const auto n = column_particles(resolution);
    return Lattice::box(Point<3>(-0.5, y0, -0.5),
                        Point<3>(0.5, y0 + 6., 0.5),
                        n.data());
  }

  Lattice
  copper_bar(const std::string &resolution)
  {
    // R / n_r = L / (n_a - 1), L / R = 10.125
    std::array<unsigned int, 2> n;
    if (resolution == "M1")
      n = {{5, 51}};
    else if (resolution == "M2")
      n = {{7, 71}};
    else if (resolution == "M3")
      n = {{9, 91}};
    else if (resolution == "M4")
      n = {{11, 111}};
    else if (resolution == "M5")
      n = {{13, 131}};
    else
      throw InputError("A - Scene/Resolution",
                       resolution,
                       "M1 | M2 | M3 | M4 | M5 for the copper bar scenes");
    return Lattice::cylinder(
      copper_bar_radius, copper_bar_length, n[0], n[1], true);
  }
} // namespace alesph::scene_tools
