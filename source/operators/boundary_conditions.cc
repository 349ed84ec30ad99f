#include <deal.II/base/exceptions.h>

#include <alesph/operators/boundary_conditions.h>

namespace alesph
{
  using namespace dealii;

  Point<3>
  BoundaryConditions::scene_point(const unsigned int a) const
  {
    if (scene_points)
      return scene->lattice.position[graph->lattice_id[a]];
    return Point<3>(graph->chi[3 * a],
                    graph->chi[3 * a + 1],
                    graph->chi[3 * a + 2]);
  }

  void
  BoundaryConditions::reinit_updated(const Scene     &scene_,
                                     const PairGraph &graph_)
  {
    AssertThrow(graph_.n_global == scene_.lattice.size(), ExcInternalError());
    reinit(scene_, graph_);
    scene_points = true;
    // again, at the scene's points
    const unsigned int n = graph->n_owned;
    for (unsigned int a = 0; a < n; ++a)
      {
        const Point<3> chi = scene_point(a);
        if (scene->dummy_region)
          dummy[a] = scene->dummy_region(chi);
        if (scene->dirichlet_region)
          in_dirichlet_layer[a] = scene->dirichlet_region(chi);
      }
    driven.clear();
    for (unsigned int a = 0; a < n; ++a)
      {
        bool is_driven = scene->dirichlet_velocity && in_dirichlet_layer[a];
        for (unsigned int f = 0; f < scene->faces.size(); ++f)
          if ((graph->faces[a] & (1u << f)) &&
              scene->faces[f].type == FaceCondition::Type::velocity &&
              (!scene->faces[f].region ||
               scene->faces[f].region(scene_point(a))))
            is_driven = true;
        if (is_driven)
          driven.push_back(a);
      }
  }

  void
  BoundaryConditions::reinit(const Scene &scene_, const PairGraph &graph_)
  {
    scene                = &scene_;
    graph                = &graph_;
    scene_points         = false;
    const unsigned int n = graph->n_owned;
    AssertThrow(scene->plane_strain_axis >= -1 && scene->plane_strain_axis < 3,
                ExcMessage("scene '" + scene->name +
                           "': plane_strain_axis must be -1, 0, 1 or 2"));
    plane_strain = scene->plane_strain_axis >= 0;
    in_dirichlet_layer.assign(n, 0);
    dummy.assign(n, 0);
    for (unsigned int a = 0; a < n; ++a)
      {
        const Point<3> chi(graph->chi[3 * a],
                           graph->chi[3 * a + 1],
                           graph->chi[3 * a + 2]);
        if (scene->dummy_region)
          dummy[a] = scene->dummy_region(chi);
        if (scene->dirichlet_region)
          in_dirichlet_layer[a] = scene->dirichlet_region(chi);
        AssertThrow(!dummy[a] || in_dirichlet_layer[a],
                    ExcMessage("scene '" + scene->name +
                               "': a dummy particle outside the Dirichlet "
                               "region would carry no data"));
      }
    driven.clear();
    for (unsigned int a = 0; a < n; ++a)
      {
        bool is_driven = scene->dirichlet_velocity && in_dirichlet_layer[a];
        for (unsigned int f = 0; f < scene->faces.size(); ++f)
          if ((graph->faces[a] & (1u << f)) &&
              scene->faces[f].type == FaceCondition::Type::velocity &&
              (!scene->faces[f].region ||
               scene->faces[f].region(Point<3>(graph->chi[3 * a],
                                               graph->chi[3 * a + 1],
                                               graph->chi[3 * a + 2]))))
            is_driven = true;
        if (is_driven)
          driven.push_back(a);
      }
  }

