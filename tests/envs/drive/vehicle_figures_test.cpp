// The vehicle models' driving figures (acceleration, top speed, braking, coasting, turning),
// measured on the models, printed as the table the header and the docs quote, and each checked
// against what the reference's parameters imply analytically:
//   build/covey_tests --gtest_filter='DriveVehicleFigures*'
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <utility>

#include "covey/envs/drive/vehicle.h"

namespace covey::testing {
namespace {

using drive::MetaDriveVersion;
using drive::VehicleModel;
using drive::VehicleParams;
using drive::VehicleState;

constexpr double kFiguresKmh = 3.6;

VehicleParams figures_params(VehicleModel model) {
  return drive::vehicle_params(MetaDriveVersion::kMetaDriveHead, model);
}

const char* figures_model_name(VehicleModel model) {
  return model == VehicleModel::kKinematic ? "kinematic" : "dynamic";
}

// Env steps at full throttle from rest until the speed reaches kmh.
int figures_steps_to(const VehicleParams& p, double kmh) {
  VehicleState s;
  for (int i = 1; i <= 10000; ++i) {
    drive::step(p, s, 0.0f, 1.0f);
    if (drive::speed_kmh(s) >= kmh) return i;
  }
  return -1;
}

struct FiguresStop {
  int steps = 0;
  double distance = 0;
};

FiguresStop figures_stop_from(const VehicleParams& p, double kmh, float a1) {
  VehicleState s;
  s.forward_speed = kmh / kFiguresKmh;
  FiguresStop out;
  while (s.forward_speed > 0.0 && out.steps < 100000) {
    drive::step(p, s, 0.0f, a1);
    ++out.steps;
  }
  out.distance = s.x;
  return out;
}

struct FiguresTurn {
  double radius = 0;   // m, the chassis centre's path: |v| / yaw rate
  double lateral = 0;  // m/s^2, |v| * yaw rate
};

// Full lock at a speed restored (direction kept) before every env step, a0 = 1, a1 = 0, for 20 s.
FiguresTurn figures_full_lock(const VehicleParams& p, double kmh) {
  VehicleState s;
  s.forward_speed = kmh / kFiguresKmh;
  for (int i = 0; i < 200; ++i) {
    const double scale = kmh / drive::speed_kmh(s);
    s.forward_speed *= scale;
    s.lateral_speed *= scale;
    drive::step(p, s, 1.0f, 0.0f);
  }
  const double v = std::hypot(s.forward_speed, s.lateral_speed);
  return {v / s.yaw_rate, v * s.yaw_rate};
}

TEST(DriveVehicleFigures, AccelerationTopSpeedBrakingAndCoastingMatchTheReferenceParameters) {
  const VehicleParams p = figures_params(VehicleModel::kKinematic);
  const double g = p.gravity;
  const double engine = 4.0 * p.engine_force / p.mass;
  std::printf("| figure | measured (both models) | analytic |\n|---|---|---|\n");

  const int to50 = figures_steps_to(p, 50.0);
  const int to80 = figures_steps_to(p, 80.0);
  std::printf("| 0-50 km/h, full throttle | %.1f s (%d steps) | %.3f s |\n", to50 * 0.1, to50,
              50.0 / kFiguresKmh / engine);
  std::printf("| 0-80 km/h, full throttle | %.1f s (%d steps) | %.3f s |\n", to80 * 0.1, to80,
              80.0 / kFiguresKmh / engine);
  EXPECT_EQ(to50, static_cast<int>(std::ceil(50.0 / kFiguresKmh / engine / 0.1)));
  EXPECT_EQ(to80, static_cast<int>(std::ceil(80.0 / kFiguresKmh / engine / 0.1)));

  VehicleState s;
  double low = 1e9;
  double high = 0;
  double sum = 0;
  for (int i = 0; i < 600; ++i) {
    drive::step(p, s, 0.0f, 1.0f);
    if (i < 100) continue;
    const double kmh = drive::speed_kmh(s);
    low = std::min(low, kmh);
    high = std::max(high, kmh);
    sum += kmh;
  }
  const double gain = engine * 0.1 * kFiguresKmh;
  std::printf("| speed at full throttle, 10-60 s | %.2f to %.2f km/h, mean %.2f | 80 to %.2f |\n",
              low, high, sum / 500, 80.0 + gain);
  EXPECT_LE(high, 80.0 + gain);
  EXPECT_GT(low, 79.0);

  const double v0 = 50.0 / kFiguresKmh;
  const double full = 2.0 * p.wheel_friction * g;  // Bullet's ellipse halves the forward impulse
  const double half = 4.0 * 75.0 / (p.mass * p.physics_dt);
  for (auto [a1, decel] : {std::pair{-1.0f, full}, std::pair{-0.5f, half}}) {
    const FiguresStop stop = figures_stop_from(p, 50.0, a1);
    // Continuous v^2/2a, plus half a sub-step's travel: the pose moves before the impulse acts.
    const double expected = v0 * v0 / (2.0 * decel) + 0.5 * v0 * p.physics_dt;
    std::printf("| stop from 50 km/h, a1 = %.1f | %.2f m, %d steps | %.2f m (%.2f m/s^2) |\n", a1,
                stop.distance, stop.steps, expected, decel);
    EXPECT_NEAR(stop.distance, expected, 0.01);
  }
  const double coast = 4.0 * p.rolling_brake_impulse / (p.mass * p.physics_dt);
  const FiguresStop rolled = figures_stop_from(p, 50.0, 0.0f);
  std::printf("| coast from 50 km/h, a1 = 0 | %.1f m, %.1f s | %.1f m at %.4f m/s^2 |\n",
              rolled.distance, rolled.steps * 0.1, v0 * v0 / (2.0 * coast), coast);
  EXPECT_NEAR(rolled.distance, v0 * v0 / (2.0 * coast), 0.5);
  EXPECT_NEAR(rolled.steps * 0.1, v0 / coast, 0.1);
}

TEST(DriveVehicleFigures, FullLockTurningRadiusAndLateralLimit) {
  const double mu_g = 0.9 * 9.81;
  std::printf("| full lock | model | radius (m) | speed * yaw rate (m/s^2) |\n|---|---|---|---|\n");
  for (VehicleModel model : {VehicleModel::kKinematic, VehicleModel::kDynamic}) {
    const VehicleParams p = figures_params(model);
    const double l = drive::wheelbase(p);
    const double geometric = std::hypot(p.rear_axle, l / std::tan(40.0 * std::numbers::pi / 180.0));
    for (double kmh : {10.0, 20.0, 40.0, 80.0}) {
      const FiguresTurn t = figures_full_lock(p, kmh);
      std::printf("| %.0f km/h | %s | %.2f | %.2f |\n", kmh, figures_model_name(model), t.radius,
                  t.lateral);
      const double v = kmh / kFiguresKmh;
      // Geometry, or the widest circle friction holds, whichever is wider (within the speed lost
      // over one step).
      const double kinematic = std::max(geometric, v * v / mu_g);
      if (model == VehicleModel::kKinematic) {
        EXPECT_NEAR(t.radius, kinematic, 0.02 * kinematic) << kmh;
        EXPECT_LE(t.lateral, mu_g * (1 + 1e-12));
      } else {
        EXPECT_GT(t.radius, 0.98 * kinematic) << kmh;
        EXPECT_LE(t.lateral, mu_g * 1.01);
      }
    }
  }
}

}  // namespace
}  // namespace covey::testing
