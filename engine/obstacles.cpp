#include "engine/obstacles.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace swarmsim::engine {

double cylinder_distance(const Cylinder& c, const Vec3& p) {
  const double radial = std::hypot(p.x() - c.x, p.y() - c.y) - c.radius;
  const double above = p.z() - c.height;
  if (above <= 0) return radial;
  return radial <= 0 ? above : std::hypot(radial, above);
}

double box_distance(const Box& b, const Vec3& p) {
  Vec3 outside, inside;
  for (int k = 0; k < 3; ++k) {
    const double lo = b.min[k] - p[k], hi = p[k] - b.max[k];
    outside[k] = std::max({lo, hi, 0.0});
    inside[k] = std::max(lo, hi);
  }
  const double out = outside.norm();
  return out > 0 ? out : inside.maxCoeff();
}

Vec3 obstacle_normal(const Scene& scene, const ObstacleRef& ref, const Vec3& p) {
  Vec3 closest;
  if (ref.kind == ObstacleRef::kCylinder) {
    const auto& c = scene.cylinders[ref.index];
    Vec3 radial(p.x() - c.x, p.y() - c.y, 0.0);
    const double len = radial.norm();
    radial = len > 1e-12 ? Vec3(radial / len) : Vec3::UnitX();
    closest = Vec3(c.x, c.y, std::clamp(p.z(), 0.0, c.height)) + c.radius * radial;
    if (p.z() <= c.height) return radial;
  } else {
    const auto& b = scene.boxes[ref.index];
    for (int k = 0; k < 3; ++k) closest[k] = std::clamp(p[k], b.min[k], b.max[k]);
    if (closest == p) {  // inside: leave through the nearest face
      int axis = 0;
      double best = std::numeric_limits<double>::infinity(), sign = 1;
      for (int k = 0; k < 3; ++k)
        for (double side : {-1.0, 1.0}) {
          const double gap = side < 0 ? p[k] - b.min[k] : b.max[k] - p[k];
          if (gap < best) best = gap, axis = k, sign = side;
        }
      return sign * Vec3::Unit(axis);
    }
  }
  const Vec3 n = p - closest;
  const double len = n.norm();
  return len > 1e-12 ? Vec3(n / len) : Vec3::UnitZ();
}

ObstacleIndex::ObstacleIndex(const Scene& scene, double cell) : cell_(cell) {
  ncyl_ = static_cast<int>(scene.cylinders.size());
  const int total = ncyl_ + static_cast<int>(scene.boxes.size());
  if (total == 0) return;
  double x0 = std::numeric_limits<double>::infinity(), y0 = x0, x1 = -x0, y1 = -x0;
  auto extent = [&](int id, double& ax, double& ay, double& bx, double& by) {
    if (id < ncyl_) {
      const auto& c = scene.cylinders[id];
      ax = c.x - c.radius, ay = c.y - c.radius, bx = c.x + c.radius, by = c.y + c.radius;
    } else {
      const auto& b = scene.boxes[id - ncyl_];
      ax = b.min[0], ay = b.min[1], bx = b.max[0], by = b.max[1];
    }
  };
  for (int id = 0; id < total; ++id) {
    double ax, ay, bx, by;
    extent(id, ax, ay, bx, by);
    x0 = std::min(x0, ax), y0 = std::min(y0, ay), x1 = std::max(x1, bx), y1 = std::max(y1, by);
  }
  x0_ = x0, y0_ = y0;
  // Coarser cells for a vast scene keep the grid's memory bounded; queries stay exact.
  cell_ = std::max(cell_, std::max(x1 - x0, y1 - y0) / kMaxCellsPerAxis);
  nx_ = std::max(1, static_cast<int>(std::ceil((x1 - x0) / cell_)));
  ny_ = std::max(1, static_cast<int>(std::ceil((y1 - y0) / cell_)));
  cells_.assign(static_cast<std::size_t>(nx_) * ny_, {});
  for (int id = 0; id < total; ++id) {
    double ax, ay, bx, by;
    extent(id, ax, ay, bx, by);
    for_cells(ax, ay, bx, by, [&](std::size_t cell) { cells_[cell].push_back(id); });
  }
}

