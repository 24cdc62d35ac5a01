#include "covey/envs/drive/beam_fan.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace covey::drive {

BeamTable::BeamTable(const BeamFan& fan) : fan_(fan), spacing_(2.0 * std::numbers::pi / fan.beams) {
  if (fan.beams < 1 || fan.beams > kMaxBeams) {
    throw std::invalid_argument("drive beams: beam count must be in [1, " +
                                std::to_string(kMaxBeams) + "], got " + std::to_string(fan.beams));
  }
  if (!(fan.range > 0.0) || !std::isfinite(fan.range)) {
    throw std::invalid_argument("drive beams: the range must be finite and > 0, got " +
                                std::to_string(fan.range));
  }
  // Bounded so that beam indices computed from angles stay small integers.
  if (!(std::abs(fan.first_angle) <= 2.0 * std::numbers::pi)) {
    throw std::invalid_argument("drive beams: the first angle must lie in [-2 pi, 2 pi], got " +
                                std::to_string(fan.first_angle));
  }
  offsets_.resize(fan.beams);
  for (int k = 0; k < fan.beams; ++k) {
    const double a = fan.first_angle + k * spacing_;
    offsets_[k] = {std::cos(a), turn_sign() * std::sin(a)};
  }
}

}  // namespace covey::drive
