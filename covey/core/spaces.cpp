#include "covey/core/spaces.h"

#include <cmath>
#include <sstream>

#include "covey/core/error.h"

namespace covey {

int64_t shape_size(const std::vector<int64_t>& shape) {
  int64_t n = 1;
  for (int64_t d : shape) n *= d;
  return n;
}

std::string shape_to_string(const std::vector<int64_t>& shape) {
  std::ostringstream s;
  s << "(";
  for (size_t i = 0; i < shape.size(); ++i) s << (i ? ", " : "") << shape[i];
  if (shape.size() == 1) s << ",";
  s << ")";
  return s.str();
}

namespace {

// A Box shape's element count; InputError for a negative dimension or a count no int64 holds (a
// shape read from a file: a policy.json's action space).
int64_t checked_shape_size(const std::vector<int64_t>& shape) {
  int64_t n = 1;
  for (int64_t d : shape) {
    if (d < 0) throw InputError("Box shape " + shape_to_string(shape) + " has a negative dimension");
    if (__builtin_mul_overflow(n, d, &n)) throw InputError("Box shape " + shape_to_string(shape) + " has too many elements");
  }
  return n;
}

}  // namespace

Space Space::discrete(int64_t n) {
  if (n < 1) throw InputError("Discrete space needs n >= 1, got " + std::to_string(n));
  Space s;
  s.kind_ = Kind::kDiscrete;
  s.n_ = n;
  return s;
}

Space Space::box(float low, float high, std::vector<int64_t> shape) {
  const int64_t count = checked_shape_size(shape);
  return box(std::vector<float>(count, low), std::vector<float>(count, high), std::move(shape));
}

Space Space::box(std::vector<float> low, std::vector<float> high, std::vector<int64_t> shape) {
  const auto count = static_cast<size_t>(checked_shape_size(shape));
  if (low.size() != count || high.size() != count) {
    throw InputError("Box bounds have " + std::to_string(low.size()) + "/" + std::to_string(high.size()) +
                     " elements, shape " + shape_to_string(shape) + " needs " + std::to_string(count));
  }
  for (size_t i = 0; i < count; ++i) {
    if (std::isnan(low[i]) || std::isnan(high[i]) || low[i] > high[i]) {
      std::ostringstream m;
      m << "Box bound " << i << " is invalid: low " << low[i] << ", high " << high[i];
      throw InputError(m.str());
    }
  }
  Space s;
  s.kind_ = Kind::kBox;
  s.n_ = 0;
  s.shape_ = std::move(shape);
  s.low_ = std::move(low);
  s.high_ = std::move(high);
  return s;
}

int64_t Space::size() const { return is_discrete() ? 1 : shape_size(shape_); }

bool Space::contains(int64_t value) const { return is_discrete() && value >= 0 && value < n_; }

bool Space::contains(std::span<const float> values) const {
  if (!is_box() || values.size() != low_.size()) return false;
  for (size_t i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values[i]) || values[i] < low_[i] || values[i] > high_[i]) return false;
  }
  return true;
}

std::string Space::to_string() const {
  std::ostringstream s;
  if (is_discrete()) {
    s << "Discrete(" << n_ << ")";
    return s.str();
  }
  bool uniform = true;
  for (size_t i = 1; i < low_.size(); ++i) uniform = uniform && low_[i] == low_[0] && high_[i] == high_[0];
  if (uniform && !low_.empty()) {
    s << "Box(" << low_[0] << ", " << high_[0] << ", " << shape_to_string(shape_) << ")";
  } else {
    s << "Box([";
    for (size_t i = 0; i < low_.size(); ++i) s << (i ? ", " : "") << low_[i];
    s << "], [";
    for (size_t i = 0; i < high_.size(); ++i) s << (i ? ", " : "") << high_[i];
    s << "], " << shape_to_string(shape_) << ")";
  }
  return s.str();
}

}  // namespace covey
