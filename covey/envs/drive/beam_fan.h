// Fans of range-sensor beams around a vehicle: MetaDrive's lidar and distance detectors.
//
// BeamFan: `beams` rays spread evenly over the full circle. Beam k leaves at angle
// first_angle + k * 360deg / beams from the forward direction, turned counter-clockwise (toward
// +y of the frame the poses are in) or clockwise. In the physical frame (+y left of +x) MetaDrive
// HEAD's sensors turn counter-clockwise and 0.2.5's clockwise: HEAD's lidar beam k is 0.2.5's beam
// (72 - k) mod 72. A beam's value is distance / range, or 1 when nothing is hit within range.
//
// BeamTable: a fan with each beam's direction relative to forward worked out once, so a vehicle's
// beams cost a rotation each and no trigonometry. Beam 0 of a fan starting at 0 is forward itself,
// bit for bit.
#pragma once

#include <numbers>
#include <vector>

#include "covey/envs/drive/geometry.h"

namespace covey::drive {

enum class BeamTurn { kCounterClockwise, kClockwise };

// The direction in which each MetaDrive version numbers its sensor beams, in the physical frame.
inline constexpr BeamTurn kHeadBeamTurn = BeamTurn::kCounterClockwise;
inline constexpr BeamTurn kV025BeamTurn = BeamTurn::kClockwise;

struct BeamFan {
  int beams = 72;
  double first_angle = 0.0;  // radians from forward, in the turn direction
  double range = 40.0;       // metres
  BeamTurn turn = BeamTurn::kCounterClockwise;
};

// The vehicle lidar of the intersection, roundabout and bottleneck: 72 beams 5 degrees apart,
// 40 m, beam 0 straight ahead.
constexpr BeamFan vehicle_lidar_fan(BeamTurn turn) { return {72, 0.0, 40.0, turn}; }
// Bottleneck's side detector (50 m) and lane-line detector (20 m): 4 beams, beam k at 90 + 90k
// degrees. Physical order: HEAD left, back, right, front; 0.2.5 right, back, left, front.
constexpr BeamFan side_detector_fan(BeamTurn turn) { return {4, std::numbers::pi / 2, 50.0, turn}; }
constexpr BeamFan lane_line_detector_fan(BeamTurn turn) {
  return {4, std::numbers::pi / 2, 20.0, turn};
}

class BeamTable {
 public:
  static constexpr int kMaxBeams = 1024;

  // Throws std::invalid_argument unless 1 <= beams <= kMaxBeams, the range is finite and > 0 and
  // |first_angle| <= 2 pi.
  explicit BeamTable(const BeamFan& fan);

  const BeamFan& fan() const { return fan_; }
  int beams() const { return fan_.beams; }
  double range() const { return fan_.range; }
  double spacing() const { return spacing_; }  // radians
  // +1 when beam angles grow counter-clockwise, -1 when clockwise.
  double turn_sign() const { return fan_.turn == BeamTurn::kClockwise ? -1.0 : 1.0; }
  // Beam k's world direction for a vehicle facing `forward` (a unit vector).
  Vec2 direction(Vec2 forward, int k) const {
    const Vec2 o = offsets_[k];
    return {forward.x * o.x - forward.y * o.y, forward.x * o.y + forward.y * o.x};
  }
  // The value of a beam whose nearest hit is `distance` away (+infinity for none).
  double value(double distance) const {
    return distance <= fan_.range ? distance / fan_.range : 1.0;
  }

 private:
  BeamFan fan_;
  double spacing_;
  std::vector<Vec2> offsets_;  // beam k's direction for forward = (1, 0)
};

}  // namespace covey::drive
