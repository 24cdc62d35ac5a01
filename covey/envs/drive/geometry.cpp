#include "covey/envs/drive/geometry.h"

namespace covey::drive {

std::array<Vec2, 4> OrientedRect::corners() const {
  const Vec2 l = axis * half_length;
  const Vec2 w = side() * half_width;
  return {centre + l + w, centre - l + w, centre - l - w, centre + l - w};
}

Aabb OrientedRect::bounds() const {
  const double ex = std::abs(axis.x) * half_length + std::abs(axis.y) * half_width;
  const double ey = std::abs(axis.y) * half_length + std::abs(axis.x) * half_width;
  return {{centre.x - ex, centre.y - ey}, {centre.x + ex, centre.y + ey}};
}

bool contains(const OrientedRect& r, Vec2 p) {
  const Vec2 q = to_local(r, p);
  return std::abs(q.x) <= r.half_length && std::abs(q.y) <= r.half_width;
}

bool overlap(const OrientedRect& a, const OrientedRect& b) {
  const Vec2 d = b.centre - a.centre;
  // The slack keeps the reject strictly conservative: at a distance equal to the radii's sum the
  // rectangles can still touch corner to corner, and rounding must not decide that here.
  const double reach = a.bounding_radius() + b.bounding_radius() + 1e-9;
  if (norm2(d) > reach * reach) return false;
  // b's axis in a's frame is (c, s); b's side there is (-s, c). Each extent below is a rectangle's
  // half-size projected on the other's axis.
  const double c = std::abs(dot(a.axis, b.axis));
  const double s = std::abs(cross(a.axis, b.axis));
  if (std::abs(dot(d, a.axis)) > a.half_length + b.half_length * c + b.half_width * s) return false;
  if (std::abs(cross(a.axis, d)) > a.half_width + b.half_length * s + b.half_width * c)
    return false;
  if (std::abs(dot(d, b.axis)) > b.half_length + a.half_length * c + a.half_width * s) return false;
  return std::abs(cross(b.axis, d)) <= b.half_width + a.half_length * s + a.half_width * c;
}

OrientedRect segment_box(Vec2 a, Vec2 b, double half_thickness) {
  const Vec2 d = b - a;
  const double length = norm(d);
  const Vec2 axis = length > 0.0 ? Vec2{d.x / length, d.y / length} : Vec2{1.0, 0.0};
  return {(a + b) * 0.5, axis, length * 0.5, half_thickness};
}

}  // namespace covey::drive
