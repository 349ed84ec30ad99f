#include <alesph/base/exceptions.h>
#include <alesph/scenes/scene_tools.h>

namespace alesph
{
  using namespace dealii;

  namespace
  {
    const std::vector<std::string> cylinder_faces = {"lateral",
                                                     "bottom",
                                                     "top",
                                                     "symmetry x",
                                                     "symmetry y"};

    /** A generic cylinder (or its quarter), axis along z from z = 0, with a
     * condition on each face as parameters (subsection F - Cylinder). */
    class Cylinder : public SceneModel
    {
    public:
      void
      declare_parameters(ParameterDeclarations &declarations) override
      {
        ParameterDeclarations::Section s(declarations, "F - Cylinder");
        s.add("Radius",
              radius,
              "0.0032",
              "Radius [m], > 0.",
              Patterns::Double(),
              positive());
        s.add("Height",
              height,
              "0.0324",
              "Height [m], axis along z from z = 0, > 0.",
              Patterns::Double(),
              positive());
        s.add("Radial particles",
              radial,
              "4",
              "Rings from the axis to the surface.",
              Patterns::Integer(1));
        s.add("Axial particles",
              axial,
              "21",
              "Layers along the axis.",
              Patterns::Integer(2));
        s.add("Quarter",
              quarter,
              "true",
              "Model the quarter x, y >= 0 with symmetry planes.",
              Patterns::Bool());
        s.add("Initial velocity",
              initial_velocity,
              "0; 0; 0",
              "Initial velocity [m/s] of the cylinder scene: three muParser "
              "expressions in x, y, z separated by ';'.",
              Patterns::Anything());
        scene_tools::declare_faces(s, cylinder_faces, faces.data());
      }

      void
      check() const override
      {
        // a full cylinder has no symmetry planes
        if (!quarter)
          for (unsigned int f = 3; f < 5; ++f)
            // (a traction or heat flux on a face the geometry lacks
            // included)
            if (faces[f].type != "free" || faces[f].thermal != "insulated")
              throw InputError(
                "F - Cylinder/Face " + cylinder_faces[f] +
                  (faces[f].type != "free" ? "/Condition" :
                                             "/Thermal condition"),
                faces[f].type != "free" ? faces[f].type : faces[f].thermal,
                "its default (free, insulated) with F - Cylinder/Quarter = "
                "false: a full cylinder has no face " +
                  cylinder_faces[f] + " (only lateral, bottom and top)");
      }

      Scene
      create(const RunParameters &prm) const override
      {
        Scene s;
        s.lattice = Lattice::cylinder(radius, height, radial, axial, quarter);
        s.faces   = scene_tools::make_faces("F - Cylinder",
                                          cylinder_faces,
                                          faces.data(),
                                          quarter ? 5 : 3,
                                          s.lattice,
                                          prm);
        s.initial_velocity =
          scene_tools::initial_velocity("F - Cylinder/Initial velocity",
                                        initial_velocity,
                                        s.lattice.position);
        s.probes.push_back(scene_tools::probe(
          "top", Point<3>(0, 0, height), Point<3>(0, 0, 0), 2));
        s.probes.push_back(scene_tools::probe(
          "foot", Point<3>(radius, 0, 0), Point<3>(0, 0, 0), 2));
        return s;
      }

      SceneSize
      size(const RunParameters &) const override
      {
        // rings of about 2 pi k particles (Lattice::cylinder) per layer
        SceneSize    size;
        const double per_layer = 1. + M_PI * radial * (radial + 1.);
        size.particles         = (quarter ? 0.25 : 1.) * per_layer * axial;
        size.volume = (quarter ? 0.25 : 1.) * M_PI * radius * radius * height;
        size.largest_spacing = std::max(radius / radial, height / (axial - 1.));
        size.parameter       = "F - Cylinder/Radial particles";
        size.value           = std::to_string(radial) +
                     " (with Axial particles = " + std::to_string(axial) + ")";
        return size;
      }

    private:
      double                                              radius, height;
      unsigned int                                        radial, axial;
      bool                                                quarter;
      std::string                                         initial_velocity;
      std::array<scene_tools::FaceConditionParameters, 5> faces;
    };

    ALESPH_REGISTER_SCENE(Cylinder,
                          "cylinder",
                          "a generic cylinder, subsection F - Cylinder");
  } // namespace
} // namespace alesph
