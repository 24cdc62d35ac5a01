#include "covey/envs/drive/distance_detector.h"

#include <limits>

namespace covey::drive {

void DistanceDetector::detect(const StaticBoxGrid& boxes, Vec2 origin, Vec2 forward,
                              double* out) const {
  for (int k = 0; k < table_.beams(); ++k) {
    const Vec2 dir = table_.direction(forward, k);
    out[k] = table_.value(boxes.ray_distance(origin, dir, table_.range(), mask_));
  }
}

void DistanceDetector::detect_brute_force(const StaticBoxGrid& boxes, Vec2 origin, Vec2 forward,
                                          double* out) const {
  for (int k = 0; k < table_.beams(); ++k) {
    const Vec2 dir = table_.direction(forward, k);
    double nearest = std::numeric_limits<double>::infinity();
    for (int i = 0; i < boxes.size(); ++i) {
      if ((boxes.tag(i) & mask_) != 0)
        nearest = std::min(nearest, ray_distance(origin, dir, boxes.box(i)));
    }
    out[k] = table_.value(nearest);
  }
}

}  // namespace covey::drive
