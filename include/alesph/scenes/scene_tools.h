#pragma once

#include <deal.II/base/function.h>
#include <deal.II/base/function_parser.h>
#include <deal.II/base/point.h>

#include <alesph/io/parameter_declarations.h>
#include <alesph/scenes/scene.h>

#include <array>
#include <functional>
#include <memory>
#include <string>
#include <vector>

/**
 * Pieces that several scenes share: probes, muParser vector fields, face
 * conditions as parameters, and the parameters that more than one scene
 * reads (each scene declares them with these functions, so they are
 * declared alike).
 */
namespace alesph::scene_tools
{
  /** A probe at @p p whose twist is measured about the axis through
   * @p axis_point along coordinate direction @p axis. */
  Probe
  probe(const std::string      &name,
        const dealii::Point<3> &p,
        const dealii::Point<3> &axis_point,
        const unsigned int      axis);

  /** A vector-valued Function<3> from a callable v(X, t, out[3]). */
  class LambdaVectorFunction : public dealii::Function<3>
  {
  public:
    explicit LambdaVectorFunction(
      std::function<void(const dealii::Point<3> &, double, double *)> f);
    double
    value(const dealii::Point<3> &p,
          const unsigned int      component) const override;

  private:
    std::function<void(const dealii::Point<3> &, double, double *)> f;
  };

  /**
   * @p n_components (three by default) muParser expressions in x, y, z (and
   * t if @p time_dependent);
   * InputError naming @p parameter if they do not parse, or if their value
   * at t = 0 at one of the points @p samples (the body's particles where
   * the field acts) is not finite (1/0, sqrt(-1), ...).
   */
  std::shared_ptr<dealii::FunctionParser<3>>
  parse_vector_function(const std::string                   &parameter,
                        const std::string                   &expressions,
                        const bool                           time_dependent,
                        const std::vector<dealii::Point<3>> &samples      = {},
                        const unsigned int                   n_components = 3);

  /** v0(X) from three muParser expressions in x, y, z, checked finite at
   * @p samples (the particles). */
  std::function<dealii::Tensor<1, 3>(const dealii::Point<3> &)>
  initial_velocity(const std::string                   &parameter,
                   const std::string                   &expressions,
                   const std::vector<dealii::Point<3>> &samples);

  /** Condition imposed strongly on the particles of one boundary face, as
   * parameters (subsection "Face NAME"). */
  struct FaceConditionParameters
  {
    /** free | clamped | roller | velocity | traction */
    std::string type;
    /** Three muParser expressions in x, y, z, t (referential position), for
     * type = velocity. */
    std::string velocity;
    /** Three muParser expressions in x, y, z, t for type = traction: t_B of
     * (47a) per unit referential area [Pa]. */
    std::string traction;
    /** insulated | temperature | heat_flux (thermal scenes only). */
    std::string thermal;
    /** Prescribed temperature [K] for thermal = temperature. */
    double temperature;
    /** One muParser expression in x, y, z, t for thermal = heat_flux: the
     * outward heat flux Q_B of (47e) [W/m^2] (negative: heat flows in). */
    std::string heat_flux;
  };

  /** Declare subsection "Face NAME" of @p section for each of @p names,
   * bound to @p faces (same length). */
  void
  declare_faces(ParameterDeclarations::Section &section,
                const std::vector<std::string> &names,
                FaceConditionParameters        *faces);

  /**
   * The first @p n faces as conditions; @p section and @p names for the
   * messages. InputError for a prescribed temperature with an isothermal
   * material of @p prm, and for a prescribed velocity that is not finite
   * on the face's particles of @p lattice at t = 0.
   */
  std::vector<FaceCondition>
  make_faces(const std::string              &section,
             const std::vector<std::string> &names,
             const FaceConditionParameters  *faces,
             const unsigned int              n,
             const Lattice                  &lattice,
             const RunParameters            &prm);

  /** A - Scene/Angular velocity, Omega_0 of the column scenes [rad/s]. */
  void
  declare_angular_velocity(ParameterDeclarations &declarations, double &omega0);

  /** E - Box/Particles per direction (the box and the manufactured cube). */
  void
  declare_box_particles(ParameterDeclarations       &declarations,
                        std::array<unsigned int, 3> &particles);

  /** The SceneSize of an n[0] x n[1] x n[2] vertex lattice filling [lo, hi]
   * (E - Box/Particles per direction). */
  SceneSize
  box_size(const Point<3>                    &lo,
           const Point<3>                    &hi,
           const std::array<unsigned int, 3> &n);

  /** The column resolutions M1/M2/M3 of §11.3-11.4 as particles per axis. */
  std::array<unsigned int, 3>
  column_particles(const std::string &resolution);

  /** The 1 x 6 x 1 m column of §11.1, §11.3 and §11.4 at @p resolution,
   * its cross-section centred on the y axis, y from @p y0 to y0 + 6. */
  Lattice
  column(const std::string &resolution, const double y0);

  /** The quarter copper bar of §11.5-11.6 (x, y >= 0, axis z from z = 0),
   * R = 3.2 mm, L = 32.4 mm, at M1 | M2 | M3: radial rings and axial
   * layers 5 x 51, 7 x 71, 9 x 91 (close to the paper's 1560 / 3744 /
   * 7280 particles), about equal radial and axial spacing; finer than the
   * paper, for convergence studies, M4 | M5: 11 x 111, 13 x 131 (12876 /
   * 20567 particles). */
  Lattice
  copper_bar(const std::string &resolution);
  /** Radius and length of copper_bar() [m]. */
  constexpr double copper_bar_radius = 3.2e-3;
  constexpr double copper_bar_length = 32.4e-3;
} // namespace alesph::scene_tools
