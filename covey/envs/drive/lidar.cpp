#include "covey/envs/drive/lidar.h"

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace covey::drive {

void Lidar::cast_all(const RectRayFrame& f, Vec2 forward, double* nearest) const {
  for (int k = 0; k < table_.beams(); ++k) {
    const double t = ray_distance(f, table_.direction(forward, k));
    if (t < nearest[k]) nearest[k] = t;
  }
}

void Lidar::finish(double* nearest) const {
  for (int k = 0; k < table_.beams(); ++k) nearest[k] = table_.value(nearest[k]);
}

void Lidar::scan(Vec2 origin, Vec2 forward, std::span<const OrientedRect> rects,
                 std::span<const int32_t> candidates, int32_t ego, double* out) const {
  const int n = table_.beams();
  const double range = table_.range();
  const double turn = table_.turn_sign();
  const double spacing = table_.spacing();
  const double first = table_.fan().first_angle;
  for (int k = 0; k < n; ++k) out[k] = std::numeric_limits<double>::infinity();
  for (const int32_t j : candidates) {
    if (j == ego) continue;
    const OrientedRect& r = rects[j];
    const Vec2 m = r.centre - origin;
    const double d2 = norm2(m);
    const double radius = r.bounding_radius();
    const double reach = range + radius + kRangeSlack;
    // Written so that a NaN pose is skipped too.
    if (!(d2 <= reach * reach)) continue;
    const RectRayFrame frame = ray_frame(origin, r);
    const double near = radius + kNearSlack;
    if (d2 <= near * near) {
      cast_all(frame, forward, out);
      continue;
    }
    // The corners in the beam frame: x forward, y toward growing beam angle. All lie within 90
    // degrees of the centre's direction, so cross products order them by angle.
    const auto beam_frame = [&](Vec2 v) { return Vec2{dot(forward, v), turn * cross(forward, v)}; };
    const Vec2 c = beam_frame(m);
    const Vec2 l = beam_frame(r.axis * r.half_length);
    const Vec2 w = beam_frame(r.side() * r.half_width);
    const Vec2 corners[4] = {c + l + w, c - l + w, c - l - w, c + l - w};
    int lo = 0;
    int hi = 0;
    for (int q = 1; q < 4; ++q) {
      if (cross(corners[lo], corners[q]) < 0.0) lo = q;
      if (cross(corners[hi], corners[q]) > 0.0) hi = q;
    }
    const double a_lo = std::atan2(corners[lo].y, corners[lo].x) - first;
    double a_hi = std::atan2(corners[hi].y, corners[hi].x) - first;
    if (a_hi < a_lo) a_hi += 2.0 * std::numbers::pi;
    const double f_lo = std::ceil((a_lo - kAngleSlack) / spacing);
    const double f_hi = std::floor((a_hi + kAngleSlack) / spacing);
    if (!(f_lo <= f_hi)) continue;  // no beam between, or a NaN heading
    const int k_lo = static_cast<int>(f_lo);
    const int k_hi = std::min(static_cast<int>(f_hi), k_lo + n - 1);
    for (int k = k_lo; k <= k_hi; ++k) {
      const int b = ((k % n) + n) % n;
      const double t = ray_distance(frame, table_.direction(forward, b));
      if (t < out[b]) out[b] = t;
    }
  }
  finish(out);
}

void Lidar::scan(const VehicleGrid& grid, std::span<const OrientedRect> rects, int32_t ego,
                 std::span<int32_t> scratch, double* out) const {
  if (scratch.size() < static_cast<size_t>(grid.capacity())) {
    throw std::invalid_argument(
        "drive lidar: the scratch holds fewer indices than the grid's capacity");
  }
  const OrientedRect& e = rects[ego];
  const int n = grid.query_within(e.centre, query_radius(grid.max_bounding_radius()),
                                  scratch.data(), static_cast<int>(scratch.size()));
  scan(e.centre, e.axis, rects, scratch.first(n), ego, out);
}

void Lidar::scan_brute_force(Vec2 origin, Vec2 forward, std::span<const OrientedRect> rects,
                             int32_t ego, double* out) const {
  for (int k = 0; k < table_.beams(); ++k) out[k] = std::numeric_limits<double>::infinity();
  for (int32_t j = 0; j < static_cast<int32_t>(rects.size()); ++j) {
    if (j != ego) cast_all(ray_frame(origin, rects[j]), forward, out);
  }
  finish(out);
}

}  // namespace covey::drive
