// Action and observation spaces.
//
// A Space is either Discrete(n) — integer values 0..n-1 — or Box(low, high, shape) — float32
// arrays with element-wise bounds. Spaces are plain values: cheap to copy, compared with ==, and
// they validate what is put in them (InputError names the offending element and value).
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace covey {

class Space {
 public:
  enum class Kind { kDiscrete, kBox };

  // Discrete(n), n >= 1.
  static Space discrete(int64_t n);
  // Box with the same bounds for every element; low <= high, both not NaN.
  static Space box(float low, float high, std::vector<int64_t> shape);
  // Box with per-element bounds (low.size() == high.size() == product of shape).
  static Space box(std::vector<float> low, std::vector<float> high, std::vector<int64_t> shape);

  Kind kind() const { return kind_; }
  bool is_discrete() const { return kind_ == Kind::kDiscrete; }
  bool is_box() const { return kind_ == Kind::kBox; }
  // Discrete: the number of values n.
  int64_t n() const { return n_; }
  // Box: the shape, the bounds, and the number of elements (1 for Discrete).
  const std::vector<int64_t>& shape() const { return shape_; }
  const std::vector<float>& low() const { return low_; }
  const std::vector<float>& high() const { return high_; }
  int64_t size() const;

  bool contains(int64_t value) const;                  // Discrete membership
  bool contains(std::span<const float> values) const;  // Box membership (finite and in bounds)

  // "Discrete(5)" or "Box(0, 1, (5,))" (per-element bounds print as "Box([..], [..], (d,))").
  std::string to_string() const;

  bool operator==(const Space&) const = default;

 private:
  Kind kind_ = Kind::kDiscrete;
  int64_t n_ = 1;
  std::vector<int64_t> shape_;
  std::vector<float> low_, high_;
};

// Product of a shape's dimensions (1 for an empty shape).
int64_t shape_size(const std::vector<int64_t>& shape);
std::string shape_to_string(const std::vector<int64_t>& shape);

}  // namespace covey
