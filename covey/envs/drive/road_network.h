// The road network of a MetaDrive PG map (its NodeRoadNetwork): named nodes, roads from one node
// to another each holding its lanes in index order, the graph between roads, MetaDrive's route
// search, and a uniform grid over the lanes for the per-vehicle, per-step questions "which lane
// surfaces contain this point" and "which lane is nearest".
//
// Ids are dense int32 indices, fixed at construction and in MetaDrive's graph order: roads grouped
// by start node in the order its graph dict first saw that node as a start and, within a start
// node, in the order they were added; lanes road by road in index order; nodes in the order they
// first appear along the roads (start, then end). So iterating lanes visits them as MetaDrive does.
//
// A RoadNetwork is immutable and its queries are const, so one network can serve many envs on many
// threads; the spatial queries allocate nothing (shortest_route, called once per spawned vehicle,
// does). Queries that return several lanes write into a caller's buffer and return the count; a
// buffer too small for the answer is a programming error (std::length_error):
// max_lanes_per_cell() ids always suffice for lanes_at(), lane_count() ids for lanes_near().
//
// Line geometry for "does a vehicle touch this line" tests: MetaDrive builds, for every lane, its
// left line always and its right line only on the road's last lane (the next lane's left line
// covers the shared one), as boxes kLineHalfWidth either side of segments between samples of the
// line's offset curve (lateral +-width/2): consecutive samples every kLineSegmentLength m for
// continuous and side lines, dashes between samples 2i and 2i+1 of a 2 m sampling for broken
// lines; none for kNone. A lane 0's left line is yellow (the centre line), every other white.
// Lanes with a built side line also get a sidewalk polygon (Lane::sidewalk_polygon).
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "covey/envs/drive/lane.h"

namespace covey::drive {

using NodeId = int32_t;
using RoadId = int32_t;
using LaneId = int32_t;
inline constexpr int32_t kNoId = -1;

struct Road {
  NodeId from = kNoId;
  NodeId to = kNoId;
  LaneId first_lane = 0;  // its lanes are first_lane .. first_lane + lane_count - 1
  int32_t lane_count = 0;
  RoadId reverse = kNoId;  // the road MetaDrive's -road names, when the map has it
  bool negative = false;   // MetaDrive's Road.is_negative_road(): its end node's name has a '-'
};

struct LineSegment {
  Vec2 a, b;  // the segment's ends on the line; the box is kLineHalfWidth either side
  LaneId lane = kNoId;
  Side side = kLeft;
  LineType type = LineType::kNone;  // never kNone here
  bool yellow = false;
};

// The nearest lane as MetaDrive's get_closest_lane_index picks it: least Lane::distance.
struct NearestLane {
  LaneId lane = kNoId;
  LaneCoordinates coordinates;
  double distance = 0;
};

// MetaDrive's Road.__neg__ on names: (a, b) -> ("-b", "-a"); a negative road loses its '-'s.
std::pair<std::string, std::string> negated_road_names(std::string_view from, std::string_view to);

// Collects lanes road by road as the block construction adds them (MetaDrive's add_lane), and
// lets it reach back to a road's lanes to read or adjust them.
class RoadNetworkBuilder {
 public:
  void add_lane(std::string_view from, std::string_view to, Lane lane);
  // The lanes of road (from, to) so far; throws std::out_of_range when there is no such road.
  std::vector<Lane>& lanes(std::string_view from, std::string_view to);
  bool has_road(std::string_view from, std::string_view to) const;

 private:
  friend class RoadNetwork;
  struct RoadEntry {
    std::string to;
    std::vector<Lane> lanes;
  };
  struct StartEntry {
    std::string from;
    std::vector<RoadEntry> roads;
  };
  std::vector<StartEntry> starts_;
};

class RoadNetwork {
 public:
  // cell_size: the spatial grid's cell edge in metres (> 0).
  RoadNetwork(const RoadNetworkBuilder& builder, double cell_size);

  // --- nodes, roads, lanes ---
  int32_t node_count() const { return static_cast<int32_t>(node_names_.size()); }
  const std::string& node_name(NodeId node) const { return node_names_.at(node); }
  NodeId find_node(std::string_view name) const;  // kNoId when absent
  int32_t road_count() const { return static_cast<int32_t>(roads_.size()); }
  const Road& road(RoadId road) const { return roads_[road]; }
  RoadId find_road(NodeId from, NodeId to) const;  // kNoId when absent
  RoadId find_road(std::string_view from, std::string_view to) const;
  std::string road_name(RoadId road) const;  // "(from, to)", for messages
  int32_t lane_count() const { return static_cast<int32_t>(lanes_.size()); }
  const Lane& lane(LaneId lane) const { return lanes_[lane]; }
  std::span<const Lane> lanes() const { return lanes_; }
  std::span<const Lane> lanes_of(RoadId road) const {
    return {lanes_.data() + roads_[road].first_lane, static_cast<size_t>(roads_[road].lane_count)};
  }
  LaneId lane_id(RoadId road, int32_t index) const { return roads_[road].first_lane + index; }
  RoadId road_of(LaneId lane) const { return lane_road_[lane]; }
  int32_t index_in_road(LaneId lane) const { return lane - roads_[lane_road_[lane]].first_lane; }

