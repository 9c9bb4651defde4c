#include "core/scene/shapes.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

namespace sph {

std::string shape_kind_name(ShapeKind k) {
  switch (k) {
    case ShapeKind::box:
      return "box";
    case ShapeKind::plane:
      return "plane";
    case ShapeKind::cylinder:
      return "cylinder";
    case ShapeKind::file:
      return "file";
  }
  return "?";
}

// ---- motion -------------------------------------------------------------------------

std::array<double, 2> Motion::value_rate(double t) const {
  const double tau = t - start;
  if (tau <= 0) return {0.0, 0.0};
  if (!series_t.empty()) {
    if (t <= series_t.front()) return {series_value.front(), 0.0};
    if (t >= series_t.back()) return {series_value.back(), 0.0};
    const auto k = static_cast<std::size_t>(std::upper_bound(series_t.begin(), series_t.end(), t) - series_t.begin());
    const double t0 = series_t[k - 1], t1 = series_t[k], v0 = series_value[k - 1], v1 = series_value[k];
    const double rate = (v1 - v0) / (t1 - t0);
    return {v0 + rate * (t - t0), rate};
  }
  const double w = 2.0 * M_PI / period;
  return {amplitude * std::sin(w * tau), amplitude * w * std::cos(w * tau)};
}

template <int D>
Mat<D> rotation_about_y(double angle) {
  const int up = D - 1;
  const double c = std::cos(angle), s = std::sin(angle);
  Mat<D> r = Mat<D>::Identity();
  r(0, 0) = c;
  r(0, up) = s;
  r(up, 0) = -s;
  r(up, up) = c;
  return r;
}

template <int D>
Vec<D> Pose<D>::speed_at(const Vec<D>& x) const {
  const Vec<D> r = x - at;
  Vec<D> v = velocity;
  if constexpr (D == 2) {
    v[0] += spin[1] * r[1];
    v[1] -= spin[1] * r[0];
  } else {
    v += spin.cross(Eigen::Vector3d(r[0], r[1], r[2]));
  }
  return v;
}

template <int D>
Pose<D> pose_at(const Motion& m, double t) {
  Pose<D> p;
  switch (m.kind) {
    case Motion::Kind::none:
      break;
    case Motion::Kind::translate: {
      const double moving = std::clamp(t, m.start, m.stop) - m.start;
      const bool now = t > m.start && t < m.stop;
      for (int d = 0; d < D; ++d) {
        p.at[d] = m.velocity[d] * moving;
        p.velocity[d] = now ? m.velocity[d] : 0.0;
      }
      break;
    }
    case Motion::Kind::piston: {
      const auto [x, v] = m.value_rate(t);
      for (int d = 0; d < D; ++d) {
        p.at[d] = m.direction[d] * x;
        p.velocity[d] = m.direction[d] * v;
      }
      break;
    }
    case Motion::Kind::flap: {
      const auto [a, w] = m.value_rate(t);
      for (int d = 0; d < D; ++d) p.origin[d] = p.at[d] = m.hinge[d];
      p.rotation = rotation_about_y<D>(a);
      p.spin[1] = w;
      break;
    }
  }
  return p;
}

// ---- particles ----------------------------------------------------------------------

namespace {

// The points of `box` on the lattice anchored at box.min (bcc: also the cell centres),
// where keep(p) holds.
template <int D, class Keep>
VecArray<D> box_lattice(const Box& box, double dx, const std::string& lattice, Keep keep) {
  VecArray<D> out;
  const double tol = 1e-9 * dx;
  for (double offset : {0.0, 0.5}) {
    if (offset > 0 && lattice != "bcc") break;
    std::array<long, 3> n{1, 1, 1};
    for (int d = 0; d < D; ++d)
      n[static_cast<std::size_t>(d)] =
          static_cast<long>(std::floor((box.max[d] - box.min[d] - offset * dx + tol) / dx)) + 1;
    for (long k2 = 0; k2 < (D > 2 ? n[2] : 1); ++k2)
      for (long k1 = 0; k1 < n[1]; ++k1)
        for (long k0 = 0; k0 < n[0]; ++k0) {
          const std::array<long, 3> k{k0, k1, k2};
          Vec<D> p;
          for (int d = 0; d < D; ++d)
            p[d] = box.min[d] + (static_cast<double>(k[static_cast<std::size_t>(d)]) + offset) * dx;
          if (keep(p)) out.push_back(p);
        }
  }
  return out;
}

// A plane's frame in the x-z plane: its start, unit direction t, left normal n (into the
// fluid) and length; along() is a point's offset from `from` in that plane (y dropped).
template <int D>
struct PlaneFrame {
  Vec<D> from = Vec<D>::Zero(), t = Vec<D>::Zero(), n = Vec<D>::Zero();
  double length = 0;
  explicit PlaneFrame(const Shape& s) {
    const int up = D - 1;
    from[0] = s.from[0];
    from[up] = s.from[static_cast<std::size_t>(up)];
    t[0] = s.to[0] - s.from[0];
    t[up] = s.to[static_cast<std::size_t>(up)] - s.from[static_cast<std::size_t>(up)];
    length = t.norm();
    t /= length;
    n[0] = -t[up];
    n[up] = t[0];
  }
  Vec<D> along(const Vec<D>& x) const {
    Vec<D> r = x - from;
    if constexpr (D == 3) r[1] = 0;
    return r;
  }
};

// Points of a segment of `length` (n + 1 points spaced length / n, n = round(length / dx)),
// shifted half a spacing on odd rows of a staggered lattice (one point fewer).
std::vector<double> row_stations(double length, double dx, bool shifted) {
  const long n = std::max(1L, std::lround(length / dx));
  const double step = length / static_cast<double>(n);
  std::vector<double> out;
  for (long j = 0; j <= n - (shifted ? 1 : 0); ++j)
    out.push_back((static_cast<double>(j) + (shifted ? 0.5 : 0.0)) * step);
  return out;
}

// The cylinder's radial and axial coordinates of x (2D: radial only).
template <int D>
void cylinder_coords(const Shape& s, const Vec<D>& x, Vec<D>& radial, double& axial) {
  radial = x;
  for (int d = 0; d < D; ++d) radial[d] -= s.centre[static_cast<std::size_t>(d)];
  axial = 0;
  if constexpr (D == 3) {
    axial = x[s.axis];
    radial[s.axis] = 0;
  }
}

}  // namespace

template <int D>
VecArray<D> solid_points(const Shape& s, int layers, double dx, const std::string& lattice) {
  const bool bcc = lattice == "bcc";
  const double row = bcc ? 0.5 * dx : dx, tol = 1e-9 * dx;
  VecArray<D> out;
  switch (s.kind) {
    case ShapeKind::box: {
      // A shell `layers` rows deep inside the box's faces: the lattice anchored at its min.
      return box_lattice<D>(s.box, dx, lattice, [&](const Vec<D>& p) {
        double depth = std::numeric_limits<double>::infinity();
        for (int d = 0; d < D; ++d) depth = std::min({depth, p[d] - s.box.min[d], s.box.max[d] - p[d]});
        return depth < (layers - 0.5) * row + tol;
      });
    }
    case ShapeKind::plane: {
      const PlaneFrame<D> pf(s);
      const Vec<D>&from = pf.from, &t = pf.t, &n = pf.n;
      const double length = pf.length;
      std::vector<double> ys{0.0};
      for (int k = 0; k < layers; ++k) {
        const bool shifted = bcc && k % 2 == 1;
        if constexpr (D == 3) ys = row_stations(s.to[1] - s.from[1], dx, shifted);
        for (double a : row_stations(length, dx, shifted))
          for (double y : ys) {
            Vec<D> p = from + a * t - (k * row) * n;
            if constexpr (D == 3) p[1] = std::min(s.from[1], s.to[1]) + y;
            out.push_back(p);
          }
      }
      return out;
    }
    case ShapeKind::cylinder: {
      // Rings (2D) or a tube of rings (3D) from the radius inwards, odd rings turned half a
      // step on a staggered lattice; in 3D end caps `layers` rows deep fill the tube's ends.
      std::vector<double> axial{0.0};
      for (int k = 0; k < layers; ++k) {
        const double r = s.radius - k * row;
        if (r < 0.25 * row) break;
        const long m = std::max(3L, std::lround(2.0 * M_PI * r / dx));
        const double shift = bcc && k % 2 == 1 ? 0.5 : 0.0;
        if constexpr (D == 3) {
          axial.clear();
          for (double a : row_stations(s.span[1] - s.span[0], dx, bcc && k % 2 == 1)) axial.push_back(s.span[0] + a);
        }
        for (long j = 0; j < m; ++j) {
          const double phi = 2.0 * M_PI * (static_cast<double>(j) + shift) / static_cast<double>(m);
          for (double a : axial) {
            Vec<D> p;
            if constexpr (D == 2) {
              p << s.centre[0] + r * std::cos(phi), s.centre[1] + r * std::sin(phi);
            } else {
              const int u = s.axis == 0 ? 1 : 0, v = s.axis == 2 ? 1 : 2;
              p[s.axis] = a;
              p[u] = s.centre[static_cast<std::size_t>(u)] + r * std::cos(phi);
              p[v] = s.centre[static_cast<std::size_t>(v)] + r * std::sin(phi);
            }
            out.push_back(p);
          }
        }
      }
      if constexpr (D == 3) {
        const double inner = s.radius - (layers - 0.5) * row;
        const int u = s.axis == 0 ? 1 : 0, v = s.axis == 2 ? 1 : 2;
        for (int k = 0; k < layers && inner > 0; ++k)
          for (double at : {s.span[0] + k * row, s.span[1] - k * row}) {
            const double off = bcc && k % 2 == 1 ? 0.5 * dx : 0.0;
            const long m = static_cast<long>(std::floor(inner / dx)) + 1;
            for (long i = -m; i <= m; ++i)
              for (long j = -m; j <= m; ++j) {
                const double du = static_cast<double>(i) * dx + off, dv = static_cast<double>(j) * dx + off;
                if (du * du + dv * dv >= inner * inner) continue;
                Vec<D> p;
                p[s.axis] = at;
                p[u] = s.centre[static_cast<std::size_t>(u)] + du;
                p[v] = s.centre[static_cast<std::size_t>(v)] + dv;
                out.push_back(p);
              }
          }
      }
      return out;
    }
    case ShapeKind::file:
      for (const auto& q : s.points) out.push_back(point_of<D>(q));
      return out;
  }
  return out;
}

template <int D>
double solid_point_estimate(const Shape& s, int layers, double dx, const std::string& lattice) {
  const double per_cell = lattice == "bcc" ? 2.0 : 1.0, row = lattice == "bcc" ? 0.5 * dx : dx;
  const double deep = std::min(static_cast<double>(layers), 1e9);
  auto cells = [&](double length) { return std::floor(std::max(0.0, length) / dx + 1e-9) + 1; };
  switch (s.kind) {
    case ShapeKind::box: {
      double all = per_cell, inner = per_cell;
      for (int d = 0; d < D; ++d) {
        const double n = cells(s.box.max[d] - s.box.min[d]);
        all *= n;
        inner *= std::max(0.0, n - 2.0 * deep * row / dx);
      }
      return all - inner;
    }
    case ShapeKind::plane: {
      const std::size_t up = static_cast<std::size_t>(D - 1);
      double n = cells(std::hypot(s.to[0] - s.from[0], s.to[up] - s.from[up])) * deep;
      if (D == 3) n *= cells(std::abs(s.to[1] - s.from[1]));
      return n;
    }
    case ShapeKind::cylinder: {
      const double rings = std::min(deep, std::floor(s.radius / row) + 1);
      double n = rings * (2.0 * M_PI * s.radius / dx + 3.0);
      if (D == 3) n = n * cells(s.span[1] - s.span[0]) + 2.0 * rings * M_PI * s.radius * s.radius / (dx * dx);
      return n;
    }
    case ShapeKind::file:
      return static_cast<double>(s.points.size());
  }
  return 0;
}

template <int D>
VecArray<D> fluid_points(const Shape& s, double dx, const std::string& lattice) {
  switch (s.kind) {
    case ShapeKind::box:
      return box_lattice<D>(s.box, dx, lattice, [](const Vec<D>&) { return true; });
    case ShapeKind::cylinder:
      return box_lattice<D>(s.box, dx, lattice, [&](const Vec<D>& p) {
        Vec<D> radial;
        double axial = 0;
        cylinder_coords<D>(s, p, radial, axial);
        return radial.norm() <= s.radius + 1e-9 * dx;
      });
    case ShapeKind::file:
      return solid_points<D>(s, 1, dx, lattice);
    case ShapeKind::plane:
      break;  // not a fluid shape (the scene check refuses it)
  }
  return {};
}

// ---- carving and the surface --------------------------------------------------------

PointIndex build_point_index(const std::vector<std::array<double, 3>>& pts, double cell) {
  PointIndex ix;
  if (pts.empty()) return ix;
  // Cells at least `cell` wide, and wider where the points spread so far that the grid
  // would outgrow them (coordinates in mm read as m): a cell may then hold many points.
  std::array<double, 3> lo_x = pts[0], hi_x = pts[0];
  for (const auto& p : pts)
    for (std::size_t d = 0; d < 3; ++d) {
      lo_x[d] = std::min(lo_x[d], p[d]);
      hi_x[d] = std::max(hi_x[d], p[d]);
    }
  const double limit = std::max(1e6, 8.0 * static_cast<double>(pts.size()));
  auto grid_cells = [&](double c) {
    double n = 1;
    for (std::size_t d = 0; d < 3; ++d) n *= (hi_x[d] - lo_x[d]) / c + 2;
    return n;
  };
  while (grid_cells(cell) > limit) cell *= 2;
  ix.cell = cell;
  std::array<long, 3> hi{0, 0, 0};
  for (std::size_t d = 0; d < 3; ++d) {
    ix.lo[d] = hi[d] = static_cast<long>(std::floor(pts[0][d] / cell));
    for (const auto& p : pts) {
      const auto c = static_cast<long>(std::floor(p[d] / cell));
      ix.lo[d] = std::min(ix.lo[d], c);
      hi[d] = std::max(hi[d], c);
    }
    ix.n[d] = hi[d] - ix.lo[d] + 1;
  }
  auto key = [&](const std::array<double, 3>& p) {
    std::size_t k = 0;
    for (std::size_t d = 3; d-- > 0;)
      k = k * static_cast<std::size_t>(ix.n[d]) +
          static_cast<std::size_t>(static_cast<long>(std::floor(p[d] / cell)) - ix.lo[d]);
    return k;
  };
  const auto cells = static_cast<std::size_t>(ix.n[0] * ix.n[1] * ix.n[2]);
  ix.start.assign(cells + 1, 0);
  for (const auto& p : pts) ++ix.start[key(p) + 1];
  for (std::size_t c = 0; c < cells; ++c) ix.start[c + 1] += ix.start[c];
  ix.items.resize(pts.size());
  std::vector<std::uint32_t> fill(ix.start.begin(), ix.start.end() - 1);
  for (std::size_t i = 0; i < pts.size(); ++i) ix.items[fill[key(pts[i])]++] = static_cast<std::uint32_t>(i);
  return ix;
}

template <int D>
bool in_solid(const Shape& s, double row, const Vec<D>& x, const PointIndex* near, double reach_rows) {
  const double tol = 1e-9 * row, half = reach_rows * row - tol;
  switch (s.kind) {
    case ShapeKind::box:
      for (int d = 0; d < D; ++d)
        if (!(x[d] > s.box.min[d] - half && x[d] < s.box.max[d] + half)) return false;
      return true;
    case ShapeKind::plane: {
      const PlaneFrame<D> pf(s);
      if constexpr (D == 3)
        if (!(x[1] > std::min(s.from[1], s.to[1]) - half && x[1] < std::max(s.from[1], s.to[1]) + half)) return false;
      const Vec<D> r = pf.along(x);
      const double a = r.dot(pf.t);
      return a > -half && a < pf.length + half && r.dot(pf.n) < half;
    }
    case ShapeKind::cylinder: {
      Vec<D> radial;
      double axial = 0;
      cylinder_coords<D>(s, x, radial, axial);
      if (D == 3 && !(axial > s.span[0] - half && axial < s.span[1] + half)) return false;
      return radial.norm() < s.radius + half;
    }
    case ShapeKind::file: {
      if (!near || near->items.empty()) return false;
      const double r2 = (half + 0.5 * row) * (half + 0.5 * row);
      std::array<long, 3> c{0, 0, 0};
      for (int d = 0; d < D; ++d) c[static_cast<std::size_t>(d)] = static_cast<long>(std::floor(x[d] / near->cell));
      for (long k2 = c[2] - (D > 2 ? 1 : 0); k2 <= c[2] + (D > 2 ? 1 : 0); ++k2)
        for (long k1 = c[1] - 1; k1 <= c[1] + 1; ++k1)
          for (long k0 = c[0] - 1; k0 <= c[0] + 1; ++k0) {
            const std::array<long, 3> k{k0, k1, k2};
            std::size_t key = 0;
            bool inside = true;
            for (std::size_t d = 3; d-- > 0;) {
              const long j = k[d] - near->lo[d];
              inside = inside && j >= 0 && j < near->n[d];
              key = key * static_cast<std::size_t>(near->n[d]) + static_cast<std::size_t>(std::max(0L, j));
            }
            if (!inside) continue;
            for (std::uint32_t q = near->start[key]; q < near->start[key + 1]; ++q) {
              const auto& p = s.points[near->items[q]];
              double d2 = 0;
              for (int d = 0; d < D; ++d)
                d2 += (x[d] - p[static_cast<std::size_t>(d)]) * (x[d] - p[static_cast<std::size_t>(d)]);
              if (d2 < r2) return true;
            }
          }
      return false;
    }
  }
  return false;
}

template <int D>
Vec<D> to_surface(const Shape& s, double row, const Vec<D>& x) {
  const double half = 0.5 * row;
  switch (s.kind) {
    case ShapeKind::box: {
      // The nearest face of the box grown by half a row.
      int best = 0;
      double dist = std::numeric_limits<double>::infinity(), target = 0;
      for (int d = 0; d < D; ++d)
        for (double face : {s.box.min[d] - half, s.box.max[d] + half})
          if (std::abs(face - x[d]) < dist) {
            dist = std::abs(face - x[d]);
            best = d;
            target = face;
          }
      Vec<D> v = Vec<D>::Zero();
      v[best] = target - x[best];
      return v;
    }
    case ShapeKind::plane: {
      const PlaneFrame<D> pf(s);
      const Vec<D>&from = pf.from, &t = pf.t, &n = pf.n;
      const double length = pf.length;
      const double a = std::clamp(pf.along(x).dot(t), 0.0, length);
      Vec<D> q = from + a * t + half * n;
      if constexpr (D == 3) q[1] = x[1];
      return q - x;
    }
    case ShapeKind::cylinder: {
      Vec<D> radial;
      double axial = 0;
      cylinder_coords<D>(s, x, radial, axial);
      const double rr = radial.norm(), side = s.radius + half - rr;
      Vec<D> v = rr > 0 ? Vec<D>(radial * (side / rr)) : Vec<D>::Zero();
      if constexpr (D == 3) {
        const double lo = axial - (s.span[0] - half), hi = s.span[1] + half - axial;
        if (std::min(lo, hi) < side) {
          v = Vec<D>::Zero();
          v[s.axis] = lo < hi ? -lo : hi;
        }
      }
      return v;
    }
    case ShapeKind::file:
      break;
  }
  return Vec<D>::Zero();
}

template <int D>
Box shape_bounds(const Shape& s, int layers, double row) {
  Box b;
  switch (s.kind) {
    case ShapeKind::box:
      return s.box;
    case ShapeKind::plane: {
      const int up = D - 1;
      const PlaneFrame<D> pf(s);
      const Vec<D>&from = pf.from, &t = pf.t, &n = pf.n;
      const double length = pf.length;
      const Vec<D> to = from + length * t, deep = -((layers - 1) * row) * n;
      for (int d = 0; d < D; ++d) {
        b.min[d] = std::min({from[d], to[d], from[d] + deep[d], to[d] + deep[d]});
        b.max[d] = std::max({from[d], to[d], from[d] + deep[d], to[d] + deep[d]});
      }
      if (D == 3) {
        b.min[1] = std::min(s.from[1], s.to[1]);
        b.max[1] = std::max(s.from[1], s.to[1]);
      }
      (void)up;
      return b;
    }
    case ShapeKind::cylinder:
      for (int d = 0; d < D; ++d) {
        b.min[d] = s.centre[d] - s.radius;
        b.max[d] = s.centre[d] + s.radius;
      }
      if (D == 3) {
        b.min[s.axis] = s.span[0];
        b.max[s.axis] = s.span[1];
      }
      return b;
    case ShapeKind::file:
      for (int d = 0; d < D; ++d) {
        b.min[d] = std::numeric_limits<double>::infinity();
        b.max[d] = -b.min[d];
        for (const auto& p : s.points) {
          b.min[d] = std::min(b.min[d], p[static_cast<std::size_t>(d)]);
          b.max[d] = std::max(b.max[d], p[static_cast<std::size_t>(d)]);
        }
      }
      return b;
  }
  return b;
}

#define SPH_SHAPES(D)                                                                        \
  template struct Pose<D>;                                                                   \
  template Pose<D> pose_at<D>(const Motion&, double);                                        \
  template Mat<D> rotation_about_y<D>(double);                                               \
  template VecArray<D> solid_points<D>(const Shape&, int, double, const std::string&);       \
  template VecArray<D> fluid_points<D>(const Shape&, double, const std::string&);            \
  template double solid_point_estimate<D>(const Shape&, int, double, const std::string&);    \
  template bool in_solid<D>(const Shape&, double, const Vec<D>&, const PointIndex*, double); \
  template Vec<D> to_surface<D>(const Shape&, double, const Vec<D>&);                        \
  template Box shape_bounds<D>(const Shape&, int, double);
SPH_SHAPES(2)
SPH_SHAPES(3)
#undef SPH_SHAPES

}  // namespace sph
