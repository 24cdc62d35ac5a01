// Vehicle-vehicle contact: the pairs of footprint rectangles that overlap, found through a
// VehicleGrid so that the cost grows with the vehicles near each other rather than with all pairs.
// MetaDrive flags a crash when two chassis boxes overlap after any physics sub-step, so this runs
// once per sub-step on freshly rebuilt grids.
//
// overlapping_pairs lists each overlapping pair of binned rectangles once as (first < second),
// ordered by first and then by grid order; overlapping_pairs_brute_force tests every pair and lists
// them ordered by (first, second). Both use overlap() from geometry.h, so they find the same set.
// Neither allocates.
#pragma once

#include <cstdint>
#include <span>

#include "covey/envs/drive/geometry.h"
#include "covey/envs/drive/spatial_grid.h"

namespace covey::drive {

struct RectPair {
  int32_t first = 0;
  int32_t second = 0;
};

// rects must be what grid was last rebuilt from. Writes up to capacity pairs and returns how many
// overlap, which may be more.
int overlapping_pairs(const VehicleGrid& grid, std::span<const OrientedRect> rects, RectPair* out,
                      int capacity);
// The same over rects[i] with present empty or present[i] != 0.
int overlapping_pairs_brute_force(std::span<const OrientedRect> rects,
                                  std::span<const uint8_t> present, RectPair* out, int capacity);

}  // namespace covey::drive
