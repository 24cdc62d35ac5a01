#include "covey/envs/drive/spatial_grid.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace covey::drive {

namespace {

bool finite(Vec2 v) { return std::isfinite(v.x) && std::isfinite(v.y); }

bool finite(const OrientedRect& r) {
  return finite(r.centre) && finite(r.axis) && std::isfinite(r.half_length) &&
         std::isfinite(r.half_width);
}

}  // namespace

GridLayout GridLayout::covering(const Aabb& bounds, double cell_size) {
  if (!(cell_size > 0.0) || !std::isfinite(cell_size)) {
    throw std::invalid_argument("drive grid: cell size must be finite and > 0, got " +
                                std::to_string(cell_size));
  }
  if (!finite(bounds.lo) || !finite(bounds.hi) || bounds.hi.x < bounds.lo.x ||
      bounds.hi.y < bounds.lo.y) {
    throw std::invalid_argument("drive grid: the bounding box must be finite with lo <= hi");
  }
  const double fx = std::ceil((bounds.hi.x - bounds.lo.x) / cell_size);
  const double fy = std::ceil((bounds.hi.y - bounds.lo.y) / cell_size);
  if (fx * fy > double(1 << 24)) {
    throw std::invalid_argument("drive grid: more than 2^24 cells; use larger cells");
  }
  GridLayout g;
  g.lo = bounds.lo;
  g.cell = cell_size;
  g.inv_cell = 1.0 / cell_size;
  g.nx = std::max(1, static_cast<int>(fx));
  g.ny = std::max(1, static_cast<int>(fy));
  return g;
}

VehicleGrid::VehicleGrid(const Aabb& map_bounds, double cell_size, int capacity)
    : layout_(GridLayout::covering(map_bounds, cell_size)) {
  if (capacity < 0) throw std::invalid_argument("drive grid: capacity must be >= 0");
  head_.assign(layout_.cells(), -1);
  next_.assign(capacity, -1);
  cell_.assign(capacity, 0);
  centre_.assign(capacity, Vec2{});
  binned_.assign(capacity, 0);
}

void VehicleGrid::rebuild(std::span<const OrientedRect> rects, std::span<const uint8_t> present) {
  if (rects.size() > next_.size()) {
    throw std::invalid_argument("drive grid: " + std::to_string(rects.size()) +
                                " rectangles exceed the capacity " + std::to_string(next_.size()));
  }
  if (!present.empty() && present.size() != rects.size()) {
    throw std::invalid_argument(
        "drive grid: the present mask's length differs from the rectangles'");
  }
  for (int k = 0; k < binned_count_; ++k) head_[cell_[binned_[k]]] = -1;
  binned_count_ = 0;
  max_radius_ = 0.0;
  // Inserted from the last index down, so each cell lists its indices ascending.
  for (int32_t i = static_cast<int32_t>(rects.size()) - 1; i >= 0; --i) {
    if (!present.empty() && present[i] == 0) continue;
    const OrientedRect& r = rects[i];
    const int cell = layout_.index(layout_.cell_x(r.centre.x), layout_.cell_y(r.centre.y));
    centre_[i] = r.centre;
    cell_[i] = cell;
    next_[i] = head_[cell];
    head_[cell] = i;
    binned_[binned_count_++] = i;
    max_radius_ = std::max(max_radius_, r.bounding_radius());
  }
  std::reverse(binned_.begin(), binned_.begin() + binned_count_);
}

int VehicleGrid::query_within(Vec2 p, double r, int32_t* out, int capacity) const {
  int count = 0;
  for_each_within(p, r, [&](int32_t i) {
    if (count < capacity) out[count] = i;
    ++count;
  });
  return count;
}

