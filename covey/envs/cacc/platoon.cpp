#include "covey/envs/cacc/platoon.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace covey::cacc {

namespace {
double clip(double x, double low, double high) { return std::min(std::max(x, low), high); }
}  // namespace

double ovm_speed(double headway) {
  if (headway <= kHeadwayStop) return 0.0;
  if (headway < kHeadwayGo) {
    return kSpeedMax / 2 * (1 - std::cos(std::numbers::pi * (headway - kHeadwayStop) / (kHeadwayGo - kHeadwayStop)));
  }
  return kSpeedMax;
}

void Platoon::refresh_desired_speed() {
  desired_speed.resize(headway.size());
  for (size_t i = 0; i < headway.size(); ++i) desired_speed[i] = ovm_speed(headway[i]);
}

Platoon initial_platoon(Scenario scenario, int n, double draw) {
  Platoon p;
  p.headway.assign(n, kHeadwayTarget);
  p.velocity.assign(n, kSpeedTarget);
  p.accel.assign(n, 0.0);
  p.leader_velocity.assign(kEpisodeSteps + 1, kSpeedTarget);
  if (scenario == Scenario::kCatchup) {
    p.headway[0] = kHeadwayTarget * (1.5 + draw);
  } else {
    const double start = kSpeedTarget * (1.5 + draw);
    p.velocity.assign(n, start);
    // np.linspace(start, 15, 300): k*step + start, the last entry exactly 15.
    constexpr int kSlowdownSteps = 300;
    const double step = (kSpeedTarget - start) / (kSlowdownSteps - 1);
    for (int k = 0; k < kSlowdownSteps - 1; ++k) p.leader_velocity[k] = k * step + start;
    p.leader_velocity[kSlowdownSteps - 1] = kSpeedTarget;
  }
  p.refresh_desired_speed();
  return p;
}

void step(Platoon& p, const int32_t* actions, StepScratch& scratch, double* eval_reward, double* train_reward) {
  const int n = p.n();
  if (p.collision) {
    std::fill(eval_reward, eval_reward + n, -kCollisionPenalty);
    std::fill(train_reward, train_reward + n, -kCollisionPenalty);
    ++p.t;
    return;
  }
  scratch.next_velocity.resize(n);
  scratch.next_accel.resize(n);
  for (int i = 0; i < n; ++i) {
    const double v = p.velocity[i];
    const double u = kActionAlpha[actions[i]] * (p.desired_speed[i] - v) +
                     kActionBeta[actions[i]] * (p.lead_velocity(i) - v);
    const double v_next = clip(v + clip(u, -kAccelMax, kAccelMax) * kDt, 0.0, kSpeedMax);
    scratch.next_velocity[i] = v_next;
    scratch.next_accel[i] = (v_next - v) / kDt;
  }
  for (int i = 0; i < n; ++i) {
    const double lead = p.lead_velocity(i);
    const double lead_next = i ? scratch.next_velocity[i - 1] : p.leader_velocity[p.t + 1];
    p.headway[i] = p.headway[i] + 0.5 * kDt * (lead + lead_next - p.velocity[i] - scratch.next_velocity[i]);
  }
  for (int i = 0; i < n; ++i) p.desired_speed[i] = ovm_speed(p.headway[i]);
  std::copy(scratch.next_velocity.begin(), scratch.next_velocity.end(), p.velocity.begin());
  std::copy(scratch.next_accel.begin(), scratch.next_accel.end(), p.accel.begin());
  ++p.t;

  if (*std::min_element(p.headway.begin(), p.headway.end()) < kHeadwayMin) {
    p.collision = true;
    std::fill(eval_reward, eval_reward + n, -kCollisionPenalty);
    std::fill(train_reward, train_reward + n, -kCollisionPenalty);
    return;
  }
  for (int i = 0; i < n; ++i) {
    const double dh = p.headway[i] - kHeadwayTarget;
    const double dv = p.velocity[i] - kSpeedTarget;
    const double u = p.accel[i];
    const double r = -(dh * dh) + -kRewardV * (dv * dv) + -kRewardU * (u * u);
    const double close = std::min(p.headway[i] - kCollisionHeadway, 0.0);
    eval_reward[i] = r;
    train_reward[i] = r + -kCollisionWeight * (close * close);
  }
}

void observe(const Platoon& p, int i, double out[kObsSize]) {
  const double v = p.velocity[i];
  const double lead = p.lead_velocity(i);
  out[0] = (v - kSpeedTarget) / kSpeedTarget;
  out[1] = clip((lead - v) / kVelocityDiffScale, -2.0, 2.0);
  out[2] = clip((p.desired_speed[i] - v) / kVelocityDiffScale, -2.0, 2.0);
  out[3] = (p.headway[i] + (lead - v) * kDt - kHeadwayTarget) / kHeadwayTarget;
  out[4] = p.accel[i] / kAccelMax;
}

double numpy_sum(const double* x, int64_t n) {
  if (n < 8) {
    double sum = 0.0;
    for (int64_t i = 0; i < n; ++i) sum += x[i];
    return sum;
  }
  if (n <= 128) {
    double r[8];
    for (int j = 0; j < 8; ++j) r[j] = x[j];
    int64_t i = 8;
    for (; i < n - (n % 8); i += 8) {
      for (int j = 0; j < 8; ++j) r[j] += x[i + j];
    }
    double sum = ((r[0] + r[1]) + (r[2] + r[3])) + ((r[4] + r[5]) + (r[6] + r[7]));
    for (; i < n; ++i) sum += x[i];
    return sum;
  }
  int64_t half = n / 2;
  half -= half % 8;
  return numpy_sum(x, half) + numpy_sum(x + half, n - half);
}

}  // namespace covey::cacc
