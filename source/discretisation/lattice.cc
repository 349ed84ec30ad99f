#include <alesph/base/exceptions.h>
#include <alesph/discretisation/lattice.h>

#include <cmath>
#include <string>

namespace alesph
{
  dealii::Tensor<1, 3>
  Lattice::normal(const unsigned int f, const Point<3> &p) const
  {
    dealii::Tensor<1, 3> n;
    if (shape == Shape::box)
      {
        n[f / 2] = (f % 2 == 0) ? -1. : 1.;
        return n;
      }
    switch (f)
      {
        case 0:
          {
            const double r = std::hypot(p[0], p[1]);
            if (r > 0)
              {
                n[0] = p[0] / r;
                n[1] = p[1] / r;
              }
            return n;
          }
        case 1:
          n[2] = -1;
          return n;
        case 2:
          n[2] = 1;
          return n;
        case 3:
          n[0] = -1;
          return n;
        case 4:
          n[1] = -1;
          return n;
        default:
          return n;
      }
  }

  Lattice
  Lattice::box(const Point<3> &lo, const Point<3> &hi, const unsigned int n[3])
  {
    Lattice l;
    l.shape   = Shape::box;
    l.n_faces = 6;
    for (unsigned int f = 0; f < 6; ++f)
      l.face_area.push_back((hi[(f / 2 + 1) % 3] - lo[(f / 2 + 1) % 3]) *
                            (hi[(f / 2 + 2) % 3] - lo[(f / 2 + 2) % 3]));
    double d[3];
    for (unsigned int i = 0; i < 3; ++i)
      {
        d[i] = (hi[i] - lo[i]) / (n[i] - 1);
        l.dx = std::max(l.dx, d[i]);
      }
    const std::size_t total = std::size_t(n[0]) * n[1] * n[2];
    l.position.reserve(total);
    l.volume.reserve(total);
    l.faces.reserve(total);
    for (unsigned int k = 0; k < n[2]; ++k)
      for (unsigned int j = 0; j < n[1]; ++j)
        for (unsigned int i = 0; i < n[0]; ++i)
          {
            const unsigned int idx[3] = {i, j, k};
            Point<3>           p;
            double             vol   = 1;
            std::uint32_t      faces = 0;
            for (unsigned int c = 0; c < 3; ++c)
              {
                // exact end points, no accumulated round-off
                p[c]     = (idx[c] == n[c] - 1) ? hi[c] : lo[c] + idx[c] * d[c];
                double w = d[c];
                if (idx[c] == 0)
                  {
                    w *= 0.5;
                    faces |= 1u << (2 * c);
                  }
                if (idx[c] == n[c] - 1)
                  {
                    w *= 0.5;
                    faces |= 1u << (2 * c + 1);
                  }
                vol *= w;
              }
            l.position.push_back(p);
            l.volume.push_back(vol);
            l.faces.push_back(faces);
          }
    return l;
  }

  Lattice
  Lattice::cylinder(const double       R,
                    const double       H,
                    const unsigned int n_radial,
                    const unsigned int n_axial,
                    const bool         quarter)
  {
    Lattice l;
    l.shape             = quarter ? Shape::quarter_cylinder : Shape::cylinder;
    l.n_faces           = quarter ? 5 : 3;
    const double dr     = R / n_radial;
    const double dz     = H / (n_axial - 1);
    l.dx                = std::max(dr, dz);
    l.radius            = R;
    l.height            = H;
    l.n_radial          = n_radial;
    l.n_axial           = n_axial;
    const double sector = quarter ? 0.5 * M_PI : 2. * M_PI;
    // lateral, bottom, top (and the two symmetry planes)
    l.face_area = {sector * R * H, 0.5 * sector * R * R, 0.5 * sector * R * R};
    if (quarter)
      {
        l.face_area.push_back(R * H);
        l.face_area.push_back(R * H);
      }
    for (unsigned int kz = 0; kz < n_axial; ++kz)
      {
        const double  z  = (kz == n_axial - 1) ? H : kz * dz;
        double        wz = dz;
        std::uint32_t zf = 0;
        if (kz == 0)
          {
            wz *= 0.5;
            zf |= 1u << 1;
          }
        if (kz == n_axial - 1)
          {
            wz *= 0.5;
            zf |= 1u << 2;
          }
        for (unsigned int k = 0; k <= n_radial; ++k)
          {
            const double  r     = k * dr;
            const double  r_in  = std::max(0., r - 0.5 * dr);
            const double  r_out = std::min(R, r + 0.5 * dr);
            const double  area  = 0.5 * sector * (r_out * r_out - r_in * r_in);
            std::uint32_t rf    = zf | ((k == n_radial) ? 1u : 0u);
            if (k == 0)
              {
                Point<3> p(0, 0, z);
                l.position.push_back(p);
                l.volume.push_back(area * wz);
                l.faces.push_back(rf | (quarter ? (1u << 3 | 1u << 4) : 0u));
                continue;
              }
            const unsigned int m =
              std::max(1u, static_cast<unsigned int>(std::lround(sector * k)));
            const unsigned int n_points = quarter ? m + 1 : m;
            for (unsigned int q = 0; q < n_points; ++q)
              {
                const double  phi = sector * q / m;
                double        w   = area / m;
                std::uint32_t f   = rf;
                if (quarter && q == 0)
                  {
                    w *= 0.5;
                    f |= 1u << 4;
                  }
                if (quarter && q == m)
                  {
                    w *= 0.5;
                    f |= 1u << 3;
                  }
                double x = r * std::cos(phi), y = r * std::sin(phi);
                if (quarter && q == m)
                  x = 0;
                if (quarter && q == 0)
                  y = 0;
                l.position.emplace_back(x, y, z);
                l.volume.push_back(w * wz);
                l.faces.push_back(f);
              }
          }
      }
    return l;
  }

