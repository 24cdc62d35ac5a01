#include "covey/envs/drive/road_network.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <sstream>
#include <string>
#include <utility>

#include "covey/core/error.h"

namespace covey::drive {
namespace {

// Far enough outside any map that a cell index never overflows, near enough for int64.
constexpr double kMaxCellIndex = 1e12;

int64_t cell_index(double offset, double cell) {
  return static_cast<int64_t>(std::floor(std::clamp(offset / cell, -kMaxCellIndex, kMaxCellIndex)));
}

double box_distance(const Box& box, Vec2 p) {
  const double dx = std::max({box.min.x - p.x, 0.0, p.x - box.max.x});
  const double dy = std::max({box.min.y - p.y, 0.0, p.y - box.max.y});
  return std::hypot(dx, dy);
}

void push_checked(std::span<LaneId> out, int32_t& count, LaneId lane, const char* query) {
  if (static_cast<size_t>(count) == out.size()) {
    throw std::length_error(std::string("RoadNetwork::") + query + ": the buffer of " +
                            std::to_string(out.size()) + " lane ids is too small");
  }
  out[count++] = lane;
}

}  // namespace

std::pair<std::string, std::string> negated_road_names(std::string_view from, std::string_view to) {
  const size_t dash = to.find('-');
  if (dash == std::string_view::npos) {
    // Appended piecewise: "-" + std::string trips GCC 12's -Wrestrict false positive.
    std::string a(1, '-'), b(1, '-');
    a.append(to);
    b.append(from);
    return {a, b};
  }
  return {std::string(to.substr(dash + 1)),
          std::string(from.substr(std::min(dash + 1, from.size())))};
}

void RoadNetworkBuilder::add_lane(std::string_view from, std::string_view to, Lane lane) {
  auto start = std::find_if(starts_.begin(), starts_.end(),
                            [&](const StartEntry& e) { return e.from == from; });
  if (start == starts_.end())
    start = starts_.insert(starts_.end(), StartEntry{std::string(from), {}});
  auto road = std::find_if(start->roads.begin(), start->roads.end(),
                           [&](const RoadEntry& e) { return e.to == to; });
  if (road == start->roads.end())
    road = start->roads.insert(start->roads.end(), RoadEntry{std::string(to), {}});
  road->lanes.push_back(std::move(lane));
}

std::vector<Lane>& RoadNetworkBuilder::lanes(std::string_view from, std::string_view to) {
  for (StartEntry& s : starts_) {
    if (s.from != from) continue;
    for (RoadEntry& r : s.roads) {
      if (r.to == to) return r.lanes;
    }
  }
  throw std::out_of_range("RoadNetworkBuilder: no road (" + std::string(from) + ", " +
                          std::string(to) + ")");
}

bool RoadNetworkBuilder::has_road(std::string_view from, std::string_view to) const {
  for (const StartEntry& s : starts_) {
    if (s.from != from) continue;
    for (const RoadEntry& r : s.roads) {
      if (r.to == to) return true;
    }
  }
  return false;
}

RoadNetwork::RoadNetwork(const RoadNetworkBuilder& builder, double cell_size)
    : cell_size_(cell_size) {
  if (!(cell_size > 0) || !std::isfinite(cell_size)) {
    throw InputError("drive road network: cell_size=" + message_number(cell_size) +
                     " must be a positive number of metres");
  }
  const auto intern = [&](const std::string& name) {
    const NodeId found = find_node(name);
    if (found != kNoId) return found;
    node_names_.push_back(name);
    return static_cast<NodeId>(node_names_.size() - 1);
  };
  for (const auto& start : builder.starts_) {
    for (const auto& entry : start.roads) {
      if (entry.lanes.empty()) continue;
      Road r;
      r.from = intern(start.from);
      r.to = intern(entry.to);
      r.first_lane = static_cast<LaneId>(lanes_.size());
      r.lane_count = static_cast<int32_t>(entry.lanes.size());
      r.negative = entry.to.find('-') != std::string::npos;
      for (const Lane& l : entry.lanes) {
        lanes_.push_back(l);
        lane_road_.push_back(static_cast<RoadId>(roads_.size()));
      }
      roads_.push_back(r);
    }
  }
  if (lanes_.empty()) throw InputError("drive road network: the map has no lanes");
  out_start_.assign(node_names_.size() + 1, 0);
  for (const Road& r : roads_) ++out_start_[r.from + 1];
  for (size_t i = 1; i < out_start_.size(); ++i) out_start_[i] += out_start_[i - 1];
  out_roads_.resize(roads_.size());
  std::vector<int32_t> fill(out_start_.begin(), out_start_.end() - 1);
  for (RoadId id = 0; id < road_count(); ++id) out_roads_[fill[roads_[id].from]++] = id;
  for (Road& r : roads_) {
    const auto [from, to] = negated_road_names(node_names_[r.from], node_names_[r.to]);
    r.reverse = find_road(from, to);
  }
  build_lines();
  build_grid();
}

NodeId RoadNetwork::find_node(std::string_view name) const {
  for (size_t i = 0; i < node_names_.size(); ++i) {
    if (node_names_[i] == name) return static_cast<NodeId>(i);
  }
  return kNoId;
}

RoadId RoadNetwork::find_road(NodeId from, NodeId to) const {
  if (from < 0 || to < 0 || from >= node_count() || to >= node_count()) return kNoId;
  for (const RoadId r : roads_from(from)) {
    if (roads_[r].to == to) return r;
  }
  return kNoId;
}

RoadId RoadNetwork::find_road(std::string_view from, std::string_view to) const {
  return find_road(find_node(from), find_node(to));
}

std::string RoadNetwork::road_name(RoadId road) const {
  return "(" + node_names_.at(roads_.at(road).from) + ", " + node_names_.at(roads_.at(road).to) +
         ")";
}

bool RoadNetwork::shortest_route(NodeId start, NodeId goal, std::vector<NodeId>& route) const {
  route.clear();
  if (start < 0 || goal < 0 || start >= node_count() || goal >= node_count() || start == goal)
    return false;
  std::vector<NodeId> parent(node_names_.size(), kNoId);
  std::vector<NodeId> queue = {start};
  parent[start] = start;
  for (size_t head = 0; head < queue.size() && parent[goal] == kNoId; ++head) {
    for (const RoadId r : roads_from(queue[head])) {
      const NodeId next = roads_[r].to;
      if (parent[next] != kNoId) continue;
      parent[next] = queue[head];
      queue.push_back(next);
    }
  }
  if (parent[goal] == kNoId) return false;
  for (NodeId n = goal; n != start; n = parent[n]) route.push_back(n);
  route.push_back(start);
  std::reverse(route.begin(), route.end());
  return true;
}

RoadNetwork::Cell RoadNetwork::cell_of(Vec2 p) const {
  return {cell_index(p.x - origin_.x, cell_size_), cell_index(p.y - origin_.y, cell_size_)};
}

void RoadNetwork::build_grid() {
  Box all = extents_[0];
  for (const Box& b : extents_) {
    all.min = {std::min(all.min.x, b.min.x), std::min(all.min.y, b.min.y)};
    all.max = {std::max(all.max.x, b.max.x), std::max(all.max.y, b.max.y)};
  }
  origin_ = all.min;
  nx_ = cell_index(all.max.x - origin_.x, cell_size_) + 1;
  ny_ = cell_index(all.max.y - origin_.y, cell_size_) + 1;
  if (nx_ * ny_ > 50'000'000) {
    throw InputError("drive road network: cell_size=" + message_number(cell_size_) + " makes a grid of " +
                     std::to_string(nx_) + " x " + std::to_string(ny_) +
                     " cells; choose larger cells");
  }
  std::vector<int32_t> count(static_cast<size_t>(nx_ * ny_) + 1, 0);
  lane_cells_.clear();
  for (const Box& b : extents_) {
    const Cell lo = cell_of(b.min);
    const Cell hi = cell_of(b.max);
    lane_cells_.push_back({{std::max<int64_t>(lo.ix, 0), std::max<int64_t>(lo.iy, 0)},
                           {std::min(hi.ix, nx_ - 1), std::min(hi.iy, ny_ - 1)}});
  }
  for (const CellRange& range : lane_cells_) {
    const Cell lo = range.lo, hi = range.hi;
    for (int64_t iy = lo.iy; iy <= hi.iy; ++iy) {
      for (int64_t ix = lo.ix; ix <= hi.ix; ++ix) ++count[iy * nx_ + ix + 1];
    }
  }
  for (size_t i = 1; i < count.size(); ++i) {
    max_per_cell_ = std::max(max_per_cell_, count[i]);
    count[i] += count[i - 1];
  }
  cell_start_ = count;
  cell_items_.resize(static_cast<size_t>(cell_start_.back()));
  for (LaneId id = 0; id < lane_count(); ++id) {
    const Cell lo = lane_cells_[id].lo, hi = lane_cells_[id].hi;
    for (int64_t iy = lo.iy; iy <= hi.iy; ++iy) {
      for (int64_t ix = lo.ix; ix <= hi.ix; ++ix) cell_items_[count[iy * nx_ + ix]++] = id;
    }
  }
}

int32_t RoadNetwork::lanes_at(Vec2 p, std::span<LaneId> out) const {
  if (!std::isfinite(p.x) || !std::isfinite(p.y)) return 0;
  const Cell c = cell_of(p);
  if (!in_grid(c.ix, c.iy)) return 0;
  int32_t count = 0;
  for (const LaneId id : cell_lanes(c.ix, c.iy)) {
    if (lanes_[id].surface_contains(p)) push_checked(out, count, id, "lanes_at");
  }
  return count;
}

int32_t RoadNetwork::lanes_near(Vec2 p, double radius, std::span<LaneId> out) const {
  if (!std::isfinite(p.x) || !std::isfinite(p.y) || !(radius >= 0)) return 0;
  const Cell lo = cell_of({p.x - radius, p.y - radius});
  const Cell hi = cell_of({p.x + radius, p.y + radius});
  int32_t count = 0;
  for (int64_t iy = std::max<int64_t>(lo.iy, 0); iy <= std::min(hi.iy, ny_ - 1); ++iy) {
    for (int64_t ix = std::max<int64_t>(lo.ix, 0); ix <= std::min(hi.ix, nx_ - 1); ++ix) {
      for (const LaneId id : cell_lanes(ix, iy)) {
        if (std::find(out.begin(), out.begin() + count, id) != out.begin() + count) continue;
        if (box_distance(extents_[id], p) <= radius) push_checked(out, count, id, "lanes_near");
      }
    }
  }
  std::sort(out.begin(), out.begin() + count);
  return count;
}

NearestLane RoadNetwork::nearest_lane(Vec2 p) const {
  NearestLane best;
  if (!std::isfinite(p.x) || !std::isfinite(p.y)) return best;
  double best_first = 0;  // the distance of best's road's lane 0, MetaDrive's second sort key
  const auto consider = [&](LaneId id) {
    const LaneCoordinates c = lanes_[id].local_coordinates(p);
    const double d = lanes_[id].distance(c);
    if (best.lane != kNoId && d > best.distance) return;
    const RoadId road = lane_road_[id];
    const LaneId first = roads_[road].first_lane;
    const double d_first = id == first ? d : lanes_[first].distance(p);
    if (best.lane != kNoId && d == best.distance) {
      const RoadId best_road = lane_road_[best.lane];
      const bool earlier =
          d_first < best_first ||
          (d_first == best_first && (road < best_road || (road == best_road && id < best.lane)));
      if (!earlier) return;
    }
    best = {id, c, d};
    best_first = d_first;
  };
  const Cell c = cell_of(p);
  // Rings of cells at Chebyshev distance k around p's cell, starting at the first that meets the
  // grid.
  const int64_t dx = c.ix < 0 ? -c.ix : (c.ix >= nx_ ? c.ix - (nx_ - 1) : 0);
  const int64_t dy = c.iy < 0 ? -c.iy : (c.iy >= ny_ ? c.iy - (ny_ - 1) : 0);
  for (int64_t k = std::max(dx, dy);; ++k) {
    const int64_t x0 = c.ix - k, x1 = c.ix + k, y0 = c.iy - k, y1 = c.iy + k;
    const auto visit = [&](int64_t ix, int64_t iy) {
      for (const LaneId id : cell_lanes(ix, iy)) {
        // Each lane once: at the first cell of this ring it covers, unless an inner ring had it.
        const Cell lo = lane_cells_[id].lo, hi = lane_cells_[id].hi;
        const bool inner =
            k > 0 && lo.ix <= x1 - 1 && hi.ix >= x0 + 1 && lo.iy <= y1 - 1 && hi.iy >= y0 + 1;
        if (inner) continue;
        if (ix != std::max(lo.ix, x0) || iy != std::max(lo.iy, y0)) continue;
        consider(id);
      }
    };
    for (int64_t iy = std::max<int64_t>(y0, 0); iy <= std::min(y1, ny_ - 1); ++iy) {
      if (iy == y0 || iy == y1) {
        for (int64_t ix = std::max<int64_t>(x0, 0); ix <= std::min(x1, nx_ - 1); ++ix)
          visit(ix, iy);
      } else {
        if (x0 >= 0) visit(x0, iy);
        if (x1 < nx_ && x1 != x0) visit(x1, iy);
      }
    }
    if (x0 <= 0 && y0 <= 0 && x1 >= nx_ - 1 && y1 >= ny_ - 1) break;  // every lane seen
    // Every lane not seen yet lies outside this square, so its distance is at least p's distance
    // to the square's edge (Lane::distance is never below the Euclidean one).
    const double reach = std::min({p.x - (origin_.x + static_cast<double>(x0) * cell_size_),
                                   origin_.x + static_cast<double>(x1 + 1) * cell_size_ - p.x,
                                   p.y - (origin_.y + static_cast<double>(y0) * cell_size_),
                                   origin_.y + static_cast<double>(y1 + 1) * cell_size_ - p.y});
    if (best.lane != kNoId && best.distance < reach) break;
  }
  return best;
}

void RoadNetwork::build_lines() {
  segment_start_.assign(lanes_.size() + 1, 0);
  sidewalk_start_.assign(lanes_.size() + 1, 0);
  extents_.clear();
  std::vector<Vec2> points;
  const auto grow = [](Box& box, Vec2 p, double by) {
    box.min = {std::min(box.min.x, p.x - by), std::min(box.min.y, p.y - by)};
    box.max = {std::max(box.max.x, p.x + by), std::max(box.max.y, p.y + by)};
  };
  for (const Road& road : roads_) {
    for (int32_t idx = 0; idx < road.lane_count; ++idx) {
      const LaneId id = road.first_lane + idx;
      const Lane& lane = lanes_[id];
      Box extent = lane.surface_box();
      grow(extent, extent.min, kSurfaceMargin);
      grow(extent, extent.max, kSurfaceMargin);
      bool side_line = false;
      for (const Side side : {kLeft, kRight}) {
        if (side == kRight && idx != road.lane_count - 1) continue;
        const LineType type = lane.line(side);
        if (type == LineType::kNone) continue;
        side_line = side_line || type == LineType::kSide;
        const bool broken = type == LineType::kBroken;
        lane.polyline(broken ? kBrokenLineSampling : kLineSegmentLength, lane.line_lateral(side),
                      points);
        for (size_t i = 0; i + 1 < points.size(); i += broken ? 2 : 1) {
          const Vec2 a = points[i], b = points[i + 1];
          if (!(std::hypot(b.x - a.x, b.y - a.y) > 0)) continue;
          segments_.push_back({a, b, id, side, type, idx == 0 && side == kLeft});
          grow(extent, a, kLineHalfWidth);
          grow(extent, b, kLineHalfWidth);
        }
      }
      segment_start_[id + 1] = static_cast<int32_t>(segments_.size());
      if (side_line && lane.sidewalk_polygon(points)) {
        sidewalk_points_.insert(sidewalk_points_.end(), points.begin(), points.end());
        for (const Vec2 q : points) grow(extent, q, 0);
      }
      extents_.push_back(extent);
      sidewalk_start_[id + 1] = static_cast<int32_t>(sidewalk_points_.size());
    }
  }
}

}  // namespace covey::drive
