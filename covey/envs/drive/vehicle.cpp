#include "covey/envs/drive/vehicle.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace covey::drive {

namespace {

constexpr double kKmhPerMs = 3.6;

// The velocity part of a sub-step's result.
struct Velocity {
  double forward = 0;
  double lateral = 0;
  double yaw_rate = 0;
};

// What stays fixed while a command is held, computed once per env step: the command, its
// steering's trigonometry and the car's derived constants.
struct Held {
  DriveCommand command;
  double tan_steer = 0;
  double cos_steer = 1;
  double sin_steer = 0;
  double wheelbase = 0;
  double share_front = 0;  // the front axle's share of the weight: rear_axle / wheelbase
  // Per-wheel friction limits on an impulse (N s): the static load (the suspension force that
  // holds the car level at rest) * dt * wheel_friction.
  double limit_front = 0;
  double limit_rear = 0;
  double yaw_inertia = 0;
};

Held hold(const VehicleParams& p, const DriveCommand& c) {
  Held h;
  h.command = c;
  h.tan_steer = std::tan(c.steering);
  h.cos_steer = std::cos(c.steering);
  h.sin_steer = std::sin(c.steering);
  h.wheelbase = wheelbase(p);
  h.share_front = p.rear_axle / h.wheelbase;
  const double weight_impulse = p.mass * p.gravity * p.physics_dt * p.wheel_friction;
  h.limit_front = 0.5 * weight_impulse * h.share_front;
  h.limit_rear = 0.5 * weight_impulse * (1.0 - h.share_front);
  h.yaw_inertia = yaw_inertia(p);
  return h;
}

// The forward impulse Bullet gives one wheel rolling at `rolling_speed`: the engine's, or the
// brake-capped impulse that stops the wheel's share (a quarter) of the car's momentum.
double forward_impulse(const VehicleParams& p, const DriveCommand& c, double rolling_speed) {
  if (c.engine_force != 0.0) return c.engine_force * p.physics_dt;
  const double stop = -rolling_speed * 0.25 * p.mass;
  return std::clamp(stop, -c.brake_impulse, c.brake_impulse);
}

// Bullet's skid factor for one wheel: 1, or what scales (forward, side) back onto the ellipse
// (forward_friction_factor*forward)^2 + side^2 = limit^2.
double skid_factor(const VehicleParams& p, double forward, double side, double limit) {
  const double f = p.forward_friction_factor * forward;
  const double demand = std::sqrt(f * f + side * side);
  return demand > limit ? limit / demand : 1.0;
}

// The yaw rate r >= 0 at which a kinematic car with forward speed vx has lateral acceleration a,
// |v| * r = a with |v|^2 = vx^2 + (rear_axle * r)^2, solved for r^2 without cancellation.
double yaw_rate_for_lateral_accel(double vx, double rear_axle, double a) {
  const double vx2 = vx * vx;
  const double root = std::sqrt(vx2 * vx2 + 4.0 * rear_axle * rear_axle * a * a);
  const double denom = vx2 + root;
  return denom > 0.0 ? std::sqrt(2.0 * a * a / denom) : 0.0;
}

// The kinematic bicycle's velocities after one sub-step from forward speed vx.
Velocity kinematic_velocity(const VehicleParams& p, const Held& h, double vx) {
  const double l = h.wheelbase;
  const double tan_delta = h.tan_steer;
  const double slip_ratio = p.rear_axle * tan_delta / l;  // lateral / forward speed

  // The side impulse the turn asks of each wheel, as a fraction of its friction limit: the
  // centripetal force splits between the axles as their loads do, so the fraction is the same on
  // all four, |v|*|yaw rate| / (friction*g).
  const double speed = vx * std::sqrt(1.0 + slip_ratio * slip_ratio);
  const double lateral_demand = speed * std::fabs(vx * tan_delta / l);
  const double side_use = lateral_demand / (p.wheel_friction * p.gravity);

  // Every wheel rolls at vx here: the model has no slip, and the front wheels' steered rolling
  // direction is taken as the heading (the forward impulse is the car's, not the wheel's).
  const double fwd = forward_impulse(p, h.command, vx);
  const double s_front = skid_factor(p, fwd, side_use * h.limit_front, h.limit_front);
  const double s_rear = skid_factor(p, fwd, side_use * h.limit_rear, h.limit_rear);

  Velocity out;
  out.forward = std::max(0.0, vx + 2.0 * fwd * (s_front + s_rear) / p.mass);
  const double turn_sign = tan_delta < 0.0 ? -1.0 : 1.0;
  double yaw = out.forward * tan_delta / l;
  if (s_front < 1.0 || s_rear < 1.0) {
    // What the scaled side impulses still provide; the car turns no tighter than that allows.
    const double allowed =
        lateral_demand * (h.share_front * s_front + (1.0 - h.share_front) * s_rear);
    const double capped = yaw_rate_for_lateral_accel(out.forward, p.rear_axle, allowed);
    if (capped < std::fabs(yaw)) yaw = turn_sign * capped;
  }
  out.yaw_rate = yaw;
  out.lateral = p.rear_axle * yaw;
  return out;
}

// The dynamic bicycle's velocities after one sub-step from v.
Velocity dynamic_velocity(const VehicleParams& p, const Held& h, const Velocity& v) {
  const double dt = p.physics_dt;
  const double cos_d = h.cos_steer;
  const double sin_d = h.sin_steer;

  // Contact velocities in each wheel's frame: rolling (u) and sideways (w).
  const double front_lateral = v.lateral + p.front_axle * v.yaw_rate;
  const double u_front = v.forward * cos_d + front_lateral * sin_d;
  const double w_front = -v.forward * sin_d + front_lateral * cos_d;
  const double u_rear = v.forward;
  const double w_rear = v.lateral - p.rear_axle * v.yaw_rate;

  // Per-wheel impulses over the sub-step: forward as Bullet's, side from the linear tyre (half
  // the axle's stiffness per wheel), both scaled back onto Bullet's friction ellipse.
  double fwd_front = forward_impulse(p, h.command, u_front);
  double fwd_rear = forward_impulse(p, h.command, u_rear);
  double side_front = -0.5 * p.front_cornering_stiffness * std::atan2(w_front, u_front) * dt;
  double side_rear = -0.5 * p.rear_cornering_stiffness * std::atan2(w_rear, u_rear) * dt;
  const double s_front = skid_factor(p, fwd_front, side_front, h.limit_front);
  const double s_rear = skid_factor(p, fwd_rear, side_rear, h.limit_rear);
  fwd_front *= s_front;
  side_front *= s_front;
  fwd_rear *= s_rear;
  side_rear *= s_rear;

  // Both wheels of an axle, in the body frame (impulses; the left/right pair's yaw moments from
  // equal forward impulses cancel).
  const double front_x = 2.0 * (fwd_front * cos_d - side_front * sin_d);
  const double front_y = 2.0 * (fwd_front * sin_d + side_front * cos_d);
  const double rear_x = 2.0 * fwd_rear;
  const double rear_y = 2.0 * side_rear;

  Velocity out;
  out.forward = v.forward + (front_x + rear_x) / p.mass + v.lateral * v.yaw_rate * dt;
  out.lateral = v.lateral + (front_y + rear_y) / p.mass - v.forward * v.yaw_rate * dt;
  out.yaw_rate = v.yaw_rate + (p.front_axle * front_y - p.rear_axle * rear_y) / h.yaw_inertia;
  out.forward = std::max(0.0, out.forward);
  return out;
}

// One sub-step. The pose moves with the velocities the sub-step starts with (Bullet integrates
// the transforms before the raycast vehicle applies its impulses), then the velocities update.
void advance(const VehicleParams& params, const Held& held, VehicleState& state) {
  const double dt = params.physics_dt;
  const double cos_h = std::cos(state.heading);
  const double sin_h = std::sin(state.heading);
  state.x += (state.forward_speed * cos_h - state.lateral_speed * sin_h) * dt;
  state.y += (state.forward_speed * sin_h + state.lateral_speed * cos_h) * dt;
  double heading = state.heading + state.yaw_rate * dt;
  if (heading > std::numbers::pi || heading < -std::numbers::pi) {
    heading = std::remainder(heading, 2.0 * std::numbers::pi);
  }
  state.heading = heading;

  const Velocity start{state.forward_speed, state.lateral_speed, state.yaw_rate};
  Velocity next;
  if (params.model == VehicleModel::kKinematic) {
    next = kinematic_velocity(params, held, start.forward);
  } else {
    const double span = params.dynamic_blend_high - params.dynamic_blend_low;
    const double blend =
        span > 0.0 ? std::clamp((start.forward - params.dynamic_blend_low) / span, 0.0, 1.0)
                   : (start.forward >= params.dynamic_blend_low ? 1.0 : 0.0);
    if (blend <= 0.0) {
      next = kinematic_velocity(params, held, start.forward);
    } else if (blend >= 1.0) {
      next = dynamic_velocity(params, held, start);
    } else {
      const Velocity k = kinematic_velocity(params, held, start.forward);
      const Velocity d = dynamic_velocity(params, held, start);
      next.forward = blend * d.forward + (1.0 - blend) * k.forward;
      next.lateral = blend * d.lateral + (1.0 - blend) * k.lateral;
      next.yaw_rate = blend * d.yaw_rate + (1.0 - blend) * k.yaw_rate;
    }
  }
  state.forward_speed = next.forward;
  state.lateral_speed = next.lateral;
  state.yaw_rate = next.yaw_rate;
}

}  // namespace

