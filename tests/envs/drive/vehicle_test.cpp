// The drive family's vehicle dynamics against what the reference's parameters imply: engine
// acceleration, the 80 km/h cap, braking, coasting, steering sign and geometry, the tyres'
// lateral limit, the dynamic model against the kinematic one and the linear bicycle, the two
// versions' braking at rest, the readouts and determinism.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <numbers>
#include <vector>

#include "covey/envs/drive/vehicle.h"

namespace covey::testing {
namespace {

using drive::MetaDriveVersion;
using drive::VehicleModel;
using drive::VehicleParams;
using drive::VehicleState;

constexpr VehicleModel kVehicleModels[] = {VehicleModel::kKinematic, VehicleModel::kDynamic};

VehicleParams vehicle_head(VehicleModel model) {
  return drive::vehicle_params(MetaDriveVersion::kMetaDriveHead, model);
}

VehicleState vehicle_moving(double forward_speed) {
  VehicleState s;
  s.forward_speed = forward_speed;
  return s;
}

double vehicle_planar_speed(const VehicleState& s) {
  return std::hypot(s.forward_speed, s.lateral_speed);
}

// The speed change of one env step under a constant total forward impulse per sub-step.
double vehicle_step_gain(const VehicleParams& p, double impulse_per_substep) {
  return p.substeps * impulse_per_substep / p.mass;
}

// Radius of the circle through three points.
double vehicle_circumradius(double ax, double ay, double bx, double by, double cx, double cy) {
  const double a = std::hypot(bx - cx, by - cy);
  const double b = std::hypot(ax - cx, ay - cy);
  const double c = std::hypot(ax - bx, ay - by);
  const double area2 = std::fabs((bx - ax) * (cy - ay) - (by - ay) * (cx - ax));
  return a * b * c / (2.0 * area2);
}

// A fixed pseudo-random action sequence (an LCG: the test needs variety, not quality).
struct VehicleActionStream {
  uint64_t x = 12345;
  float next() {
    x = x * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<float>(static_cast<double>(x >> 11) / 9007199254740992.0 * 2.0 - 1.0);
  }
};

TEST(DriveVehicle, FullThrottleFromRestAcceleratesAtFourEngineForcesOverMass) {
  for (VehicleModel model : kVehicleModels) {
    const VehicleParams p = vehicle_head(model);
    const double accel = 4.0 * p.engine_force / p.mass;  // 2.909 m/s^2
    VehicleState s;
    drive::step(p, s, 0.0f, 1.0f);
    EXPECT_NEAR(s.forward_speed, accel * 0.1, 1e-12);
    // The pose moves with each sub-step's starting speed: 0, 1, 2, 3, 4 gains of accel*dt.
    EXPECT_NEAR(s.x, p.physics_dt * (accel * p.physics_dt) * 10.0, 1e-12);
    for (int i = 1; i < 40; ++i) drive::step(p, s, 0.0f, 1.0f);
    EXPECT_NEAR(s.forward_speed, accel * 4.0, 1e-9);
    EXPECT_EQ(s.y, 0.0);
    EXPECT_EQ(s.heading, 0.0);
  }
}

TEST(DriveVehicle, SpeedCapCutsTheEngineForStepsStartingAboveEightyKmh) {
  for (VehicleModel model : kVehicleModels) {
    const VehicleParams p = vehicle_head(model);
    const double gain_kmh = 3.6 * vehicle_step_gain(p, 4.0 * p.engine_force * p.physics_dt);
    VehicleState s;
    double top = 0;
    bool capped = false;
    for (int i = 0; i < 600; ++i) {
      const bool above = drive::speed_kmh(s) > p.max_speed_kmh;
      const double before = s.forward_speed;
      drive::step(p, s, 0.0f, 1.0f);
      if (above) {
        capped = true;
        EXPECT_LT(s.forward_speed, before);  // coasting on the rolling brake
      }
      top = std::max(top, drive::speed_kmh(s));
      if (i > 100) {
        EXPECT_GT(drive::speed_kmh(s), p.max_speed_kmh - gain_kmh);
      }
    }
    EXPECT_TRUE(capped);
    EXPECT_LE(top, p.max_speed_kmh + gain_kmh + 1e-9);
    EXPECT_GT(top, p.max_speed_kmh);
  }
  // The comparison is strict, on the speed at the step's start.
  const VehicleParams p = vehicle_head(VehicleModel::kKinematic);
  EXPECT_EQ(drive::drive_command(p, vehicle_moving(80.0 / 3.6), 0.0f, 1.0f).engine_force, 800.0);
  EXPECT_EQ(drive::drive_command(p, vehicle_moving(80.01 / 3.6), 0.0f, 1.0f).engine_force, 0.0);
}

TEST(DriveVehicle, BrakingStopsWithoutReversingAndHoldsTheCar) {
  for (MetaDriveVersion version :
       {MetaDriveVersion::kMetaDrive025, MetaDriveVersion::kMetaDriveHead}) {
    for (VehicleModel model : kVehicleModels) {
      for (float brake : {-1.0f, -0.5f, -0.05f}) {
        const VehicleParams p = drive::vehicle_params(version, model);
        VehicleState s = vehicle_moving(50.0 / 3.6);
        double last_x = s.x;
        for (int i = 0; i < 200; ++i) {
          const double before = s.forward_speed;
          drive::step(p, s, 0.0f, brake);
          EXPECT_LE(s.forward_speed, before);
          EXPECT_GE(s.forward_speed, 0.0);
          EXPECT_GE(s.x, last_x);
          last_x = s.x;
        }
        EXPECT_EQ(s.forward_speed, 0.0);
        const double rest_x = s.x;
        drive::step(p, s, 0.0f, brake);
        EXPECT_EQ(s.x, rest_x);
      }
    }
  }
}

TEST(DriveVehicle, BrakeDecelerationIsBulletsImpulseCapUnderItsFrictionEllipse) {
  const VehicleParams p = vehicle_head(VehicleModel::kKinematic);
  const double g = p.gravity;
  const double v0 = 50.0 / 3.6;
  auto first_substep_decel = [&](const VehicleParams& params, float a1) {
    VehicleState s = vehicle_moving(v0);
    drive::substep(params, s, drive::drive_command(params, s, 0.0f, a1));
    return (v0 - s.forward_speed) / params.physics_dt;
  };
  // Full brake: 150 N s per wheel exceeds what friction allows; Bullet's forward impulse enters
  // the ellipse halved, so the car stops at twice friction*g.
  EXPECT_NEAR(first_substep_decel(p, -1.0f), 2.0 * p.wheel_friction * g, 1e-9);
  // Half brake: 75 N s per wheel is inside the ellipse (the lighter rear wheel's limit is 82.8).
  EXPECT_NEAR(first_substep_decel(p, -0.5f), 4.0 * 75.0 / (p.mass * p.physics_dt), 1e-9);
  // The textbook friction circle instead.
  VehicleParams circle = p;
  circle.forward_friction_factor = 1.0;
  EXPECT_NEAR(first_substep_decel(circle, -1.0f), p.wheel_friction * g, 1e-9);
}

TEST(DriveVehicle, ZeroThrottleCoastsOnTheRollingBrake) {
  for (VehicleModel model : kVehicleModels) {
    const VehicleParams p = vehicle_head(model);
    const double loss = vehicle_step_gain(p, 4.0 * p.rolling_brake_impulse);  // 0.0364 m/s
    VehicleState s = vehicle_moving(50.0 / 3.6);
    drive::step(p, s, 0.0f, 0.0f);
    EXPECT_NEAR(s.forward_speed, 50.0 / 3.6 - loss, 1e-12);
    for (int i = 0; i < 600; ++i) drive::step(p, s, 0.0f, 0.0f);
    EXPECT_EQ(s.forward_speed, 0.0);
  }
}

TEST(DriveVehicle, AnyPositiveThrottleReleasesTheRollingBrakeAsBulletDoes) {
  // Bullet ignores a wheel's brake while its engine force is non-zero, so a tiny throttle drives
  // (0.08 N per wheel) instead of coasting against the 400 N rolling resistance.
  const VehicleParams p = vehicle_head(VehicleModel::kKinematic);
  VehicleState s = vehicle_moving(10.0);
  drive::step(p, s, 0.0f, 1e-4f);
  EXPECT_GT(s.forward_speed, 10.0);
}

TEST(DriveVehicle, PositiveSteeringTurnsLeftAndNegativeMirrorsIt) {
  for (VehicleModel model : kVehicleModels) {
    const VehicleParams p = vehicle_head(model);
    VehicleState left = vehicle_moving(8.0);
    VehicleState right = vehicle_moving(8.0);
    for (int i = 0; i < 10; ++i) {
      drive::step(p, left, 0.3f, 0.2f);
      drive::step(p, right, -0.3f, 0.2f);
    }
    EXPECT_GT(left.heading, 0.1);
    EXPECT_GT(left.y, 0.5);
    EXPECT_GT(left.yaw_rate, 0.0);
    EXPECT_DOUBLE_EQ(right.heading, -left.heading);
    EXPECT_DOUBLE_EQ(right.y, -left.y);
    EXPECT_DOUBLE_EQ(right.x, left.x);
    EXPECT_DOUBLE_EQ(right.forward_speed, left.forward_speed);
  }
}

TEST(DriveVehicle, KinematicTurningRadiusAtLowSpeedIsTheBicycleGeometryAboutTheCentre) {
  const VehicleParams p = vehicle_head(VehicleModel::kKinematic);
  const double l = drive::wheelbase(p);
  for (float a0 : {1.0f, 0.5f, -0.5f}) {
    const double delta = std::fabs(a0) * p.max_steering_deg * std::numbers::pi / 180.0;
    // The rear axle turns on l/tan(delta); the chassis centre lies rear_axle ahead of it.
    const double expected = std::hypot(p.rear_axle, l / std::tan(delta));
    VehicleState s = vehicle_moving(4.0);  // 6 m/s^2 at full lock: inside the tyres' limit
    std::vector<VehicleState> path;
    for (int i = 0; i < 40; ++i) {
      drive::step(p, s, a0, 0.0f);
      path.push_back(s);
    }
    const double radius = vehicle_circumradius(path[10].x, path[10].y, path[20].x, path[20].y,
                                               path[30].x, path[30].y);
    EXPECT_NEAR(radius, expected, 2e-3 * expected) << "a0 " << a0;
    EXPECT_NEAR(vehicle_planar_speed(s) / std::fabs(s.yaw_rate), expected, 1e-9 * expected);
  }
  EXPECT_NEAR(std::hypot(p.rear_axle, l / std::tan(40.0 * std::numbers::pi / 180.0)), 3.2656, 1e-4);
}

TEST(DriveVehicle, KinematicLateralAccelerationStaysWithinFrictionAtSpeed) {
  const VehicleParams p = vehicle_head(VehicleModel::kKinematic);
  const double limit = p.wheel_friction * p.gravity;
  for (float a1 : {1.0f, 0.0f, -0.3f, -1.0f}) {
    VehicleState s = vehicle_moving(22.0);
    double highest = 0;
    for (int i = 0; i < 20; ++i) {
      drive::step(p, s, 1.0f, a1);
      const double lateral = vehicle_planar_speed(s) * std::fabs(s.yaw_rate);
      EXPECT_LE(lateral, limit * (1.0 + 1e-12));
      highest = std::max(highest, lateral);
    }
    // Turning only, the limit binds (steering at full lock asks for 60 m/s^2).
    if (a1 == 0.0f) {
      EXPECT_GT(highest, 0.999 * limit);
    }
    if (a1 == 1.0f) {
      EXPECT_GT(highest, 0.97 * limit);  // the engine takes a share of the ellipse
    }
  }
}

TEST(DriveVehicle, DynamicSteadyTurnStaysWithinFriction) {
  const VehicleParams p = vehicle_head(VehicleModel::kDynamic);
  for (float a0 : {1.0f, 0.3f}) {
    VehicleState s = vehicle_moving(20.0);
    for (int i = 0; i < 100; ++i) {
      drive::step(p, s, a0, 0.0f);
      s.forward_speed = std::max(s.forward_speed, 15.0);  // a crude cruise control
    }
    drive::step(p, s, a0, 0.0f);
    EXPECT_LE(vehicle_planar_speed(s) * std::fabs(s.yaw_rate), p.wheel_friction * p.gravity * 1.01);
    EXPECT_GT(s.yaw_rate, 0.0);
  }
}

TEST(DriveVehicle, DynamicMatchesKinematicAtLowSpeedAndSmallSteering) {
  const VehicleParams pk = vehicle_head(VehicleModel::kKinematic);
  const VehicleParams pd = vehicle_head(VehicleModel::kDynamic);
  // Above the blend speeds, 2 degrees at 6 m/s.
  VehicleState k = vehicle_moving(6.0);
  VehicleState d = vehicle_moving(6.0);
  for (int i = 0; i < 30; ++i) {
    drive::step(pk, k, 0.05f, 0.0f);
    drive::step(pd, d, 0.05f, 0.0f);
  }
  EXPECT_NEAR(d.yaw_rate, k.yaw_rate, 0.02 * k.yaw_rate);
  EXPECT_NEAR(d.x, k.x, 0.2);
  EXPECT_NEAR(d.y, k.y, 0.2);
  // The dynamic model's front tyres also drag (their side force has a rearward part).
  EXPECT_NEAR(d.forward_speed, k.forward_speed, 0.01);
  // Below dynamic_blend_low the dynamic model is the kinematic one.
  VehicleState k2 = vehicle_moving(1.5);
  VehicleState d2 = vehicle_moving(1.5);
  for (int i = 0; i < 5; ++i) {
    drive::step(pk, k2, 0.7f, -0.02f);
    drive::step(pd, d2, 0.7f, -0.02f);
  }
  EXPECT_EQ(std::memcmp(&k2, &d2, sizeof(VehicleState)), 0);
}

TEST(DriveVehicle, DynamicModelUndersteersAsTheLinearBicyclePredicts) {
  const VehicleParams p = vehicle_head(VehicleModel::kDynamic);
  const double l = drive::wheelbase(p);
  const double understeer = p.mass / l *
                            (p.rear_axle / p.front_cornering_stiffness -
                             p.front_axle / p.rear_cornering_stiffness);  // rad per m/s^2
  const double delta = 0.05 * p.max_steering_deg * std::numbers::pi / 180.0;
  for (double v : {8.0, 14.0, 20.0}) {
    VehicleState s = vehicle_moving(v);
    for (int i = 0; i < 60; ++i) {
      s.forward_speed = v;
      drive::step(p, s, 0.05f, 0.0f);
    }
    const double expected = v * delta / (l + understeer * v * v);
    EXPECT_NEAR(s.yaw_rate, expected, 0.01 * expected) << v << " m/s";
  }
}

TEST(DriveVehicle, HeadBrakesWithTheRollingBrakeNearRestAndVersion025DoesNot) {
  const VehicleParams head = vehicle_head(VehicleModel::kKinematic);
  const VehicleParams old =
      drive::vehicle_params(MetaDriveVersion::kMetaDrive025, VehicleModel::kKinematic);
  EXPECT_EQ(old.length, 4.51);
  EXPECT_EQ(head.length, 4.515);
  const VehicleState creeping = vehicle_moving(0.009);
  EXPECT_EQ(drive::drive_command(head, creeping, 0.0f, -1.0f).brake_impulse, 2.0);
  EXPECT_EQ(drive::drive_command(old, creeping, 0.0f, -1.0f).brake_impulse, 150.0);
  EXPECT_EQ(drive::drive_command(head, vehicle_moving(0.5), 0.0f, -0.5f).brake_impulse, 75.0);
  EXPECT_EQ(drive::drive_command(old, vehicle_moving(0.5), 0.0f, -0.5f).brake_impulse, 75.0);
  EXPECT_EQ(drive::drive_command(old, vehicle_moving(0.0), 0.0f, -0.5f).brake_impulse, 75.0);
  // So HEAD's car rolls a little further before it stops: the rolling brake takes 0.0073 m/s a
  // sub-step, 150 stops it in one.
  VehicleState h = creeping;
  VehicleState o = creeping;
  drive::substep(head, h, drive::drive_command(head, h, 0.0f, -1.0f));
  drive::substep(old, o, drive::drive_command(old, o, 0.0f, -1.0f));
  EXPECT_NEAR(h.forward_speed, 0.009 - 4.0 * 2.0 / head.mass, 1e-15);
  EXPECT_EQ(o.forward_speed, 0.0);
  drive::step(head, h, 0.0f, -1.0f);
  drive::step(old, o, 0.0f, -1.0f);
  EXPECT_EQ(h.forward_speed, 0.0);
  EXPECT_GT(h.x, o.x);
}

TEST(DriveVehicle, SameInputsGiveBitIdenticalStatesWhateverElseIsStepped) {
  for (VehicleModel model : kVehicleModels) {
    const VehicleParams p = vehicle_head(model);
    VehicleActionStream first;
    VehicleActionStream second;
    VehicleState a = vehicle_moving(3.0);
    VehicleState b = vehicle_moving(3.0);
    VehicleState other = vehicle_moving(12.0);
    for (int i = 0; i < 1000; ++i) {
      const float a0 = first.next();
      const float a1 = first.next();
      drive::step(p, a, a0, a1);
      drive::step(p, other, a1, a0);  // interleaved: no hidden state between vehicles
      const float b0 = second.next();
      const float b1 = second.next();
      drive::step(p, b, b0, b1);
      ASSERT_GE(a.forward_speed, 0.0);
      ASSERT_LE(std::fabs(a.heading), std::numbers::pi);
    }
    EXPECT_EQ(std::memcmp(&a, &b, sizeof(VehicleState)), 0);
  }
}

TEST(DriveVehicle, ReadoutsAreMetaDrivesUnsignedSpeedHeadingVectorAndBox) {
  VehicleState s;
  s.forward_speed = 3.0;
  s.lateral_speed = -4.0;
  EXPECT_DOUBLE_EQ(drive::speed_kmh(s), 18.0);

  const VehicleParams p = vehicle_head(VehicleModel::kKinematic);
  s.x = 1.0;
  s.y = 2.0;
  s.heading = std::numbers::pi / 2;
  const drive::Vec2 h = drive::heading_vector(s);
  EXPECT_NEAR(h.x, 0.0, 1e-15);
  EXPECT_DOUBLE_EQ(h.y, 1.0);
  const auto box = drive::footprint(p, s);
  const double hl = p.length / 2;
  const double hw = p.width / 2;
  const double expect[4][2] = {
      {1 - hw, 2 + hl}, {1 - hw, 2 - hl}, {1 + hw, 2 - hl}, {1 + hw, 2 + hl}};
  double area2 = 0;
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(box[i].x, expect[i][0], 1e-12) << i;
    EXPECT_NEAR(box[i].y, expect[i][1], 1e-12) << i;
    const auto& q = box[(i + 1) % 4];
    area2 += box[i].x * q.y - q.x * box[i].y;
  }
  EXPECT_NEAR(area2 / 2, p.length * p.width, 1e-12);  // counter-clockwise
  EXPECT_NEAR(drive::yaw_inertia(p), 1100.0 * (4.515 * 4.515 + 1.852 * 1.852) / 12.0, 1e-9);
  EXPECT_NEAR(drive::wheelbase(p), 2.46894, 1e-12);
}

}  // namespace
}  // namespace covey::testing
