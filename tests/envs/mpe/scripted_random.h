// A RandomSource whose draws are numbered, so a test can tell which draw landed where and check
// that a scenario's reset draws in the reference's order.
#pragma once

#include <cstdint>
#include <deque>
#include <stdexcept>
#include <string>
#include <utility>

#include "covey/core/random.h"

namespace covey::testing::mpe {

class ScriptedRandom final : public RandomSource {
 public:
  // next_double() returns draw_value(0), draw_value(1), ...; integer_below() pops `integers`.
  explicit ScriptedRandom(std::deque<int64_t> integers = {}) : integers_(std::move(integers)) {}
  static double draw_value(int k) { return (k + 1) / 128.0; }
  double next_double() override {
    log_ += 'd';
    return draw_value(doubles_++);
  }
  int64_t integer_below(int64_t n) override {
    if (integers_.empty()) throw std::logic_error("unexpected integer draw");
    const int64_t v = integers_.front();
    integers_.pop_front();
    if (v >= n) throw std::logic_error("scripted integer out of range");
    log_ += 'i';
    return v;
  }
  // The calls in order: 'i' for integer_below, 'd' for next_double.
  const std::string& log() const { return log_; }
  // The value uniform(low, high) gives for draw k.
  static double uniform_of(int k, double low, double high) { return low + (high - low) * draw_value(k); }

 private:
  std::deque<int64_t> integers_;
  int doubles_ = 0;
  std::string log_;
};

}  // namespace covey::testing::mpe
