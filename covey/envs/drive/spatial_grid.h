// Uniform grids over a map's bounding box: the drive family's neighbour queries.
//
// GridLayout: the box [lo, lo + (nx, ny) * cell] cut into square cells. cell_x()/cell_y() map a
// coordinate to its column/row and clamp anything outside (NaN too) into the border cells; items
// and queries clamp alike, so results stay exact for positions off the map.
//
// VehicleGrid: moving rectangles (vehicle footprints) binned by centre. rebuild() takes one
// step's rectangles in O(count) with no allocation after construction: each cell heads a singly
// linked list, and a rebuild clears only the cells the previous one filled. for_each_within(p, r)
// visits each binned rectangle whose centre c has norm2(c - p) <= r * r (the expression a
// brute-force scan evaluates) exactly once, in cell order.
//
// StaticBoxGrid: boxes that never move (lane-line boxes, sidewalk boxes), each with a tag word of
// bit flags whose meaning is the caller's; queries take a mask and ignore boxes with no tag bit in
// it. Built once (it allocates then) in a cell-sorted layout: a box is listed in every cell that
// its bounds, padded by kBoxPad, overlap. The pad makes rounding at cell borders harmless to the
// ray walk, and the padded bounds are what the bounds query compares.
//
// Queries are const and keep no scratch state, so one grid serves many threads at once.
#pragma once

#include <algorithm>
#include <cstdint>
#include <span>
#include <vector>

#include "covey/envs/drive/geometry.h"

namespace covey::drive {

struct GridLayout {
  Vec2 lo;
  double cell = 1.0;
  double inv_cell = 1.0;
  int nx = 1;
  int ny = 1;

  // Cells of side cell_size covering bounds; throws std::invalid_argument on a non-finite or
  // inverted box, a cell size <= 0, or more than 2^24 cells.
  static GridLayout covering(const Aabb& bounds, double cell_size);
  int cell_x(double x) const { return clamp_cell((x - lo.x) * inv_cell, nx); }
  int cell_y(double y) const { return clamp_cell((y - lo.y) * inv_cell, ny); }
  int index(int ix, int iy) const { return iy * nx + ix; }
  int cells() const { return nx * ny; }
  Aabb box() const { return {lo, {lo.x + nx * cell, lo.y + ny * cell}}; }

 private:
  // Monotone in f, which the duplicate-free bounds query relies on.
  static int clamp_cell(double f, int n) {
    if (!(f >= 0.0)) return 0;
    if (f >= n) return n - 1;
    return static_cast<int>(f);
  }
};

class VehicleGrid {
 public:
  // Throws std::invalid_argument as GridLayout::covering does, or on capacity < 0.
  VehicleGrid(const Aabb& map_bounds, double cell_size, int capacity);

  int capacity() const { return static_cast<int>(next_.size()); }
  const GridLayout& layout() const { return layout_; }
  // Bins rects[i] for each i with present empty or present[i] != 0. Throws std::invalid_argument
  // when rects outnumber the capacity or present is neither empty nor as long as rects.
  void rebuild(std::span<const OrientedRect> rects, std::span<const uint8_t> present = {});
  // The indices binned by the last rebuild, ascending.
  std::span<const int32_t> binned() const {
    return {binned_.data(), static_cast<size_t>(binned_count_)};
  }
  // The largest bounding radius among them, 0 when there are none.
  double max_bounding_radius() const { return max_radius_; }

  // f(int32_t index) for each binned rectangle whose centre lies within r of p.
  template <class F>
  void for_each_within(Vec2 p, double r, F&& f) const;
  // The same indices into out[0, capacity); returns how many there are, which may be more.
  int query_within(Vec2 p, double r, int32_t* out, int capacity) const;

 private:
  GridLayout layout_;
  std::vector<int32_t> head_;    // per cell: first index, -1 when empty
  std::vector<int32_t> next_;    // per index: the next index in its cell
  std::vector<int32_t> cell_;    // per index: its cell, to clear it at the next rebuild
  std::vector<Vec2> centre_;     // per index
  std::vector<int32_t> binned_;  // the first binned_count_ entries are in use
  int binned_count_ = 0;
  double max_radius_ = 0.0;
};

class StaticBoxGrid {
 public:
  static constexpr double kBoxPad = 1e-6;

