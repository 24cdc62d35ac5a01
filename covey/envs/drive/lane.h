// One lane of MetaDrive's procedurally generated (PG) maps: a straight segment or a circular arc
// with a width and a line type on each side, in MetaDrive's own lane frame (its StraightLane and
// CircularLane, metadriverse/metadrive at 85e5dad), for the drive env family's road network.
//
// Lane frame (both kinds): a point is (s, lateral). s runs along the centre line from 0 at start()
// to length() at end(); lateral is the signed offset across it, positive toward the RIGHT of the
// direction of travel, which is also the side of higher lane indices on a road (lane 0 is next to
// the centre line) and the side of line_types[1]. line(kLeft) = line_types[0] lies at lateral
// -width/2, line(kRight) = line_types[1] at +width/2. position(s, lateral) maps lane coordinates to
// the world; local_coordinates(p) inverts it with MetaDrive's own rules, which for an arc compare
// the point's polar angle to the start and the end phase and measure s from the nearer one, so s
// may be negative or beyond length() and jumps where the point is opposite the arc's middle.
//
// World frame. MetaDrive HEAD builds every map right-handed (x forward, y to the left); MetaDrive
// 0.2.5 (the version CoPO used, and the one the reference lane data was read from) builds the same
// maps mirrored, y to the right. A Frame says which world a lane lives in: lateral and s mean the
// same in both, while headings, phases and an arc's direction() change sign. Frame::kMetaDriveHead
// turns "right" into a clockwise rotation of the heading, Frame::kMetaDrive025 into an
// anticlockwise one (x, y read as usual).
//
// Headings are radians, anticlockwise from +x (atan2). An arc keeps MetaDrive's description:
// centre, radius, start phase (polar angle of start() about the centre, wrapped to (-pi, pi]),
// end phase = start phase + direction() * angle (not wrapped), direction() = the sign of the
// phase's change along s. bend() is frame-free: +1 when the arc turns right (toward +lateral,
// which MetaDrive HEAD calls clockwise), -1 when it turns left.
//
// The surface (what MetaDrive's lane localisation ray hits) is not the band |lateral| <= width/2,
// 0 <= s <= length: MetaDrive samples a polygon along both edges every metre up to the first whole
// metre at or past the end (np.arange(0, length + 1, 1)), an arc's polygon also reaches 1 m beyond
// each end along the end tangents (POLYGON_SAMPLE_RATE), and the physics body made from it is the
// CONVEX HULL of those points (BulletConvexHullShape), so an arc's surface also covers the area
// between its inner edge and the chord. surface_contains() tests that hull, grown by a margin
// (Bullet's default 0.04 m collision margin around convex hulls); on_lane() tests the plain band.
// A straight lane of whole-metre length ends its polygon at the length exactly; where MetaDrive's
// own length lands an ulp above a whole number its polygon reaches one metre further (measure-zero
// and harmless: such ends meet other lanes or the map's end).
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "covey/envs/drive/geometry.h"

namespace covey::drive {


struct Box {
  Vec2 min, max;
};

enum class Frame : uint8_t { kMetaDriveHead, kMetaDrive025 };

// PGLineType: kSide is the road edge (a sidewalk lies beyond it); kContinuous and kSide may not be
// crossed; kNone draws nothing (junction interiors).
enum class LineType : uint8_t { kNone, kBroken, kContinuous, kSide };
// The reference data's spelling: "none", "broken", "continuous", "side".
const char* line_type_name(LineType type);

enum Side : int { kLeft = 0, kRight = 1 };

// MetaDrive's constants for lane surfaces, lines and sidewalks (PGLane, PGDrivableAreaProperty).
inline constexpr double kPolygonSampleRate = 1.0;   // surface polygon spacing and end overhang
inline constexpr double kSurfaceMargin = 0.04;      // Bullet's convex-hull collision margin
inline constexpr double kLineSegmentLength = 4.0;   // continuous lines: boxes between samples
inline constexpr double kBrokenLineSampling = 2.0;  // broken lines: 2 m dash, 2 m gap
inline constexpr double kLineHalfWidth = 0.0375;  // each line box: LANE_LINE_WIDTH / 4 either side
inline constexpr double kSidewalkGap = 0.2;       // from the side line to the sidewalk
inline constexpr double kSidewalkWidth = 2.0;
inline constexpr double kSidewalkSampleLength = 3.0;

struct LaneCoordinates {
  double s = 0;
  double lateral = 0;
};

// A value as an error message shows it: 0.5, 60, 1e-05, nan.
std::string message_number(double v);

// MetaDrive's wrap_to_pi, to the last bit: x mod 2*pi (Python's float modulo), then minus 2*pi
// above pi, so the result is in (-pi, pi].
double wrap_to_pi(double x);

class Lane {
 public:
  // A straight lane from start to end (a zero length is an error).
  static Lane straight(Frame frame, Vec2 start, Vec2 end, double width, LineType left,
                       LineType right);
  // An arc about center; direction is MetaDrive's CircularLane.direction in this frame (+1: the
  // phase grows along s), angle > 0 its sweep in radians.
  static Lane arc(Frame frame, Vec2 center, double radius, double start_phase, double angle,
                  int direction, double width, LineType left, LineType right);

