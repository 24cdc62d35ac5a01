#include "covey/envs/drive/lane.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <sstream>
#include <string>

#include "covey/core/error.h"

namespace covey::drive {

std::string message_number(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

namespace {

constexpr double kPi = std::numbers::pi;

// numpy's arange(0, stop, step) length: ceil(stop / step) values i * step.
int64_t arange_count(double stop, double step) {
  return static_cast<int64_t>(std::ceil(stop / step));
}

double cross3(Vec2 o, Vec2 a, Vec2 b) {
  return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}

// Andrew's monotone chain; anticlockwise, collinear and repeated points dropped.
std::vector<Vec2> convex_hull(std::vector<Vec2> points) {
  std::sort(points.begin(), points.end(),
            [](Vec2 a, Vec2 b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
  std::vector<Vec2> hull(2 * points.size());
  size_t k = 0;
  for (const Vec2 p : points) {
    while (k >= 2 && cross3(hull[k - 2], hull[k - 1], p) <= 0) --k;
    hull[k++] = p;
  }
  for (size_t i = points.size() - 1, lower = k + 1; i-- > 0;) {
    while (k >= lower && cross3(hull[k - 2], hull[k - 1], points[i]) <= 0) --k;
    hull[k++] = points[i];
  }
  hull.resize(k > 1 ? k - 1 : k);
  return hull;
}

double segment_distance(Vec2 p, Vec2 a, Vec2 b) {
  const Vec2 ab = b - a, ap = p - a;
  const double len2 = ab.x * ab.x + ab.y * ab.y;
  const double t = len2 > 0 ? std::clamp((ap.x * ab.x + ap.y * ab.y) / len2, 0.0, 1.0) : 0.0;
  const Vec2 d = ap - t * ab;
  return std::hypot(d.x, d.y);
}

void check_width(double width) {
  if (!(width > 0) || !std::isfinite(width)) {
    throw InputError("drive lane: width=" + message_number(width) + " must be a positive number");
  }
}

}  // namespace

const char* line_type_name(LineType type) {
  switch (type) {
    case LineType::kNone:
      return "none";
    case LineType::kBroken:
      return "broken";
    case LineType::kContinuous:
      return "continuous";
    case LineType::kSide:
      return "side";
  }
  return "?";
}

double wrap_to_pi(double x) {
  // Python's float %: fmod, moved into the divisor's sign.
  const double two_pi = 2 * kPi;
  double r = std::fmod(x, two_pi);
  if (r != 0) {
    if (r < 0) r += two_pi;
  } else {
    r = 0.0;
  }
  if (r > kPi) r -= two_pi;
  return r;
}

Lane Lane::straight(Frame frame, Vec2 start, Vec2 end, double width, LineType left,
                    LineType right) {
  check_width(width);
  Lane lane;
  lane.frame_ = frame;
  lane.handedness_ = frame == Frame::kMetaDrive025 ? 1 : -1;
  lane.start_ = start;
  lane.end_ = end;
  lane.width_ = width;
  lane.lines_[kLeft] = left;
  lane.lines_[kRight] = right;
  const double dx = end.x - start.x, dy = end.y - start.y;
  lane.length_ = std::sqrt(dx * dx + dy * dy);
  if (!(lane.length_ > 0) || !std::isfinite(lane.length_)) {
    throw InputError("drive lane: a straight lane from (" + message_number(start.x) + ", " +
                     message_number(start.y) + ") to (" + message_number(end.x) + ", " + message_number(end.y) +
                     ") has no length");
  }
  lane.heading_ = std::atan2(dy, dx);
  lane.direction_vec_ = {dx / lane.length_, dy / lane.length_};
  const double h = lane.handedness_;
  lane.lateral_vec_ = {-h * lane.direction_vec_.y, h * lane.direction_vec_.x};
  lane.build_surface();
  return lane;
}

Lane Lane::arc(Frame frame, Vec2 center, double radius, double start_phase, double angle,
               int direction, double width, LineType left, LineType right) {
  check_width(width);
  if (!(radius > 0) || !std::isfinite(radius)) {
    throw InputError("drive lane: arc radius=" + message_number(radius) + " must be a positive number");
  }
  if (!(angle > 0) || !std::isfinite(angle)) {
    throw InputError("drive lane: arc angle=" + message_number(angle) +
                     " must be a positive number of radians");
  }
  if (direction != 1 && direction != -1) {
    throw InputError("drive lane: arc direction=" + std::to_string(direction) +
                     " must be +1 or -1");
  }
  Lane lane;
  lane.arc_ = true;
  lane.frame_ = frame;
  lane.handedness_ = frame == Frame::kMetaDrive025 ? 1 : -1;
  lane.center_ = center;
  lane.radius_ = radius;
  lane.start_phase_ = wrap_to_pi(start_phase);
  lane.angle_ = angle;
  lane.direction_ = direction;
  lane.end_phase_ = lane.start_phase_ + (direction < 0 ? -angle : angle);
  lane.width_ = width;
  lane.lines_[kLeft] = left;
  lane.lines_[kRight] = right;
  lane.length_ = std::fabs(radius * (lane.end_phase_ - lane.start_phase_));
  lane.start_ = lane.position(0, 0);
  lane.end_ = lane.position(lane.length_, 0);
  lane.build_surface();
  return lane;
}

Lane Lane::shifted(double lateral) const {
  if (arc_)
    throw std::logic_error("Lane::shifted: only straight lanes shift; an arc changes radius");
  Lane copy = *this;
  copy.start_ = position(0, lateral);
  copy.end_ = position(length_, lateral);
  copy.build_surface();
  return copy;
}

Lane Lane::with_radius(double radius) const {
  if (!arc_) throw std::logic_error("Lane::with_radius: only arcs have a radius");
  if (!(radius > 0) || !std::isfinite(radius)) {
    throw InputError("drive lane: arc radius=" + message_number(radius) + " must be a positive number");
  }
  Lane copy = *this;
  copy.radius_ = radius;
  copy.length_ = std::fabs(radius * (end_phase_ - start_phase_));
  copy.start_ = copy.position(0, 0);
  copy.end_ = copy.position(copy.length_, 0);
  copy.build_surface();
  return copy;
}

Vec2 Lane::position(double s, double lateral) const {
  if (!arc_) {
    return {start_.x + s * direction_vec_.x + lateral * lateral_vec_.x,
            start_.y + s * direction_vec_.y + lateral * lateral_vec_.y};
  }
  const double phi = direction_ * s / radius_ + start_phase_;
  const double r = radius_ + lateral * (-handedness_ * direction_);
  return {center_.x + std::cos(phi) * r, center_.y + std::sin(phi) * r};
}

double Lane::heading_theta_at(double s) const {
  if (!arc_) return heading_;
  const double phi = direction_ * s / radius_ + start_phase_;
  return phi + kPi / 2 * direction_;
}

Vec2 Lane::heading_at(double s) const {
  if (!arc_) return direction_vec_;
  const double theta = heading_theta_at(s);
  return {std::cos(theta), std::sin(theta)};
}

LaneCoordinates Lane::local_coordinates(Vec2 p) const {
  if (!arc_) {
    const double dx = p.x - start_.x, dy = p.y - start_.y;
    return {dx * direction_vec_.x + dy * direction_vec_.y,
            dx * lateral_vec_.x + dy * lateral_vec_.y};
  }
  const double dx = p.x - center_.x, dy = p.y - center_.y;
  const double phase = wrap_to_pi(std::atan2(dy, dx));
  const double start = wrap_to_pi(start_phase_), end = wrap_to_pi(end_phase_);
  const double to_start = std::fabs(wrap_to_pi(phase - start));
  const double to_end = std::fabs(wrap_to_pi(phase - end));
  double s;
  // Measured from whichever end phase is nearer, as CircularLane.local_coordinates does.
  if (to_start > to_end) {
    const double diff = direction_ < 0 ? end_phase_ - phase : phase - end_phase_;
    s = wrap_to_pi(diff) * radius_ + length_;
  } else {
    const double diff = direction_ < 0 ? start_phase_ - phase : phase - start_phase_;
    s = wrap_to_pi(diff) * radius_;
  }
  const double to_center = std::sqrt(dx * dx + dy * dy);
  return {s, (-handedness_ * direction_) * (to_center - radius_)};
}

double Lane::distance(LaneCoordinates c) const {
  const double beyond = c.s - length_;
  const double before = 0 - c.s;
  return std::fabs(c.lateral) + (beyond > 0 ? beyond : 0) + (before > 0 ? before : 0);
}

double Lane::distance(Vec2 p) const { return distance(local_coordinates(p)); }

bool Lane::on_lane(LaneCoordinates c) const {
  return c.s >= 0 && c.s <= length_ && std::fabs(c.lateral) <= width_ / 2;
}

bool Lane::surface_contains(Vec2 p, double margin) const {
  if (p.x < surface_box_.min.x - margin || p.x > surface_box_.max.x + margin ||
      p.y < surface_box_.min.y - margin || p.y > surface_box_.max.y + margin) {
    return false;
  }
  bool outside = false;
  for (const HullEdge& e : edges_) {
    const double d = e.nx * p.x + e.ny * p.y - e.offset;
    if (d > margin) return false;
    if (d > 0) outside = true;
  }
  if (!outside) return true;
  // Outside the hull but within margin of every edge line: the nearest boundary point lies on an
  // edge the point is outside of.
  const size_t n = hull_.size();
  for (size_t i = 0; i < n; ++i) {
    const HullEdge& e = edges_[i];
    if (e.nx * p.x + e.ny * p.y - e.offset > 0 &&
        segment_distance(p, hull_[i], hull_[(i + 1) % n]) <= margin) {
      return true;
    }
  }
  return false;
}

void Lane::surface_polygon(std::vector<Vec2>& out) const {
  out.clear();
  const int64_t n = arange_count(length_ + kPolygonSampleRate, kPolygonSampleRate);
  const double half = width_ / 2;
  if (!arc_) {
    for (int64_t i = 0; i < n; ++i)
      out.push_back(position(static_cast<double>(i) * kPolygonSampleRate, +half));
    for (int64_t i = n; i-- > 0;)
      out.push_back(position(static_cast<double>(i) * kPolygonSampleRate, -half));
    return;
  }
  const Vec2 start_dir = heading_at(0);
  const Vec2 end_dir = heading_at(length_);
  const auto back = [&](Vec2 p) {
    return Vec2{p.x - start_dir.x * kPolygonSampleRate, p.y - start_dir.y * kPolygonSampleRate};
  };
  const auto ahead = [&](Vec2 p) {
    return Vec2{p.x + end_dir.x * kPolygonSampleRate, p.y + end_dir.y * kPolygonSampleRate};
  };
  // The right edge forward, then the left edge back; each end gets its point pushed 1 m out along
  // the lane's tangent there (the end tangent is taken at length, the last sample may lie past it).
  for (int64_t t = 0; t < n; ++t) {
    const Vec2 p = position(static_cast<double>(t) * kPolygonSampleRate, +half);
    if (t == 0) {
      out.push_back(back(p));
      out.push_back(p);
    } else if (t == n - 1) {
      out.push_back(p);
      out.push_back(ahead(p));
    } else {
      out.push_back(p);
    }
  }
  for (int64_t t = 0; t < n; ++t) {
    const Vec2 p = position(static_cast<double>(n - 1 - t) * kPolygonSampleRate, -half);
    if (t == 0) {
      out.push_back(ahead(p));
      out.push_back(p);
    } else if (t == n - 1) {
      out.push_back(p);
      out.push_back(back(p));
    } else {
      out.push_back(p);
    }
  }
}

void Lane::polyline(double interval, double lateral, std::vector<Vec2>& out) const {
  if (!(interval > 0)) throw std::invalid_argument("Lane::polyline: interval must be positive");
  out.clear();
  const int64_t n = arange_count(length_, interval);
  for (int64_t i = 0; i < n; ++i)
    out.push_back(position(static_cast<double>(i) * interval, lateral));
  out.push_back(position(length_, lateral));
}

bool Lane::sidewalk_polygon(std::vector<Vec2>& out) const {
  out.clear();
  const double inner = width_ / 2 + kSidewalkGap;
  const double outer = inner + kSidewalkWidth;
  if (arc_ && outer > radius_) return false;
  const int64_t n = arange_count(length_ + kSidewalkSampleLength, kSidewalkSampleLength);
  for (int64_t i = 0; i < n; ++i) {
    out.push_back(
        position(std::min(length_ + 0.1, static_cast<double>(i) * kSidewalkSampleLength), inner));
  }
  for (int64_t i = n; i-- > 0;) {
    out.push_back(
        position(std::min(length_ + 0.1, static_cast<double>(i) * kSidewalkSampleLength), outer));
  }
  return true;
}

void Lane::build_surface() {
  std::vector<Vec2> polygon;
  surface_polygon(polygon);
  hull_ = convex_hull(polygon);
  edges_.clear();
  const size_t n = hull_.size();
  surface_box_ = {hull_[0], hull_[0]};
  for (size_t i = 0; i < n; ++i) {
    const Vec2 a = hull_[i], b = hull_[(i + 1) % n];
    const double len = std::hypot(b.x - a.x, b.y - a.y);
    const double nx = (b.y - a.y) / len, ny = -(b.x - a.x) / len;
    edges_.push_back({nx, ny, nx * a.x + ny * a.y});
    surface_box_.min = {std::min(surface_box_.min.x, a.x), std::min(surface_box_.min.y, a.y)};
    surface_box_.max = {std::max(surface_box_.max.x, a.x), std::max(surface_box_.max.y, a.y)};
  }
}

}  // namespace covey::drive