VehicleParams vehicle_params(MetaDriveVersion version, VehicleModel model) {
  VehicleParams p;
  p.version = version;
  p.model = model;
  p.length = version == MetaDriveVersion::kMetaDrive025 ? 4.51 : 4.515;
  return p;
}

double wheelbase(const VehicleParams& params) { return params.front_axle + params.rear_axle; }

double yaw_inertia(const VehicleParams& params) {
  const double l = params.length;
  const double w = params.width;
  return params.mass * (l * l + w * w) / 12.0;
}

DriveCommand drive_command(const VehicleParams& params, const VehicleState& state,
                           float steer_action, float throttle_action) {
  const double steer = std::clamp(static_cast<double>(steer_action), -1.0, 1.0);
  const double throttle = std::clamp(static_cast<double>(throttle_action), -1.0, 1.0);
  DriveCommand c;
  c.steering = steer * params.max_steering_deg * (std::numbers::pi / 180.0);
  if (throttle >= 0.0) {
    c.brake_impulse = params.rolling_brake_impulse;
    c.engine_force = speed_kmh(state) > params.max_speed_kmh ? 0.0 : params.engine_force * throttle;
  } else if (params.version == MetaDriveVersion::kMetaDriveHead &&
             state.forward_speed < params.brake_deadzone) {
    c.brake_impulse = params.rolling_brake_impulse;
  } else {
    c.brake_impulse = params.brake_impulse * -throttle;
  }
  return c;
}

void substep(const VehicleParams& params, VehicleState& state, const DriveCommand& command) {
  advance(params, hold(params, command), state);
}

void step(const VehicleParams& params, VehicleState& state, float steer_action,
          float throttle_action) {
  const Held held = hold(params, drive_command(params, state, steer_action, throttle_action));
  for (int i = 0; i < params.substeps; ++i) advance(params, held, state);
}

double speed_kmh(const VehicleState& state) {
  return kKmhPerMs * std::hypot(state.forward_speed, state.lateral_speed);
}

Vec2 heading_vector(const VehicleState& state) {
  return {std::cos(state.heading), std::sin(state.heading)};
}

std::array<Vec2, 4> footprint(const VehicleParams& params, const VehicleState& state) {
  const Vec2 f = heading_vector(state);
  const Vec2 left{-f.y, f.x};
  const double hl = 0.5 * params.length;
  const double hw = 0.5 * params.width;
  auto corner = [&](double along, double across) {
    return Vec2{state.x + along * f.x + across * left.x,
                       state.y + along * f.y + across * left.y};
  };
  return {corner(hl, hw), corner(-hl, hw), corner(-hl, -hw), corner(hl, -hw)};
}

}  // namespace covey::drive