  bool is_arc() const { return arc_; }
  Frame frame() const { return frame_; }
  Vec2 start() const { return start_; }
  Vec2 end() const { return end_; }
  double length() const { return length_; }
  double width() const { return width_; }
  LineType line(Side side) const { return lines_[side]; }
  double line_lateral(Side side) const { return side == kLeft ? -width_ / 2 : width_ / 2; }
  // Straight lanes only: the unit vector toward +lateral (MetaDrive's direction_lateral).
  Vec2 lateral_direction() const { return lateral_vec_; }
  // Arcs only (zero for straight lanes).
  Vec2 center() const { return center_; }
  double radius() const { return radius_; }
  double start_phase() const { return start_phase_; }
  double end_phase() const { return end_phase_; }
  double angle() const { return angle_; }
  int direction() const { return direction_; }
  int bend() const { return arc_ ? direction_ * handedness_ : 0; }

  Vec2 position(double s, double lateral) const;
  double heading_theta_at(double s) const;
  Vec2 heading_at(double s) const;  // the unit vector of heading_theta_at(s)
  LaneCoordinates local_coordinates(Vec2 p) const;
  // MetaDrive's AbstractLane.distance: |lateral| plus how far s lies outside [0, length]. Never
  // below the Euclidean distance from p to the centre line, which the spatial index relies on.
  double distance(Vec2 p) const;
  double distance(LaneCoordinates c) const;
  // The plain band: 0 <= s <= length and |lateral| <= width/2.
  bool on_lane(LaneCoordinates c) const;
  // MetaDrive's lane surface (see the header comment): inside the hull or within margin of it.
  bool surface_contains(Vec2 p, double margin = kSurfaceMargin) const;
  std::span<const Vec2> surface_hull() const { return hull_; }  // anticlockwise, no repeats
  Box surface_box() const { return surface_box_; }              // of the hull, without margin

  // MetaDrive's lane.polygon, point for point (straight: right edge forward, left edge back).
  void surface_polygon(std::vector<Vec2>& out) const;
  // MetaDrive's get_polyline(interval, lateral): samples at s = 0, interval, ... below length,
  // then at length.
  void polyline(double interval, double lateral, std::vector<Vec2>& out) const;
  // The sidewalk MetaDrive lays beside a side line (always on the +lateral side, from
  // width/2 + 0.2 to width/2 + 2.2, sampled every 3 m, s clamped to length + 0.1): false, and
  // nothing written, for an arc too tight for it (radius below its outer lateral).
  bool sidewalk_polygon(std::vector<Vec2>& out) const;

  // For building maps, as MetaDrive's block code does to its lane objects: set the line types;
  // copy a straight lane moved `lateral` across (keeping its direction and length as a Python
  // copy does); copy an arc with another radius (its phases kept, length and ends recomputed).
  void set_lines(LineType left, LineType right) {
    lines_[kLeft] = left;
    lines_[kRight] = right;
  }
  Lane shifted(double lateral) const;
  Lane with_radius(double radius) const;

 private:
  // An edge of the hull: outward unit normal n; n.p - offset is p's signed distance to its line.
  struct HullEdge {
    double nx, ny, offset;
  };
  Lane() = default;
  void build_surface();

  bool arc_ = false;
  Frame frame_ = Frame::kMetaDriveHead;
  int handedness_ = -1;  // +1: +lateral is the heading turned anticlockwise (0.2.5); -1: clockwise
  Vec2 start_, end_;
  double length_ = 0;
  double width_ = 0;
  LineType lines_[2] = {LineType::kNone, LineType::kNone};
  // straight
  Vec2 direction_vec_, lateral_vec_;
  double heading_ = 0;
  // arc
  Vec2 center_;
  double radius_ = 0, start_phase_ = 0, end_phase_ = 0, angle_ = 0;
  int direction_ = 0;
  // surface
  std::vector<Vec2> hull_;
  std::vector<HullEdge> edges_;
  Box surface_box_;
};

}  // namespace covey::drive