template <class F>
void ObstacleIndex::for_cells(double ax, double ay, double bx, double by, F&& f) const {
  // Clamped before the cast: a point far outside the grid must not overflow an int.
  auto cell_of = [&](double v, double v0, int n) {
    return static_cast<int>(std::clamp(std::floor((v - v0) / cell_), 0.0, double(n - 1)));
  };
  const int i0 = cell_of(ax, x0_, nx_), i1 = cell_of(bx, x0_, nx_);
  const int j0 = cell_of(ay, y0_, ny_), j1 = cell_of(by, y0_, ny_);
  for (int j = j0; j <= j1; ++j)
    for (int i = i0; i <= i1; ++i)
      f(static_cast<std::size_t>(j) * nx_ + i);
}

void ObstacleIndex::near(const Scene& scene, const Vec3& p, double radius,
                         std::vector<ObstacleRef>& out) const {
  out.clear();
  if (empty()) return;
  for_cells(p.x() - radius, p.y() - radius, p.x() + radius, p.y() + radius,
            [&](std::size_t cell) {
              for (int id : cells_[cell]) {
                const bool cyl = id < ncyl_;
                const double dist = cyl ? cylinder_distance(scene.cylinders[id], p)
                                        : box_distance(scene.boxes[id - ncyl_], p);
                if (dist > radius) continue;
                ObstacleRef ref{cyl ? ObstacleRef::kCylinder : ObstacleRef::kBox,
                                cyl ? id : id - ncyl_, dist};
                const bool dup = std::any_of(out.begin(), out.end(), [&](const ObstacleRef& o) {
                  return o.kind == ref.kind && o.index == ref.index;
                });
                if (!dup) out.push_back(ref);
              }
            });
  std::sort(out.begin(), out.end(), [](const ObstacleRef& a, const ObstacleRef& b) {
    if (a.distance != b.distance) return a.distance < b.distance;
    if (a.kind != b.kind) return a.kind < b.kind;
    return a.index < b.index;
  });
}

double ObstacleIndex::distance(const Scene& scene, const Vec3& p, double horizon) const {
  // Widen the search ring until something is found or the horizon is passed.
  thread_local std::vector<ObstacleRef> found;
  for (double r = cell_; ; r *= 2) {
    near(scene, p, std::min(r, horizon), found);
    if (!found.empty()) return found.front().distance;
    if (r >= horizon || r > 4 * cell_ * std::max(nx_, ny_)) break;
  }
  return std::numeric_limits<double>::infinity();
}

namespace {
// Does the segment a->b (parameter in [0,1]) pass within the cylinder's volume?
bool segment_hits_cylinder(const Cylinder& c, const Vec3& a, const Vec3& b) {
  const double dx = b.x() - a.x(), dy = b.y() - a.y();
  const double fx = a.x() - c.x, fy = a.y() - c.y;
  const double qa = dx * dx + dy * dy, qb = 2 * (fx * dx + fy * dy);
  const double qc = fx * fx + fy * fy - c.radius * c.radius;
  double t0 = 0, t1 = 1;
  if (qa < 1e-15) {
    if (qc > 0) return false;
  } else {
    const double disc = qb * qb - 4 * qa * qc;
    if (disc < 0) return false;
    const double s = std::sqrt(disc);
    t0 = std::max(0.0, (-qb - s) / (2 * qa));
    t1 = std::min(1.0, (-qb + s) / (2 * qa));
    if (t0 > t1) return false;
  }
  // Inside the infinite cylinder on [t0, t1]; it must also be below the top.
  const double z0 = a.z() + t0 * (b.z() - a.z()), z1 = a.z() + t1 * (b.z() - a.z());
  return std::min(z0, z1) <= c.height;
}

bool segment_hits_box(const Box& bx, const Vec3& a, const Vec3& b) {
  double t0 = 0, t1 = 1;
  for (int k = 0; k < 3; ++k) {
    const double d = b[k] - a[k];
    if (std::abs(d) < 1e-15) {
      if (a[k] < bx.min[k] || a[k] > bx.max[k]) return false;
      continue;
    }
    double ta = (bx.min[k] - a[k]) / d, tb = (bx.max[k] - a[k]) / d;
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta), t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  return true;
}
}  // namespace

bool ObstacleIndex::blocked(const Scene& scene, const Vec3& a, const Vec3& b) const {
  if (empty()) return false;
  bool hit = false;
  for_cells(std::min(a.x(), b.x()), std::min(a.y(), b.y()), std::max(a.x(), b.x()),
            std::max(a.y(), b.y()), [&](std::size_t cell) {
              for (int id : cells_[cell]) {
                if (hit) return;
                hit = id < ncyl_ ? segment_hits_cylinder(scene.cylinders[id], a, b)
                                 : segment_hits_box(scene.boxes[id - ncyl_], a, b);
              }
            });
  return hit;
}

}  // namespace swarmsim::engine