  bool
  BoundaryConditions::prescribed_velocity(const unsigned int a,
                                          const double      *x,
                                          const double       time,
                                          double            *v) const
  {
    const Point<3> X(x[0], x[1], x[2]);
    if (plane_strain)
      v[scene->plane_strain_axis] = 0.;
    if (scene->dirichlet_velocity && in_dirichlet_layer[a])
      {
        scene->dirichlet_velocity(X, time, v);
        if (plane_strain)
          v[scene->plane_strain_axis] = 0.;
        return true;
      }
    const std::uint32_t mask = graph->faces[a];
    if (mask == 0)
      return false;
    const auto &faces = scene->faces;
    bool        clamp = false, full = false;
    for (unsigned int f = 0; f < faces.size(); ++f)
      if ((mask & (1u << f)) &&
          faces[f].type == FaceCondition::Type::velocity &&
          (!faces[f].region || faces[f].region(X)))
        {
          faces[f].velocity->set_time(time);
          for (unsigned int i = 0; i < 3; ++i)
            v[i] = faces[f].velocity->value(X, i);
          full = true;
        }
    for (unsigned int f = 0; f < faces.size(); ++f)
      if (mask & (1u << f))
        {
          if (faces[f].type == FaceCondition::Type::roller)
            {
              const auto   nrm = scene->lattice.normal(f, X);
              const double vn  = v[0] * nrm[0] + v[1] * nrm[1] + v[2] * nrm[2];
              for (unsigned int i = 0; i < 3; ++i)
                v[i] -= vn * nrm[i];
            }
          else if (faces[f].type == FaceCondition::Type::clamped)
            clamp = true;
        }
    if (clamp)
      v[0] = v[1] = v[2] = 0.;
    if (plane_strain)
      v[scene->plane_strain_axis] = 0.;
    return full || clamp;
  }

  bool
  BoundaryConditions::apply_contact(const unsigned int a,
                                    double            *x,
                                    double            *v) const
  {
    bool                changed = false;
    const std::uint32_t mask    = graph->faces[a];
    if (mask == 0)
      return false;
    // (the scene's lattice point: after a reference update of (20) the
    // referential position is not on the plane, doc/forms.md)
    const Point<3> X      = scene_point(a);
    const double   chi[3] = {X[0], X[1], X[2]};
    for (unsigned int f = 0; f < scene->faces.size(); ++f)
      if ((mask & (1u << f)) &&
          scene->faces[f].type == FaceCondition::Type::contact)
        {
          // the rigid plane through the node's referential position with
          // the face's outward normal (a planar face)
          const auto nrm = scene->lattice.normal(f, X);
          double     gap = 0., vn = 0.;
          for (unsigned int i = 0; i < 3; ++i)
            {
              gap += (chi[i] - x[i]) * nrm[i];
              vn += v[i] * nrm[i];
            }
          if (gap <= 1e-12 * graph->dx && vn > 0.)
            {
              for (unsigned int i = 0; i < 3; ++i)
                v[i] -= vn * nrm[i];
              changed = true;
            }
          // a stage that started above the plane may have carried the node
          // through it: back onto the plane (Phi is geometry here: the
          // strains come from F_Phi of (47b), which this does not touch)
          if (gap < 0.)
            for (unsigned int i = 0; i < 3; ++i)
              x[i] += gap * nrm[i];
        }
    return changed;
  }

  bool
  BoundaryConditions::prescribed_temperature(const unsigned int a,
                                             const double      *x,
                                             const double       time,
                                             double            &theta) const
  {
    bool           found = false;
    const Point<3> X(x[0], x[1], x[2]);
    if (const std::uint32_t mask = graph->faces[a])
      for (unsigned int f = 0; f < scene->faces.size(); ++f)
        if ((mask & (1u << f)) && scene->faces[f].prescribed_temperature)
          {
            const auto &face = scene->faces[f];
            theta            = face.temperature_function ?
                                 face.temperature_function(X, time) :
                                 face.temperature;
            found            = true;
          }
    if (scene->dirichlet_temperature && in_dirichlet_layer[a])
      {
        theta = scene->dirichlet_temperature(X, time);
        found = true;
      }
    return found;
  }

  void
  BoundaryConditions::make_tangential(const unsigned int a, double *W) const
  {
    if (plane_strain)
      W[scene->plane_strain_axis] = 0.;
    if (const std::uint32_t mask = graph->faces[a])
      {
        const double  *chi = &graph->chi[3 * a];
        const Point<3> X(chi[0], chi[1], chi[2]);
        for (unsigned int f = 0; f < scene->lattice.n_faces; ++f)
          if (mask & (1u << f))
            {
              const auto   nrm = scene->lattice.normal(f, X);
              const double wn  = W[0] * nrm[0] + W[1] * nrm[1] + W[2] * nrm[2];
              for (unsigned int i = 0; i < 3; ++i)
                W[i] -= wn * nrm[i];
            }
      }
  }
} // namespace alesph
