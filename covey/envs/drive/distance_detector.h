// MetaDrive's distance detectors: beams from a vehicle's centre against the static lane-line
// boxes (bottleneck's side detector and lane-line detector, beam_fan.h gives their fans).
//
// Static boxes carry the tags below (StaticBoxGrid's tag words). The side detector senses
// continuous lines (yellow centre lines and white continuous or side lines), the lane-line
// detector those and the dashes of broken lines; neither ever senses a sidewalk, whose tag exists
// for the footprint contact test (StaticBoxGrid::touched_tags).
//
// DistanceDetector::detect casts each beam through the grid's ray walk; detect_brute_force casts
// it at every box. Both take each beam's nearest entry with the same ray test, so they agree bit
// for bit. Values are distance / range, or 1 when nothing is entered within range.
#pragma once

#include <cstdint>

#include "covey/envs/drive/beam_fan.h"
#include "covey/envs/drive/geometry.h"
#include "covey/envs/drive/spatial_grid.h"

namespace covey::drive {

inline constexpr uint32_t kYellowLineTag = 1u << 0;  // the yellow continuous centre line
inline constexpr uint32_t kWhiteLineTag = 1u << 1;   // a white continuous or side line
inline constexpr uint32_t kBrokenLineTag = 1u << 2;  // one dash of a broken line
inline constexpr uint32_t kSidewalkTag = 1u << 3;    // a sidewalk piece

inline constexpr uint32_t kSideDetectorMask = kYellowLineTag | kWhiteLineTag;
inline constexpr uint32_t kLaneLineDetectorMask = kYellowLineTag | kWhiteLineTag | kBrokenLineTag;

class DistanceDetector {
 public:
  // Senses the boxes with a tag in mask. Throws std::invalid_argument as BeamTable does.
  DistanceDetector(const BeamFan& fan, uint32_t mask) : table_(fan), mask_(mask) {}

  const BeamTable& table() const { return table_; }
  uint32_t mask() const { return mask_; }
  // Writes table().beams() values to out for a vehicle at origin facing `forward` (a unit vector).
  void detect(const StaticBoxGrid& boxes, Vec2 origin, Vec2 forward, double* out) const;
  void detect_brute_force(const StaticBoxGrid& boxes, Vec2 origin, Vec2 forward, double* out) const;

 private:
  BeamTable table_;
  uint32_t mask_;
};

}  // namespace covey::drive
