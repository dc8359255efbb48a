#include "sim/map/geodesic.hpp"

#include <cmath>
#include <functional>
#include <limits>
#include <queue>

namespace plansim::sim {
namespace {

// Calls visit(neighbour, step length) for the free 8-neighbours of `c` that
// can be entered without cutting between two occupied cells.
template <typename Visit>
void for_each_neighbour(const OccupancyGrid& grid, Cell c, Visit&& visit) {
    const double straight = grid.resolution(), diagonal = grid.resolution() * std::sqrt(2.0);
    for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
            if (dx == 0 && dy == 0) continue;
            const Cell n{c.x + dx, c.y + dy};
            if (grid.occupied(n)) continue;
            if (dx != 0 && dy != 0 &&
                (grid.occupied(Cell{c.x + dx, c.y}) || grid.occupied(Cell{c.x, c.y + dy})))
                continue;
            visit(n, dx != 0 && dy != 0 ? diagonal : straight);
        }
}

}  // namespace

DistanceField::DistanceField(const OccupancyGrid& grid, Vec2 source)
    : grid_(&grid),
      distance_(std::size_t(grid.width()) * std::size_t(grid.height()),
                std::numeric_limits<float>::infinity()) {
    const Cell start = grid.cell(source);
    if (grid.occupied(start)) return;
    const int w = grid.width();
    using Entry = std::pair<float, int>;
    std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
    distance_[std::size_t(start.y * w + start.x)] = 0;
    open.push({0.0f, start.y * w + start.x});
    while (!open.empty()) {
        const auto [d, index] = open.top();
        open.pop();
        if (d > distance_[std::size_t(index)]) continue;
        for_each_neighbour(grid, Cell{index % w, index / w}, [&, d = d](Cell n, double step) {
            const float nd = d + float(step);
            float& slot = distance_[std::size_t(n.y * w + n.x)];
            if (nd < slot) {
                slot = nd;
                open.push({nd, n.y * w + n.x});
            }
        });
    }
}

std::optional<double> shortest_length(const OccupancyGrid& grid, Vec2 a, Vec2 b, double limit) {
    const Cell start = grid.cell(a), goal = grid.cell(b);
    if (grid.occupied(start) || grid.occupied(goal)) return std::nullopt;
    const int w = grid.width();
    const double res = grid.resolution();
    // Octile distance: exact on an empty grid, so A* stays optimal.
    auto h = [&](Cell c) {
        const double dx = std::abs(c.x - goal.x), dy = std::abs(c.y - goal.y);
        return res * (std::max(dx, dy) + (std::sqrt(2.0) - 1) * std::min(dx, dy));
    };
    std::vector<double> cost(std::size_t(w) * std::size_t(grid.height()),
                             std::numeric_limits<double>::infinity());
    using Entry = std::pair<double, int>;  // cost + heuristic, cell index
    std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
    cost[std::size_t(start.y * w + start.x)] = 0;
    open.push({h(start), start.y * w + start.x});
    while (!open.empty()) {
        if (open.top().first > limit) return std::nullopt;  // every path left is longer
        const int index = open.top().second;
        open.pop();
        const Cell c{index % w, index / w};
        if (c == goal) return cost[std::size_t(index)];
        const double g = cost[std::size_t(index)];
        for_each_neighbour(grid, c, [&](Cell n, double step) {
            double& slot = cost[std::size_t(n.y * w + n.x)];
            if (g + step < slot) {
                slot = g + step;
                open.push({slot + h(n), n.y * w + n.x});
            }
        });
    }
    return std::nullopt;
}

bool connected(const OccupancyGrid& grid, Vec2 a, Vec2 b) {
    const Cell start = grid.cell(a), goal = grid.cell(b);
    if (grid.occupied(start) || grid.occupied(goal)) return false;
    const int w = grid.width();
    std::vector<std::uint8_t> visited(std::size_t(w) * std::size_t(grid.height()), 0);
    std::vector<Cell> open{start};
    visited[std::size_t(start.y * w + start.x)] = 1;
    while (!open.empty()) {
        const Cell c = open.back();
        open.pop_back();
        if (c == goal) return true;
        for (const Cell n :
             {Cell{c.x + 1, c.y}, Cell{c.x - 1, c.y}, Cell{c.x, c.y + 1}, Cell{c.x, c.y - 1}}) {
            if (grid.occupied(n) || visited[std::size_t(n.y * w + n.x)]) continue;
            visited[std::size_t(n.y * w + n.x)] = 1;
            open.push_back(n);
        }
    }
    return false;
}

std::optional<double> DistanceField::to(Vec2 target) const {
    const Cell c = grid_->cell(target);
    if (!grid_->inside(c)) return std::nullopt;
    const float d = distance_[std::size_t(c.y) * std::size_t(grid_->width()) + std::size_t(c.x)];
    if (!std::isfinite(d)) return std::nullopt;
    return double(d);
}

}  // namespace plansim::sim
