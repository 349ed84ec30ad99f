#include <deal.II/base/mpi.h>

#include <alesph/base/exceptions.h>
#include <alesph/scenes/ale_motion.h>
#include <alesph/scenes/scene.h>

#include <cmath>
#include <fstream>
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

  namespace
  {
    /** MemAvailable of /proc/meminfo [bytes]; 0 if unknown. */
    double
    available_memory()
    {
      std::ifstream in("/proc/meminfo");
      std::string   key;
      double        kb;
      std::string   unit;
      while (in >> key >> kb >> unit)
        if (key == "MemAvailable:")
          return kb * 1024.;
      return 0.;
    }

    std::string
    gigabytes(const double bytes)
    {
      std::ostringstream s;
      s.precision(3);
      s << bytes / 1e9 << " GB";
      return s.str();
    }
  } // namespace

  void
  check_memory(const RunParameters &prm, MPI_Comm comm)
  {
    const auto model = prm.scene_models.find(prm.scene);
    if (model == prm.scene_models.end() || !model->second)
      return; // make_scene() refuses it
    const SceneSize size = model->second->size(prm);
    if (!(size.particles > 0.))
      return;
    const bool fv = prm.method == "fv";
    // stored pairs per particle: half the lattice points in the kernel's
    // support of radius 2 h (fewer at the surface; an upper estimate), or
    // the mesh edges of the median dual (3 per node, measured)
    const double support = 2. * prm.h_over_dx * size.largest_spacing;
    const double per_particle_volume = size.volume / size.particles;
    const double pairs_per_particle =
      fv ? 3. :
           std::min(size.particles,
                    2. / 3. * M_PI * support * support * support /
                      per_particle_volume);
    const bool light =
      !prm.is_ale() && !prm.is_thermal() && !prm.is_plastic() && !fv;
    const double bytes =
      60e6 + size.particles * ((fv ? 3700. : 500.) +
                               pairs_per_particle * (light ? 60. : 220.));
    // each node's share: its ranks' parts of the estimate
    MPI_Comm node;
    MPI_Comm_split_type(comm, MPI_COMM_TYPE_SHARED, 0, MPI_INFO_NULL, &node);
    const double ranks_here = Utilities::MPI::n_mpi_processes(node);
    MPI_Comm_free(&node);
    const double ranks     = Utilities::MPI::n_mpi_processes(comm);
    const double need_here = bytes * ranks_here / ranks;
    const double have      = available_memory();
    // the node that lacks most, for the message (collective)
    const double shortfall =
      Utilities::MPI::max(have > 0. ? need_here - have : -1., comm);
    const bool too_many = size.particles > 4e9; // unsigned int indices
    if (shortfall > 0. || too_many)
      {
        const double       have_min = Utilities::MPI::min(have, comm);
        std::ostringstream allowed;
        allowed.precision(3);
        allowed << "a particle count that fits in memory: this one gives "
                << size.particles << " particles" << (fv ? "" : " and about ");
        if (!fv)
          allowed << size.particles * pairs_per_particle << " stored pairs";
        allowed << ", about " << gigabytes(bytes) << " in all ("
                << gigabytes(need_here) << " on a node of this run) against "
                << gigabytes(have_min) << " available (MemAvailable)"
                << (too_many ? "; and at most 4e9 particles (32-bit indices)" :
                               "")
                << "; the estimate: 60 MB + per particle "
                << (fv ? "3.7" : "0.5") << " kB + per stored pair "
                << (light ? 60 : 220)
                << " B (measured, doc/large_runs.md; within about 30%)";
        throw InputError(size.parameter, size.value, allowed.str());
      }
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
