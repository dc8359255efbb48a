// Shortest collision-free path lengths over an inflated grid: Dijkstra on
// the 8-connected cells (a straight line costs its length; one at another
// angle up to 8 % more), for the waypoints' `distance` fluents and
// `connected` facts.
#pragma once

#include "sim/map/occupancy_grid.hpp"

#include <optional>
#include <vector>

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

}  // namespace plansim::sim