StaticBoxGrid::StaticBoxGrid(std::vector<OrientedRect> boxes, std::vector<uint32_t> tags,
                             double cell_size)
    : boxes_(std::move(boxes)), tags_(std::move(tags)) {
  if (boxes_.size() != tags_.size()) {
    throw std::invalid_argument("drive static grid: " + std::to_string(boxes_.size()) +
                                " boxes but " + std::to_string(tags_.size()) + " tags");
  }
  Aabb all{{0.0, 0.0}, {0.0, 0.0}};
  bounds_.reserve(boxes_.size());
  for (size_t i = 0; i < boxes_.size(); ++i) {
    if (!finite(boxes_[i])) {
      throw std::invalid_argument("drive static grid: box " + std::to_string(i) + " is not finite");
    }
    Aabb b = boxes_[i].bounds();
    b.lo = b.lo - Vec2{kBoxPad, kBoxPad};
    b.hi = b.hi + Vec2{kBoxPad, kBoxPad};
    bounds_.push_back(b);
    if (i == 0) {
      all = b;
    } else {
      all.lo = {std::min(all.lo.x, b.lo.x), std::min(all.lo.y, b.lo.y)};
      all.hi = {std::max(all.hi.x, b.hi.x), std::max(all.hi.y, b.hi.y)};
    }
  }
  layout_ = GridLayout::covering(all, cell_size);
  // Counting sort: count each cell's boxes, turn counts into starts, then place.
  cell_start_.assign(layout_.cells() + 1, 0);
  first_x_.resize(boxes_.size());
  first_y_.resize(boxes_.size());
  for (size_t i = 0; i < boxes_.size(); ++i) {
    first_x_[i] = layout_.cell_x(bounds_[i].lo.x);
    first_y_[i] = layout_.cell_y(bounds_[i].lo.y);
    for (int iy = first_y_[i]; iy <= layout_.cell_y(bounds_[i].hi.y); ++iy) {
      for (int ix = first_x_[i]; ix <= layout_.cell_x(bounds_[i].hi.x); ++ix) {
        ++cell_start_[layout_.index(ix, iy) + 1];
      }
    }
  }
  for (int c = 0; c < layout_.cells(); ++c) cell_start_[c + 1] += cell_start_[c];
  cell_boxes_.resize(cell_start_.back());
  std::vector<int32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
  for (size_t i = 0; i < boxes_.size(); ++i) {
    for (int iy = first_y_[i]; iy <= layout_.cell_y(bounds_[i].hi.y); ++iy) {
      for (int ix = first_x_[i]; ix <= layout_.cell_x(bounds_[i].hi.x); ++ix) {
        cell_boxes_[fill[layout_.index(ix, iy)]++] = static_cast<int32_t>(i);
      }
    }
  }
}

int StaticBoxGrid::query(const Aabb& q, uint32_t mask, int32_t* out, int capacity) const {
  int count = 0;
  for_each_overlapping(q, mask, [&](int32_t i) {
    if (count < capacity) out[count] = i;
    ++count;
  });
  return count;
}

uint32_t StaticBoxGrid::touched_tags(const OrientedRect& footprint, uint32_t mask) const {
  uint32_t found = 0;
  for_each_overlapping(footprint.bounds(), mask, [&](int32_t i) {
    // A box whose tags are all found already cannot change the answer.
    if ((tags_[i] & mask & ~found) != 0 && overlap(footprint, boxes_[i])) found |= tags_[i] & mask;
  });
  return found;
}

double StaticBoxGrid::ray_distance(Vec2 origin, Vec2 dir, double max_distance,
                                   uint32_t mask) const {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  // Nothing lies outside the grid's box, so only the part of the ray inside it is walked.
  const Aabb grid = layout_.box();
  const Vec2 mid = (grid.lo + grid.hi) * 0.5;
  double t_in = 0.0;
  double t_out = max_distance;
  if (!detail::clip_to_slab(origin.x - mid.x, dir.x, (grid.hi.x - grid.lo.x) * 0.5, t_in, t_out) ||
      !detail::clip_to_slab(origin.y - mid.y, dir.y, (grid.hi.y - grid.lo.y) * 0.5, t_in, t_out)) {
    return kInf;
  }
  const Vec2 start = origin + dir * t_in;
  int ix = layout_.cell_x(start.x);
  int iy = layout_.cell_y(start.y);
  const int sx = dir.x > 0.0 ? 1 : (dir.x < 0.0 ? -1 : 0);
  const int sy = dir.y > 0.0 ? 1 : (dir.y < 0.0 ? -1 : 0);
  double best = kInf;
  for (;;) {
    // Where the ray leaves this cell across a column or row border (from the border itself, not
    // by accumulation, so the error does not grow along the walk).
    const double tx =
        sx == 0 ? kInf : (layout_.lo.x + (ix + (sx > 0)) * layout_.cell - origin.x) / dir.x;
    const double ty =
        sy == 0 ? kInf : (layout_.lo.y + (iy + (sy > 0)) * layout_.cell - origin.y) / dir.y;
    const double t_exit = std::min({tx, ty, t_out});
    const int cell = layout_.index(ix, iy);
    for (int32_t k = cell_start_[cell]; k < cell_start_[cell + 1]; ++k) {
      const int32_t i = cell_boxes_[k];
      if ((tags_[i] & mask) == 0) continue;
      best = std::min(best, drive::ray_distance(origin, dir, boxes_[i]));
    }
    // A box listed in no cell walked so far lies kBoxPad beyond them, so its entry is after t_exit.
    if (best <= t_exit || t_exit >= t_out) break;
    if (tx <= ty) {
      ix += sx;
    } else {
      iy += sy;
    }
    if (ix < 0 || ix >= layout_.nx || iy < 0 || iy >= layout_.ny) break;
  }
  return best <= max_distance ? best : kInf;
}

}  // namespace covey::drive
