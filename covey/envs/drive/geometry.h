// 2-D collision geometry of the drive family: vectors, oriented rectangles (vehicle footprints,
// lane-line boxes, sidewalk boxes) and the exact tests the simulation makes with them.
//
// Frame: any right-handed plane frame; an angle turns +x toward +y (counter-clockwise when seen
// with +y to the left of +x, as in the physical frame). Everything is double precision and no
// function allocates or throws.
//
// OrientedRect: `centre`, unit `axis` along its length, `half_length` along axis and `half_width`
// along side() = axis turned +90 degrees. It is a closed set: boundary points belong to it, so two
// rectangles that only touch overlap, as two boxes in contact do for Bullet's box-box detector.
//
// Thick segments: a segment a-b thickened by a half-thickness is the rectangle segment_box()
// builds, with flat ends at a and b. MetaDrive draws every lane line, on straight and curved lanes
// alike, as such boxes between points 4 m apart on the lane edge, so testing the same boxes is the
// exact reproduction of its contacts, including the slivers that consecutive boxes leave open on
// the outside of a bend and cover twice on the inside. An arc primitive would be closer to the
// drawn curve and further from the reference, so there is none.
//
// Rays: a unit direction from an origin; ray_distance() is the distance along it to where it
// enters a rectangle, 0 when the origin is inside, +infinity when it misses. The ray is unbounded:
// callers compare the distance with their range.
#pragma once

#include <array>
#include <cmath>
#include <limits>

namespace covey::drive {

struct Vec2 {
  double x = 0.0;
  double y = 0.0;
};

constexpr Vec2 operator+(Vec2 a, Vec2 b) { return {a.x + b.x, a.y + b.y}; }
constexpr Vec2 operator-(Vec2 a, Vec2 b) { return {a.x - b.x, a.y - b.y}; }
constexpr Vec2 operator-(Vec2 a) { return {-a.x, -a.y}; }
constexpr Vec2 operator*(Vec2 a, double s) { return {a.x * s, a.y * s}; }
constexpr Vec2 operator*(double s, Vec2 a) { return {a.x * s, a.y * s}; }
constexpr bool operator==(Vec2 a, Vec2 b) { return a.x == b.x && a.y == b.y; }
constexpr double dot(Vec2 a, Vec2 b) { return a.x * b.x + a.y * b.y; }
// The z component of a x b: positive when b lies counter-clockwise of a.
constexpr double cross(Vec2 a, Vec2 b) { return a.x * b.y - a.y * b.x; }
constexpr double norm2(Vec2 a) { return dot(a, a); }
inline double norm(Vec2 a) { return std::sqrt(norm2(a)); }
// a turned +90 degrees.
constexpr Vec2 perp(Vec2 a) { return {-a.y, a.x}; }
inline Vec2 unit_vector(double angle) { return {std::cos(angle), std::sin(angle)}; }

// An axis-aligned box [lo, hi], closed.
struct Aabb {
  Vec2 lo;
  Vec2 hi;
};

constexpr bool overlap(const Aabb& a, const Aabb& b) {
  return a.lo.x <= b.hi.x && b.lo.x <= a.hi.x && a.lo.y <= b.hi.y && b.lo.y <= a.hi.y;
}

struct OrientedRect {
  Vec2 centre;
  Vec2 axis{1.0, 0.0};
  double half_length = 0.0;
  double half_width = 0.0;

  static OrientedRect from_heading(Vec2 centre, double heading, double half_length,
                                   double half_width) {
    return {centre, unit_vector(heading), half_length, half_width};
  }
  constexpr Vec2 side() const { return perp(axis); }
  // The radius of the circle about the centre through the corners.
  double bounding_radius() const {
    return std::sqrt(half_length * half_length + half_width * half_width);
  }
  // Front-left, rear-left, rear-right, front-right: counter-clockwise.
  std::array<Vec2, 4> corners() const;
  Aabb bounds() const;
};

// p in r's frame: (along axis, along side) from the centre.
constexpr Vec2 to_local(const OrientedRect& r, Vec2 p) {
  const Vec2 d = p - r.centre;
  return {dot(d, r.axis), cross(r.axis, d)};
}

bool contains(const OrientedRect& r, Vec2 p);

// Exact separating-axis test (the two axes of each), after a bounding-circle reject that only
// rejects pairs the axes would also separate.
bool overlap(const OrientedRect& a, const OrientedRect& b);

// The box of segment a-b thickened by half_thickness on each side: centre at the midpoint, axis
// along a -> b, half length |b - a|/2. A point segment gets axis +x.
OrientedRect segment_box(Vec2 a, Vec2 b, double half_thickness);

inline bool overlaps_thick_segment(const OrientedRect& r, Vec2 a, Vec2 b, double half_thickness) {
  return overlap(r, segment_box(a, b, half_thickness));
}

// A ray origin expressed in one rectangle's frame: the part of the slab test that does not depend
// on the direction, so a sensor casting many beams at one rectangle computes it once. Casting
// through it and through ray_distance(origin, dir, rect) is the same arithmetic, bit for bit.
struct RectRayFrame {
  Vec2 origin;  // in the rectangle's frame
  Vec2 axis;
  double half_length = 0.0;
  double half_width = 0.0;
};

constexpr RectRayFrame ray_frame(Vec2 origin, const OrientedRect& r) {
  return {to_local(r, origin), r.axis, r.half_length, r.half_width};
}

namespace detail {
// Narrows [near, far] to the parameters where o + t d lies in the slab |.| <= h; false when empty.
inline bool clip_to_slab(double o, double d, double h, double& near, double& far) {
  // A direction this close to parallel makes 1/d overflow; parallel is then the exact answer.
  if (std::abs(d) < 1e-300) return std::abs(o) <= h;
  const double inv = 1.0 / d;
  double t0 = (-h - o) * inv;
  double t1 = (h - o) * inv;
  if (t0 > t1) std::swap(t0, t1);
  if (t0 > near) near = t0;
  if (t1 < far) far = t1;
  return near <= far;
}
}  // namespace detail

// Entry distance of the ray origin + t*dir, t >= 0 (dir a unit vector), into the rectangle.
inline double ray_distance(const RectRayFrame& f, Vec2 dir) {
  double near = 0.0;
  double far = std::numeric_limits<double>::infinity();
  if (!detail::clip_to_slab(f.origin.x, dot(dir, f.axis), f.half_length, near, far)) {
    return std::numeric_limits<double>::infinity();
  }
  if (!detail::clip_to_slab(f.origin.y, cross(f.axis, dir), f.half_width, near, far)) {
    return std::numeric_limits<double>::infinity();
  }
  return near;
}

inline double ray_distance(Vec2 origin, Vec2 dir, const OrientedRect& r) {
  return ray_distance(ray_frame(origin, r), dir);
}

inline double ray_thick_segment_distance(Vec2 origin, Vec2 dir, Vec2 a, Vec2 b,
                                         double half_thickness) {
  return ray_distance(origin, dir, segment_box(a, b, half_thickness));
}

}  // namespace covey::drive
