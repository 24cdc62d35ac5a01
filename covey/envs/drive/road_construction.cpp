#include "covey/envs/drive/road_construction.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

namespace covey::drive {
namespace {

// The lane beside `lane`, `offset` metres to its right (negative: to its left).
Lane beside(const Lane& lane, double offset) {
  if (!lane.is_arc()) return lane.shifted(offset);
  // Right of an arc is toward its centre when it bends right.
  return lane.with_radius(lane.radius() - lane.bend() * offset);
}

}  // namespace

void create_road_from(RoadNetworkBuilder& net, const Lane& lane, int lane_count,
                      std::string_view from, std::string_view to, bool toward_smaller_index,
                      RoadLines lines) {
  if (lane_count < 1)
    throw std::invalid_argument("create_road_from: lane_count must be at least 1");
  const int others = lane_count - 1;
  const double width = lane.width();
  std::vector<Lane> lanes;
  Lane current = lane;
  for (int i = others; i >= 1; --i) {
    Lane next = beside(current, toward_smaller_index ? -width : width);
    if (i == 1) {
      if (toward_smaller_index) {
        next.set_lines(lines.center, lines.inner);
      } else {
        next.set_lines(lines.inner, lines.side);
      }
    } else {
      next.set_lines(lines.inner, lines.inner);
    }
    lanes.push_back(next);
    current = lanes.back();
  }
  Lane origin = lane;
  if (toward_smaller_index) {
    std::reverse(lanes.begin(), lanes.end());
    origin.set_lines(others > 0 ? lines.inner : lines.center, lines.side);
    lanes.push_back(origin);
  } else {
    // MetaDrive keeps the origin's left line and gives it, as its right, the last lane's left.
    if (others > 0) origin.set_lines(origin.line(kLeft), lanes.back().line(kLeft));
    lanes.insert(lanes.begin(), origin);
  }
  if (others == 0) lanes.back().set_lines(lines.center, lines.side);
  for (Lane& l : lanes) net.add_lane(from, to, std::move(l));
}

void create_adverse_road(RoadNetworkBuilder& net, std::string_view from, std::string_view to,
                         RoadLines lines) {
  const std::vector<Lane>& positive = net.lanes(from, to);
  const Lane reference = positive.back();
  const int count = static_cast<int>(positive.size());
  const double across = -(2 * count - 1) * reference.width();
  Lane symmetric = reference;
  if (!reference.is_arc()) {
    symmetric = Lane::straight(reference.frame(), reference.position(reference.length(), across),
                               reference.position(0, across), reference.width(),
                               reference.line(kLeft), reference.line(kRight));
  } else {
    const double shift = (2 * count - 1) * reference.width();
    const double radius =
        reference.bend() > 0 ? reference.radius() + shift : reference.radius() - shift;
    symmetric = Lane::arc(reference.frame(), reference.center(), radius, reference.end_phase(),
                          reference.angle(), -reference.direction(), reference.width(),
                          reference.line(kLeft), reference.line(kRight));
  }
  const auto [back_from, back_to] = negated_road_names(from, to);
  create_road_from(net, symmetric, count, back_from, back_to, true, lines);
}

Lane extend_straight(const Lane& lane, double length, LineType left, LineType right) {
  if (lane.is_arc()) throw std::invalid_argument("extend_straight: the lane must be straight");
  return Lane::straight(lane.frame(), lane.end(), lane.position(lane.length() + length, 0),
                        lane.width(), left, right);
}

BendAndStraight bend_then_straight(const Lane& previous, double straight_length, double radius,
                                   double angle, bool right, double width, LineType left_line,
                                   LineType right_line) {
  if (previous.is_arc())
    throw std::invalid_argument("bend_then_straight: the previous lane must be straight");
  const Vec2 center = previous.position(previous.length(), (right ? 1 : -1) * radius);
  const Vec2 lateral = previous.lateral_direction();
  const double start_phase = std::atan2(lateral.y, lateral.x) + (right ? std::numbers::pi : 0);
  // Turning right is turning toward +lateral: anticlockwise exactly when +lateral is the
  // heading turned anticlockwise (MetaDrive 0.2.5's world), clockwise in MetaDrive HEAD's.
  const int handedness = previous.frame() == Frame::kMetaDrive025 ? 1 : -1;
  const int direction = right ? handedness : -handedness;
  Lane bend = Lane::arc(previous.frame(), center, radius, start_phase, angle, direction, width,
                        left_line, right_line);
  const double length = 2 * radius * angle / 2;
  const Vec2 bend_end = bend.position(length, 0);
  const Vec2 v = bend_end - center;
  const double norm = std::sqrt(v.x * v.x + v.y * v.y);
  // get_vertical_vector's two normals: the tangent of the arc's own turning sense.
  const Vec2 tangent =
      direction > 0 ? Vec2{-v.y / norm, v.x / norm} : Vec2{v.y / norm, -v.x / norm};
  const Vec2 straight_end = {tangent.x * straight_length + bend_end.x,
                             tangent.y * straight_length + bend_end.y};
  Lane straight =
      Lane::straight(previous.frame(), bend_end, straight_end, width, left_line, right_line);
  return {std::move(bend), std::move(straight)};
}

WaveLanes wave_lanes(const Lane& previous, double lateral_dist, double wave_length,
                     double last_straight_length, double width, bool toward_left) {
  const double angle = std::numbers::pi - 2 * std::atan(wave_length / (2 * lateral_dist));
  const double radius = wave_length / (2 * std::sin(angle));
  auto [first, after_first] = bend_then_straight(previous, 10, radius, angle, !toward_left, width,
                                                 LineType::kNone, LineType::kNone);
  // MetaDrive moves the 10 m straight back so that it ends where the first arc does.
  const Lane tool =
      Lane::straight(after_first.frame(), after_first.position(-10, 0),
                     after_first.position(after_first.length() - 10, 0), after_first.width(),
                     after_first.line(kLeft), after_first.line(kRight));
  auto [second, straight] =
      bend_then_straight(tool, last_straight_length, radius, angle, toward_left, width,
                         LineType::kNone, LineType::kNone);
  return {std::move(first), std::move(second), std::move(straight)};
}

}  // namespace covey::drive
