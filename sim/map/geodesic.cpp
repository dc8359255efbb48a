#include "sim/map/geodesic.hpp"

#include <cmath>
#include <functional>
#include <limits>
#include <queue>

namespace plansim::sim {

DistanceField::DistanceField(const OccupancyGrid& grid, Vec2 source)
    : grid_(&grid), distance_(std::size_t(grid.width()) * std::size_t(grid.height()), std::numeric_limits<float>::infinity()) {
  const Cell start = grid.cell(source);
  if (grid.occupied(start)) return;
  const int w = grid.width();
  const float straight = float(grid.resolution()), diagonal = float(grid.resolution() * std::sqrt(2.0));
  using Entry = std::pair<float, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  distance_[std::size_t(start.y * w + start.x)] = 0;
  open.push({0.0f, start.y * w + start.x});
  while (!open.empty()) {
    const auto [d, index] = open.top();
    open.pop();
    if (d > distance_[std::size_t(index)]) continue;
    const Cell c{index % w, index / w};
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        if (dx == 0 && dy == 0) continue;
        const Cell n{c.x + dx, c.y + dy};
        if (grid.occupied(n)) continue;
        // No cutting between two occupied cells that touch at a corner.
        if (dx != 0 && dy != 0 && (grid.occupied(Cell{c.x + dx, c.y}) || grid.occupied(Cell{c.x, c.y + dy}))) continue;
        const float nd = d + (dx != 0 && dy != 0 ? diagonal : straight);
        float& slot = distance_[std::size_t(n.y * w + n.x)];
        if (nd < slot) {
          slot = nd;
          open.push({nd, n.y * w + n.x});
        }
      }
  }
}

std::optional<double> DistanceField::to(Vec2 target) const {
  const Cell c = grid_->cell(target);
  if (!grid_->inside(c)) return std::nullopt;
  const float d = distance_[std::size_t(c.y) * std::size_t(grid_->width()) + std::size_t(c.x)];
  if (!std::isfinite(d)) return std::nullopt;
  return double(d);
}

}  // namespace plansim::sim
