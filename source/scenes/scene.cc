#include <alesph/base/exceptions.h>
#include <alesph/scenes/ale_motion.h>
#include <alesph/scenes/scene.h>

#include <map>
#include <sstream>

namespace alesph
{
  using namespace dealii;

  bool
  Scene::has_essential_conditions() const
  {
    for (const auto &f : faces)
      if (f.type != FaceCondition::Type::free)
        return true;
    return static_cast<bool>(dirichlet_velocity);
  }

  bool
  Scene::has_prescribed_velocity() const
  {
    for (const auto &f : faces)
      if (f.type == FaceCondition::Type::velocity)
        return true;
    return static_cast<bool>(dirichlet_velocity);
  }

  namespace scene_registry
  {
    namespace
    {
      struct Registration
      {
        std::string description;
        Factory     factory;
      };

      /** Built on first use, so registrations from any object file's
       * static initialisers find it. */
      std::map<std::string, Registration> &
      registry()
      {
        static std::map<std::string, Registration> scenes;
        return scenes;
      }
    } // namespace

    bool
    add(const std::string &name,
        const std::string &description,
        const Factory     &factory)
    {
      AssertThrow(registry().count(name) == 0,
                  ExcMessage("Scene " + name + " registered twice."));
      registry()[name] = {description, factory};
      return true;
    }

    std::vector<std::string>
    names()
    {
      std::vector<std::string> n;
      for (const auto &r : registry())
        n.push_back(r.first);
      return n;
    }

    std::string
    documentation()
    {
      std::string doc;
      for (const auto &r : registry())
        doc += (doc.empty() ? "" : " | ") + r.first + " (" +
               r.second.description + ")";
      return doc + ".";
    }

    std::unique_ptr<SceneModel>
    create(const std::string &name)
    {
      const auto r = registry().find(name);
      if (r == registry().end())
        {
          std::string allowed;
          for (const auto &n : names())
            allowed += (allowed.empty() ? "" : " | ") + n;
          throw InputError("A - Scene/Scene", name, allowed);
        }
      return r->second.factory();
    }
  } // namespace scene_registry

  Scene
  make_scene(const RunParameters &prm)
  {
    const auto model = prm.scene_models.find(prm.scene);
    if (model == prm.scene_models.end() || !model->second)
      throw InputError("A - Scene/Scene",
                       prm.scene,
                       "a registered scene (see --print-parameters)");
    Scene s = model->second->create(prm);
    s.name  = prm.scene;

    // with fv, the nodes of a cylinder are the vertices of its mesh
    // (Lattice::cylinder_mesh), with the particle lattice's faces and layers
    if (prm.method == "fv" && s.lattice.shape != Lattice::Shape::box)
      s.lattice = Lattice::cylinder_mesh(s.lattice.radius,
                                         s.lattice.height,
                                         s.lattice.n_radial,
                                         s.lattice.n_axial,
                                         s.lattice.shape ==
                                           Lattice::Shape::quarter_cylinder);

    // gravity: f_X = rho_X g per unit material volume
    if (prm.gravity.norm() > 0.)
      {
        if (s.body_force)
          throw InputError("A - Scene/Gravity",
                           "nonzero",
                           "0, 0, 0 for the manufactured scene, whose body "
                           "force is part of its exact solution");
        const double   rho = prm.density;
        const Point<3> g   = prm.gravity;
        s.body_force       = [rho, g](const Point<3> &, double, double *f) {
          for (unsigned int i = 0; i < 3; ++i)
            f[i] = rho * g[i];
        };
      }

    // the user's probes, twisting about the axis of the scene's first
    for (const auto &[name, point] : parse_probe_points(prm.probe_points))
      {
        for (const auto &own : s.probes)
          if (own.name == name)
            throw InputError("A - Scene/Probes",
                             prm.probe_points,
                             "names other than those of the scene's own "
                             "probes (" +
                               name + " is one)");
        Probe pr;
        pr.name  = name;
        pr.point = point;
        if (!s.probes.empty())
          {
            pr.axis_point     = s.probes.front().axis_point;
            pr.axis_direction = s.probes.front().axis_direction;
          }
        else
          pr.axis_direction[2] = 1.;
        std::ostringstream item;
        item << name << ": " << point[0] << ", " << point[1] << ", "
             << point[2];
        pr.given_as = item.str();
        s.probes.push_back(pr);
      }

    // the prescribed ALE motion (used by the ale formulations only)
    Assert(prm.ale_motion, ExcInternalError());
    prm.ale_motion->apply(s);
    return s;
  }
} // namespace alesph
