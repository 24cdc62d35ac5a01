// The vehicle dynamics of MetaDrive's multi-agent scenarios (its "static_default" car on Bullet's
// raycast vehicle), for the drive env family: one car on flat ground, advanced one env step at a
// time from the two actions MetaDrive's agents send (metadriverse/metadrive, base_vehicle.py
// _set_action / _apply_throttle_brake and vehicle_type.py, at 0.2.5 and at 85e5dad).
//
// Frame. MetaDrive HEAD's physical frame: x, y on the ground, y to the LEFT of x (right-handed, z
// up); headings in radians, counter-clockwise from +x; the body frame has x forward and y to the
// car's left, so positive lateral speeds and yaw rates mean left. MetaDrive 0.2.5 reports the same
// world with y and headings negated; a 0.2.5 scenario converts, this unit never does.
//
// VehicleState is a car at a sub-step boundary: (x, y) the chassis centre in plan (MetaDrive's body
// origin, its centre of mass), heading, and its velocity in the body frame (forward_speed >= 0,
// lateral_speed, yaw_rate). step() holds (steering, throttle/brake) for the reference's 5 physics
// sub-steps of 0.02 s, as MetaDrive's decision_repeat does, and leaves the state at the env step's
// end. Actions are MetaDrive's: a0 in [-1, 1] steers the front wheels to a0 * 40 deg at once,
// positive to the left; a1 in [0, 1] drives 800*a1 N on each of the 4 wheels (cut while the speed
// read at the step's start is above 80 km/h), a1 in [-1, 0) brakes; no reverse.
//
// Longitudinal forces follow btRaycastVehicle::updateFriction per wheel and sub-step, in impulses
// (N s): a non-zero engine force gives engineForce*dt and the brake value is then ignored;
// otherwise the brake value caps the impulse that would stop the wheel's rolling motion (so
// MetaDrive's "brake 2" at a1 >= 0 is a rolling resistance, and braking never reverses the car);
// each wheel's impulses are scaled back, forward and side together, once (0.5*forward)^2 + side^2
// exceeds (suspensionForce*dt*frictionSlip)^2, Bullet's friction ellipse with its fwdFactor 0.5.
// Suspension forces are the static loads (the wheel loads that balance the car at rest).
//
// Models (VehicleModel):
//  - kKinematic (default): a kinematic bicycle on the reference's axle distances about the chassis
//    centre. The rear axle does not slip sideways: yaw_rate = forward_speed*tan(delta)/wheelbase,
//    lateral_speed = rear_axle*yaw_rate. A kinematic bicycle alone would turn at full lock at any
//    speed (40 deg at 80 km/h means 60 m/s^2), which Bullet's tyres cannot: their side impulses
//    saturate at friction*load, so the car slides wide instead. The model therefore caps the
//    lateral acceleration |v|*yaw_rate by what the friction ellipse leaves (wheel_friction*g when
//    neither driving nor braking), turning the car on the widest circle the tyres hold.
//  - kDynamic: a dynamic bicycle (forward and lateral speed, yaw rate) with linear tyres,
//    F = -C*slip angle, saturating through the same friction ellipse; the yaw inertia is Bullet's
//    for the chassis box. Slip angles are ill-defined near rest and the explicit tyre forces are
//    stiff there, so below dynamic_blend_low the kinematic update is used and up to
//    dynamic_blend_high the two are blended linearly in forward speed.
// Each sub-step first moves the pose with the velocities it starts with and then applies the
// forces to the velocities: Bullet's order (the raycast vehicle acts after the world integrated
// the transforms), a semi-implicit Euler step.
//
// Measured (HEAD parameters; tests/envs/drive/vehicle_figures_test.cpp prints and checks them;
// straight-line figures are the same for both models and both versions):
//   0-50 km/h, a1 = 1     4.8 s (48 steps)   4*800/1100 = 2.909 m/s^2 gives 4.77 s
//   0-80 km/h, a1 = 1     7.7 s (77 steps)   7.64 s
//   held at a1 = 1        79.99 to 81.03 km/h, mean 80.5 (the cap plus at most one step's 1.05)
//   stop from 50, a1 = -1 5.60 m, 0.8 s     2*0.9*g = 17.66 m/s^2: 5.46 m, +0.14 m as the pose
//                                            moves before each impulse (0.9 g would be 10.9 m)
//   stop from 50, a1 = -.5 7.21 m, 1.1 s    4*75/(1100*0.02) = 13.64 m/s^2: 7.07 m + 0.14 m
//   coast, a1 = 0          0.364 m/s^2: 50 km/h to rest in 38.2 s, 265 m
//   full lock, radius of the centre's path at 10 / 20 / 40 / 80 km/h (speed restored each step):
//     kinematic 3.27 / 3.45 / 13.97 / 55.9 m: geometry sqrt(rear_axle^2 + (wheelbase/tan 40)^2)
//               = 3.27 m (rear axle 2.94 m), then v^2/(0.9 g) = 3.50 / 13.98 / 55.9 m
//     dynamic   3.27 / 4.03 / 17.26 / 72.4 m: the steered front tyres' saturated force is 40 deg
//               off the body's side, so |v|*yaw rate reaches 6.6 to 6.8 m/s^2 at full lock and
//               at most about 8.6 (a0 = 0.3); between 4 and 8 deg at 80 km/h the rear saturates
//               first (C/load 17.4/rad rear, 15.5/rad front) and the car slides (body slip up to
//               0.26 rad coasting)
//   lateral limit          kinematic |v|*yaw rate <= 0.9*9.81 = 8.83 m/s^2 (reached at full lock
//                          from about 19 km/h on)
//
// Where MetaDrive's Bullet car would differ (estimated; the reference cannot run here):
//  - no suspension: no pitch, roll or load transfer. Braking pitches Bullet's car forward (centre
//    of mass 0.54 m up); at a1 = -0.5 its unloaded rear wheels would saturate, giving roughly
//    10 to 13.6 m/s^2 instead of 13.6; at a1 = -1 every wheel is saturated either way (1.8 g).
//  - Bullet scales a wheel's impulses only if its side impulse is non-zero: exactly straight and
//    axis-aligned, a full brake would give 4*150 N s per sub-step, 27.3 m/s^2 (3.5 m from
//    50 km/h). Floating point almost never gives exactly zero; we always scale.
//  - Bullet's brake stops its contact mass (about 735 kg of the 1100, with pitch and yaw), so
//    near rest its speed shrinks to a third per sub-step and the car creeps to rest; ours stops
//    exactly.
//  - Bullet's side impulses are a viscous constraint (cornering stiffness 10*m_c*v, see the
//    params): at low speed its contacts slip about 0.02*v rad at full lock, so its tight circle
//    is a few percent wider than the geometric one, and its two front wheels steer in parallel
//    (no Ackermann), so they scrub. At speed its steered front tyres drag the car (a car
//    sliding at full lock loses about 3 m/s^2); the kinematic model keeps its speed.
//  - No wheel spin or lock: Bullet's raycast vehicle has none either (its wheel rotation is
//    cosmetic), and 800 N per wheel is well inside friction, so there is no wheel slip to model.
//  - Bullet runs in single precision; we use doubles.
//  - The car always starts on the ground. MetaDrive 0.2.5 drops it from 1 m above its rest
//    height: throttle and steering do nothing for its first 4 to 5 env steps (0.45 s of free
//    fall) and it lands at 4.4 m/s. We do not reproduce that (HEAD spawns at rest height).
//
// Deterministic (plain doubles, no state outside its arguments) and allocation-free.
#pragma once

