#include "covey/envs/drive/contacts.h"

namespace covey::drive {

int overlapping_pairs(const VehicleGrid& grid, std::span<const OrientedRect> rects, RectPair* out,
                      int capacity) {
  int count = 0;
  const double max_radius = grid.max_bounding_radius();
  for (const int32_t i : grid.binned()) {
    // overlap() rejects pairs farther apart than the radii's sum plus its own slack, 1e-9.
    const double reach = rects[i].bounding_radius() + max_radius + 1e-6;
    grid.for_each_within(rects[i].centre, reach, [&](int32_t j) {
      if (j <= i || !overlap(rects[i], rects[j])) return;
      if (count < capacity) out[count] = {i, j};
      ++count;
    });
  }
  return count;
}

int overlapping_pairs_brute_force(std::span<const OrientedRect> rects,
                                  std::span<const uint8_t> present, RectPair* out, int capacity) {
  int count = 0;
  const int32_t n = static_cast<int32_t>(rects.size());
  for (int32_t i = 0; i < n; ++i) {
    if (!present.empty() && present[i] == 0) continue;
    for (int32_t j = i + 1; j < n; ++j) {
      if (!present.empty() && present[j] == 0) continue;
      if (!overlap(rects[i], rects[j])) continue;
      if (count < capacity) out[count] = {i, j};
      ++count;
    }
  }
  return count;
}

}  // namespace covey::drive