  // boxes[i] carries tags[i]. Throws std::invalid_argument on unequal lengths, a cell size <= 0 or
  // a non-finite box.
  StaticBoxGrid(std::vector<OrientedRect> boxes, std::vector<uint32_t> tags, double cell_size);

  int size() const { return static_cast<int>(boxes_.size()); }
  const OrientedRect& box(int i) const { return boxes_[i]; }
  uint32_t tag(int i) const { return tags_[i]; }
  const Aabb& padded_bounds(int i) const { return bounds_[i]; }
  const GridLayout& layout() const { return layout_; }

  // f(int32_t index) once for each box tagged within mask whose padded bounds overlap q.
  template <class F>
  void for_each_overlapping(const Aabb& q, uint32_t mask, F&& f) const;
  // The same indices into out[0, capacity); returns how many there are, which may be more.
  int query(const Aabb& q, uint32_t mask, int32_t* out, int capacity) const;
  // The union of the (masked) tags of the boxes that overlap footprint.
  uint32_t touched_tags(const OrientedRect& footprint, uint32_t mask) const;
  // The distance along origin + t*dir (dir a unit vector) to the nearest box tagged within mask,
  // or +infinity when none is entered within max_distance. Walks the cells the ray crosses, nearest
  // first, and stops once a hit lies before the cell being left.
  double ray_distance(Vec2 origin, Vec2 dir, double max_distance, uint32_t mask) const;

 private:
  GridLayout layout_;
  std::vector<OrientedRect> boxes_;
  std::vector<uint32_t> tags_;
  std::vector<Aabb> bounds_;         // padded
  std::vector<int32_t> first_x_;     // per box: the column of its bounds' lower corner
  std::vector<int32_t> first_y_;     // per box: the row of its bounds' lower corner
  std::vector<int32_t> cell_start_;  // per cell + 1: where its boxes begin in cell_boxes_
  std::vector<int32_t> cell_boxes_;
};

template <class F>
void VehicleGrid::for_each_within(Vec2 p, double r, F&& f) const {
  // The pad widens only the cells scanned, so rounding in p -/+ r cannot drop a cell; the distance
  // test alone decides membership.
  const double pad = 1e-6;
  const int x0 = layout_.cell_x(p.x - r - pad);
  const int x1 = layout_.cell_x(p.x + r + pad);
  const int y0 = layout_.cell_y(p.y - r - pad);
  const int y1 = layout_.cell_y(p.y + r + pad);
  const double r2 = r * r;
  for (int iy = y0; iy <= y1; ++iy) {
    for (int ix = x0; ix <= x1; ++ix) {
      for (int32_t i = head_[layout_.index(ix, iy)]; i >= 0; i = next_[i]) {
        if (norm2(centre_[i] - p) <= r2) f(i);
      }
    }
  }
}

template <class F>
void StaticBoxGrid::for_each_overlapping(const Aabb& q, uint32_t mask, F&& f) const {
  const int x0 = layout_.cell_x(q.lo.x);
  const int x1 = layout_.cell_x(q.hi.x);
  const int y0 = layout_.cell_y(q.lo.y);
  const int y1 = layout_.cell_y(q.hi.y);
  for (int iy = y0; iy <= y1; ++iy) {
    for (int ix = x0; ix <= x1; ++ix) {
      const int cell = layout_.index(ix, iy);
      for (int32_t k = cell_start_[cell]; k < cell_start_[cell + 1]; ++k) {
        const int32_t i = cell_boxes_[k];
        if ((tags_[i] & mask) == 0 || !overlap(bounds_[i], q)) continue;
        // A box listed in several visited cells is reported from one: the cell holding the lower
        // corner of its overlap with q, which both the box and the query cover.
        if (ix == std::max(first_x_[i], x0) && iy == std::max(first_y_[i], y0)) f(i);
      }
    }
  }
}

}  // namespace covey::drive