#include <array>
#include <cstdint>

#include "covey/envs/drive/geometry.h"

namespace covey::drive {

// Where MetaDrive's vehicle code differs between the version CoPO used (0.2.5) and HEAD (0.4.x,
// 85e5dad): the car's length, and braking at (near) rest.
enum class MetaDriveVersion : uint8_t { kMetaDrive025, kMetaDriveHead };

enum class VehicleModel : uint8_t { kKinematic, kDynamic };

// Every field defaults to the reference's value, except the tyre stiffnesses and blend speeds of
// the dynamic model, which the reference does not have (each says where it comes from).
struct VehicleParams {
  MetaDriveVersion version = MetaDriveVersion::kMetaDriveHead;
  VehicleModel model = VehicleModel::kKinematic;

  // Chassis box (vehicle_type.py DefaultVehicle). The length changed between versions: 4.51 at
  // 0.2.5, 4.515 at HEAD; vehicle_params() sets it with the version.
  double length = 4.515;  // m
  double width = 1.852;   // m
  double mass = 1100.0;   // kg (DefaultVehicle.MASS)
  // Wheel connection points from the chassis centre along the car (FRONT_WHEELBASE,
  // REAR_WHEELBASE); the wheelbase is their sum, 2.46894 m.
  double front_axle = 1.05234;  // m
  double rear_axle = 1.4166;    // m

  // Actuation (STATIC_BASE_VEHICLE in utils/space.py at 0.2.5, component/pg_space.py at HEAD).
  double max_steering_deg = 40.0;  // max_steering: front wheel angle at |a0| = 1
  double engine_force = 800.0;     // max_engine_force: N on each of the 4 wheels at a1 = 1
  // max_brake_force, but Bullet reads a brake value as the largest rolling-friction IMPULSE a
  // wheel may take per physics step (N s per 0.02 s), not a force: 150 could stop 4*150 N s =
  // 600 N s of momentum per sub-step (27 m/s^2) were friction not the tighter limit.
  double brake_impulse = 150.0;
  // _apply_throttle_brake's setBrake(2.0) at a1 >= 0 (and HEAD's near-rest brake): 4*2 N s per
  // sub-step is a 400 N rolling resistance, 0.36 m/s^2, while no engine force is applied.
  double rolling_brake_impulse = 2.0;
  // HEAD brakes with rolling_brake_impulse only while the forward speed is below this (its
  // DEADZONE, m/s); 0.2.5 always brakes with brake_impulse*|a1|.
  double brake_deadzone = 0.01;
  // max_speed (0.2.5), max_speed_km_h (HEAD): the engine force is 0 for an env step that starts
  // above it.
  double max_speed_kmh = 80.0;