  // --- graph ---
  // Roads starting at node, in graph order; successors of a road are roads_from(road.to).
  std::span<const RoadId> roads_from(NodeId node) const {
    return {out_roads_.data() + out_start_[node],
            static_cast<size_t>(out_start_[node + 1] - out_start_[node])};
  }
  std::span<const RoadId> successors(RoadId road) const { return roads_from(roads_[road].to); }
  bool is_negative(RoadId road) const { return roads_[road].negative; }
  // MetaDrive's shortest_path(start, goal): the node sequence of a path with the fewest roads
  // (breadth-first over simple paths), start and goal included; false and empty when there is
  // none or start == goal. MetaDrive expands a node's successors in Python set order, so between
  // equally short paths its pick varies with string hashing; here the earliest roads in graph
  // order win. (On the MARL maps every spawn-to-destination route is the only shortest one.)
  bool shortest_route(NodeId start, NodeId goal, std::vector<NodeId>& route) const;

  // --- spatial queries ---
  double cell_size() const { return cell_size_; }
  int32_t max_lanes_per_cell() const { return max_per_cell_; }
  // Lanes whose surface (Lane::surface_contains, margin kSurfaceMargin) holds p, in lane id
  // order. MetaDrive's on_lane is "this is not empty".
  int32_t lanes_at(Vec2 p, std::span<LaneId> out) const;
  // Lanes whose extent_box comes within radius of p, in lane id order: every lane whose surface,
  // line boxes or sidewalk a shape within radius of p can touch (the candidates for contact tests).
  int32_t lanes_near(Vec2 p, double radius, std::span<LaneId> out) const;
  // A lane's surface box grown by kSurfaceMargin, joined with its line boxes and its sidewalk.
  const Box& extent_box(LaneId lane) const { return extents_[lane]; }
  // MetaDrive's closest lane over all lanes: least Lane::distance, ties broken as its sort does
  // (by the distance of the road's lane 0, then graph order, then lane index).
  NearestLane nearest_lane(Vec2 p) const;

  // --- lines and sidewalks ---
  std::span<const LineSegment> line_segments(LaneId lane) const {
    return {segments_.data() + segment_start_[lane],
            static_cast<size_t>(segment_start_[lane + 1] - segment_start_[lane])};
  }
  std::span<const LineSegment> line_segments() const { return segments_; }
  std::span<const Vec2> sidewalk(LaneId lane) const {
    return {sidewalk_points_.data() + sidewalk_start_[lane],
            static_cast<size_t>(sidewalk_start_[lane + 1] - sidewalk_start_[lane])};
  }

 private:
  struct Cell {
    int64_t ix, iy;
  };
  struct CellRange {
    Cell lo, hi;  // inclusive, inside the grid
  };
  Cell cell_of(Vec2 p) const;
  bool in_grid(int64_t ix, int64_t iy) const { return ix >= 0 && iy >= 0 && ix < nx_ && iy < ny_; }
  std::span<const LaneId> cell_lanes(int64_t ix, int64_t iy) const {
    const int64_t c = iy * nx_ + ix;
    return {cell_items_.data() + cell_start_[c],
            static_cast<size_t>(cell_start_[c + 1] - cell_start_[c])};
  }
  void build_grid();
  void build_lines();

  std::vector<std::string> node_names_;
  std::vector<Road> roads_;
  std::vector<Lane> lanes_;
  std::vector<RoadId> lane_road_;
  std::vector<int32_t> out_start_;
  std::vector<RoadId> out_roads_;
  std::vector<Box> extents_;  // [lanes]
  // grid: cells row by row, each listing the lanes whose extent box meets it
  double cell_size_ = 0;
  Vec2 origin_;
  int64_t nx_ = 0, ny_ = 0;
  std::vector<int32_t> cell_start_;
  std::vector<LaneId> cell_items_;
  std::vector<CellRange> lane_cells_;  // [lanes]: the cells each lane is listed in
  int32_t max_per_cell_ = 0;
  // lines and sidewalks, lane by lane
  std::vector<int32_t> segment_start_;
  std::vector<LineSegment> segments_;
  std::vector<int32_t> sidewalk_start_;
  std::vector<Vec2> sidewalk_points_;
};

}  // namespace covey::drive
