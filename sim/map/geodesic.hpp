// Shortest collision-free path lengths over an inflated grid: Dijkstra on
// the 8-connected cells (a straight line costs its length; one at another
// angle up to 8 % more), for the waypoints' `distance` fluents and
// `connected` facts.
#pragma once

#include <limits>
#include <optional>
#include <vector>

#include "sim/map/occupancy_grid.hpp"

namespace plansim::sim {

class DistanceField {
public:
    // Distances from `source` to every free cell reachable from it.
    DistanceField(const OccupancyGrid& inflated, Vec2 source);
    // nullopt when `target` cannot be reached (or lies in an occupied cell).
    std::optional<double> to(Vec2 target) const;

private:
    const OccupancyGrid* grid_;
    std::vector<float> distance_;  // +inf where unreachable
};

// Whether a free path joins `a` and `b` (a flood fill, stopping at `b`):
// exact on the grid, where a sampling planner can only fail to find one.
bool connected(const OccupancyGrid& inflated, Vec2 a, Vec2 b);

// The length of the shortest 8-connected grid path from `a` to `b` (A*), the
// same measure as DistanceField but searching towards one target; nullopt
// when there is none of at most `limit` metres (the search stops there, so
// a tight limit answers quickly).
std::optional<double> shortest_length(const OccupancyGrid& inflated, Vec2 a, Vec2 b,
                                      double limit = std::numeric_limits<double>::infinity());

}  // namespace plansim::sim