  // Friction (wheel_friction -> Bullet's frictionSlip): a wheel's impulses per sub-step are
  // limited by load*dt*wheel_friction.
  double wheel_friction = 0.9;
  // btRaycastVehicle::updateFriction's fwdFactor: the forward impulse enters the friction ellipse
  // halved, so a straight-braking wheel may take twice load*dt*friction (1.8 g for the car).
  // 1.0 gives the textbook friction circle (0.9 g).
  double forward_friction_factor = 0.5;
  double gravity = 9.81;  // m/s^2, MetaDrive's world

  // Timing (MetaDrive's physics_world_step_size and decision_repeat).
  double physics_dt = 0.02;  // s
  int substeps = 5;          // per env step (0.1 s)

  // Dynamic model only. Cornering stiffness per axle (N/rad). Bullet's raycast vehicle has no
  // slip-angle tyre: per wheel and sub-step its side impulse removes 0.2 of the contact's sideways
  // velocity w times the chassis's effective mass m_c there (resolveSingleBilateral), a force
  // 10*m_c*w, i.e. a cornering stiffness 10*m_c*v that grows with speed. With m_c = 482 kg at a
  // front and 402 kg at a rear contact (the box's inertia, contact 0.54 m below the centre of
  // mass), at 10 m/s (36 km/h, a typical speed in these scenarios) that is 2 x 48 kN/rad front and
  // 2 x 40 kN/rad rear, the values here, and within the usual range for a car of 1100 kg.
  double front_cornering_stiffness = 96000.0;
  double rear_cornering_stiffness = 80000.0;
  // Forward speeds (m/s) between which the dynamic update takes over from the kinematic one. The
  // explicit tyre forces are stable above about 1.6 m/s (dt*(Cf+Cr)/(m*v) < 2 at 0.02 s); 2 m/s
  // keeps a margin, and by 4 m/s (14 km/h), where full lock asks only 6 m/s^2 of the tyres, the
  // dynamic model has taken over.
  double dynamic_blend_low = 2.0;
  double dynamic_blend_high = 4.0;
};

// The reference's car for a version: HEAD's 4.515 m or 0.2.5's 4.51 m long, the rest as default.
VehicleParams vehicle_params(MetaDriveVersion version,
                             VehicleModel model = VehicleModel::kKinematic);

struct VehicleState {
  double x = 0;              // m, chassis centre
  double y = 0;              // m
  double heading = 0;        // rad, counter-clockwise from +x; step() wraps it to [-pi, pi]
  double forward_speed = 0;  // m/s along the heading, never negative (no reverse)
  double lateral_speed = 0;  // m/s toward the car's left
  double yaw_rate = 0;       // rad/s, counter-clockwise positive
};

// What MetaDrive's _set_action hands Bullet for one env step: the same for every wheel, except
// that only the front two steer.
struct DriveCommand {
  double steering = 0;       // rad, front wheels, positive left
  double engine_force = 0;   // N per wheel
  double brake_impulse = 0;  // N s per wheel and sub-step; ignored while engine_force != 0
};

// MetaDrive's mapping of (a0, a1), clipped to [-1, 1] again as its before_step does, read on the
// state at the env step's start (the speed cap and HEAD's near-rest brake).
DriveCommand drive_command(const VehicleParams& params, const VehicleState& state,
                           float steer_action, float throttle_action);

// One env step: drive_command, then params.substeps physics sub-steps with that command.
void step(const VehicleParams& params, VehicleState& state, float steer_action,
          float throttle_action);

// One physics sub-step of params.physics_dt with a command held (step() is drive_command and
// substeps of these).
void substep(const VehicleParams& params, VehicleState& state, const DriveCommand& command);

// MetaDrive's speed_km_h: 3.6 * |velocity| in the plane, unsigned (sideways motion counts).
double speed_kmh(const VehicleState& state);
// (cos heading, sin heading): MetaDrive's heading vector, the car's nose direction.
Vec2 heading_vector(const VehicleState& state);
// The chassis box in plan, length x width about (x, y): front-left, rear-left, rear-right,
// front-right (counter-clockwise).
std::array<Vec2, 4> footprint(const VehicleParams& params, const VehicleState& state);

// Derived figures the model uses, for tests and callers. The yaw inertia is Bullet's for the
// chassis box (a compound shape takes its bounding box's): mass*(length^2 + width^2)/12.
double wheelbase(const VehicleParams& params);
double yaw_inertia(const VehicleParams& params);

}  // namespace covey::drive