  Lattice
  Lattice::cylinder_mesh(const double       R,
                         const double       H,
                         const unsigned int n_radial,
                         const unsigned int n_axial,
                         const bool         quarter)
  {
    if (n_radial < 2)
      throw InputError("F - Cylinder/Radial particles",
                       std::to_string(n_radial),
                       ">= 2 with C - Discretisation/Method = fv (the FV "
                       "disc mesh has a central block and an outer ring)");
    using P2                 = std::array<double, 2>;
    const unsigned int nc    = (n_radial + 1) / 2;
    const unsigned int no    = n_radial - nc;
    const double       a     = 0.5 * R;
    const double       mu    = 0.3; // bulge of the central block's sides
    const double       tol   = 1e-9 * R;
    const double       quart = 0.25 * M_PI;
    std::vector<P2>    points; // of the disc
    const auto         add = [&](P2 p) -> unsigned int {
      for (auto &c : p)
        if (std::abs(c) < 1e-12 * R)
          c = 0.;
      for (unsigned int i = 0; i < points.size(); ++i)
        if (std::abs(points[i][0] - p[0]) < tol &&
            std::abs(points[i][1] - p[1]) < tol)
          return i;
      points.push_back(p);
      return points.size() - 1;
    };
    // the side of the central block from (a, 0) to its corner, s in [0, 1]
    const auto side = [&](const double s) -> P2 {
      return {{(1. - mu) * a + mu * a * std::cos(quart * s),
               (1. - mu) * a * s + mu * a * std::sin(quart * s)}};
    };
    const auto swap = [](const P2 &p) -> P2 { return {{p[1], p[0]}}; };
    // the quarter disc, as points (central block, outer blocks) and quads
    std::vector<P2>                          qpoints;
    std::vector<std::array<unsigned int, 4>> qquads;
    {
      std::vector<std::vector<P2>> c(nc + 1, std::vector<P2>(nc + 1));
      const P2                     c11 = side(1.);
      for (unsigned int i = 0; i <= nc; ++i)
        for (unsigned int j = 0; j <= nc; ++j)
          {
            const double xi = double(i) / nc, eta = double(j) / nc;
            P2           p;
            if (j == 0)
              p = {{a * xi, 0.}};
            else if (i == 0)
              p = {{0., a * eta}};
            else if (i == nc)
              p = side(eta);
            else if (j == nc)
              p = swap(side(xi));
            else // transfinite (Coons) interpolation of the four sides
              {
                const P2 r = side(eta), t = swap(side(xi));
                for (unsigned int d = 0; d < 2; ++d)
                  p[d] =
                    xi * r[d] + eta * t[d] +
                    (d == 0 ? a * xi : 0.) * (1. - eta) +
                    (d == 1 ? a * eta : 0.) * (1. - xi) -
                    (xi * (1. - eta) * (d == 0 ? a : 0.) +
                     (1. - xi) * eta * (d == 1 ? a : 0.) + xi * eta * c11[d]);
              }
            c[i][j] = p;
          }
      std::vector<std::vector<P2>> o(nc + 1, std::vector<P2>(no + 1));
      for (unsigned int j = 0; j <= nc; ++j)
        for (unsigned int k = 0; k <= no; ++k)
          {
            const double t = double(k) / no, phi = quart * j / nc;
            const P2     rim = {{R * std::cos(phi), R * std::sin(phi)}};
            o[j][k]          = k == 0  ? c[nc][j] :
                               k == no ? rim :
                                         P2{{(1. - t) * c[nc][j][0] + t * rim[0],
                                             (1. - t) * c[nc][j][1] + t * rim[1]}};
          }
      const auto quad =
        [&](const P2 &p0, const P2 &p1, const P2 &p2, const P2 &p3) {
          std::array<P2, 4> v = {{p0, p1, p2, p3}};
          // positive orientation (counter-clockwise polygon v0 v1 v3 v2)
          const double area2 = (v[1][0] - v[0][0]) * (v[2][1] - v[0][1]) -
                               (v[1][1] - v[0][1]) * (v[2][0] - v[0][0]) +
                               (v[3][0] - v[1][0]) * (v[2][1] - v[1][1]) -
                               (v[3][1] - v[1][1]) * (v[2][0] - v[1][0]);
          if (area2 < 0)
            std::swap(v[1], v[2]);
          std::array<unsigned int, 4> q;
          for (unsigned int i = 0; i < 4; ++i)
            {
              unsigned int k = 0;
              while (k < qpoints.size() &&
                     !(std::abs(qpoints[k][0] - v[i][0]) < tol &&
                       std::abs(qpoints[k][1] - v[i][1]) < tol))
                ++k;
              if (k == qpoints.size())
                qpoints.push_back(v[i]);
              q[i] = k;
            }
          qquads.push_back(q);
        };
      for (unsigned int j = 0; j < nc; ++j)
        for (unsigned int i = 0; i < nc; ++i)
          quad(c[i][j], c[i + 1][j], c[i][j + 1], c[i + 1][j + 1]);
      for (unsigned int j = 0; j < nc; ++j)
        for (unsigned int k = 0; k < no; ++k)
          quad(o[j][k], o[j][k + 1], o[j + 1][k], o[j + 1][k + 1]);
      for (unsigned int j = 0; j < nc; ++j)
        for (unsigned int k = 0; k < no; ++k)
          quad(swap(o[j][k]),
               swap(o[j][k + 1]),
               swap(o[j + 1][k]),
               swap(o[j + 1][k + 1]));
    }

    // the disc: the quarter, or the quarter turned four times
    std::vector<std::array<unsigned int, 4>> quads;
    for (unsigned int turn = 0; turn < (quarter ? 1u : 4u); ++turn)
      {
        std::vector<unsigned int> index(qpoints.size());
        for (unsigned int i = 0; i < qpoints.size(); ++i)
          {
            P2 p = qpoints[i];
            for (unsigned int t = 0; t < turn; ++t)
              p = {{-p[1], p[0]}};
            index[i] = add(p);
          }
        for (const auto &q : qquads)
          quads.push_back(
            {{index[q[0]], index[q[1]], index[q[2]], index[q[3]]}});
      }

    Lattice l;
    l.shape               = quarter ? Shape::quarter_cylinder : Shape::cylinder;
    l.n_faces             = quarter ? 5 : 3;
    l.radius              = R;
    l.height              = H;
    l.n_radial            = n_radial;
    l.n_axial             = n_axial;
    const double dz       = H / (n_axial - 1);
    l.dx                  = std::max(R / n_radial, dz);
    const unsigned int n2 = points.size();
    for (unsigned int k = 0; k < n_axial; ++k)
      {
        const double  z = (k == n_axial - 1) ? H : k * dz;
        std::uint32_t zf =
          (k == 0 ? 1u << 1 : 0u) | (k == n_axial - 1 ? 1u << 2 : 0u);
        for (const P2 &p : points)
          {
            std::uint32_t f = zf;
            if (std::abs(std::hypot(p[0], p[1]) - R) < tol)
              f |= 1u;
            if (quarter && p[0] == 0.)
              f |= 1u << 3;
            if (quarter && p[1] == 0.)
              f |= 1u << 4;
            l.position.emplace_back(p[0], p[1], z);
            l.faces.push_back(f);
          }
      }
    // right prisms: the volume is the quad's area times the layer's height
    l.volume.assign(l.position.size(), 0.);
    double disc_area = 0;
    for (const auto &q : quads)
      {
        const P2 &p0 = points[q[0]], &p1 = points[q[1]], &p2 = points[q[2]],
                 &p3   = points[q[3]];
        const double A = 0.5 * ((p3[0] - p0[0]) * (p2[1] - p1[1]) -
                                (p3[1] - p0[1]) * (p2[0] - p1[0]));
        disc_area += A;
        for (unsigned int k = 0; k + 1 < n_axial; ++k)
          {
            const double h =
              l.position[(k + 1) * n2][2] - l.position[k * n2][2];
            std::array<unsigned int, 8> cell;
            for (unsigned int i = 0; i < 4; ++i)
              {
                cell[i]     = k * n2 + q[i];
                cell[i + 4] = (k + 1) * n2 + q[i];
              }
            for (const unsigned int v : cell)
              l.volume[v] += A * h / 8.;
            l.cells.push_back(cell);
          }
      }
    // the discrete faces: the rim's chords times H, the disc, the planes
    double rim = 0;
    for (const auto &q : quads)
      for (const auto &e : {std::array<unsigned int, 2>{{q[0], q[1]}},
                            std::array<unsigned int, 2>{{q[1], q[3]}},
                            std::array<unsigned int, 2>{{q[3], q[2]}},
                            std::array<unsigned int, 2>{{q[2], q[0]}}})
        if (l.faces[e[0]] & l.faces[e[1]] & 1u)
          rim += std::hypot(points[e[1]][0] - points[e[0]][0],
                            points[e[1]][1] - points[e[0]][1]);
    l.face_area = {rim * H, disc_area, disc_area};
    if (quarter)
      {
        l.face_area.push_back(R * H);
        l.face_area.push_back(R * H);
      }
    return l;
  }
} // namespace alesph
