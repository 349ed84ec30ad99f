#include <alesph/discretisation/lattice.h>

#include <cmath>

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
} // namespace alesph
