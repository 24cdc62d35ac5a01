// MetaDrive's vehicle lidar in the plane: a fan of beams (beam_fan.h) from a vehicle's centre
// against the other vehicles' footprint rectangles, each beam's value its nearest hit's distance
// over the range, or 1.
//
// Lidar::scan works per obstacle, not per beam. An obstacle whose centre lies beyond range + its
// bounding radius cannot be hit. Otherwise, seen from the origin, a convex shape that does not
// contain it spans less than 180 degrees, bounded by its two extreme corners; only the beams inside
// that angle, widened by kAngleSlack, are cast at it, and an obstacle whose bounding circle comes
// within kNearSlack of the origin gets every beam. Each beam keeps its nearest hit. The cast is the
// one scan_brute_force() makes, so the two agree bit for bit whenever the candidates include every
// rectangle whose centre lies within query_radius() (a VehicleGrid query of that radius lists
// them): the slacks dwarf the rounding in the angles, so each beam or obstacle skipped would have
// missed or hit beyond range. The cost grows with the obstacles near the vehicle and the beams
// they cover, and nothing allocates. An origin inside an obstacle (vehicles that already overlap:
// a crash) reads 0 on every beam, the ray starting within it.
#pragma once

#include <cstdint>
#include <span>

#include "covey/envs/drive/beam_fan.h"
#include "covey/envs/drive/geometry.h"
#include "covey/envs/drive/spatial_grid.h"

namespace covey::drive {

class Lidar {
 public:
  static constexpr double kAngleSlack = 1e-6;  // radians
  static constexpr double kRangeSlack = 1e-6;  // metres
  static constexpr double kNearSlack = 0.1;    // metres

  // Throws std::invalid_argument as BeamTable does.
  explicit Lidar(const BeamFan& fan) : table_(fan) {}

  const BeamTable& table() const { return table_; }
  int beams() const { return table_.beams(); }
  // The radius about the origin within which a rectangle's centre must lie for it to be seen,
  // given the largest bounding radius among the rectangles.
  double query_radius(double max_bounding_radius) const {
    return table_.range() + max_bounding_radius + 2.0 * kRangeSlack;
  }

  // Writes beams() values to out for a vehicle at origin facing `forward` (a unit vector).
  // candidates index rects without repeats; ego, if among them, is skipped (pass -1 for none).
  void scan(Vec2 origin, Vec2 forward, std::span<const OrientedRect> rects,
            std::span<const int32_t> candidates, int32_t ego, double* out) const;
  // rects[ego]'s lidar, its candidates queried from grid (rebuilt from rects) into scratch, which
  // must hold grid.capacity() indices. Throws std::invalid_argument when it is shorter.
  void scan(const VehicleGrid& grid, std::span<const OrientedRect> rects, int32_t ego,
            std::span<int32_t> scratch, double* out) const;
  // Every beam against every rectangle but ego: the reference for scan().
  void scan_brute_force(Vec2 origin, Vec2 forward, std::span<const OrientedRect> rects, int32_t ego,
                        double* out) const;

 private:
  void cast_all(const RectRayFrame& f, Vec2 forward, double* nearest) const;
  void finish(double* nearest) const;

  BeamTable table_;
};

}  // namespace covey::drive
