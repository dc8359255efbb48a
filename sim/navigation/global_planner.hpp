// The global planner, move_base's global_planner: a collision-free path in
// SE2 over an inflated occupancy grid, by OMPL (RRTConnect by default), then
// shortened. Deterministic for a seed: OMPL's RNGs draw their seeds from one
// process-wide generator, so each plan re-seeds it (ompl::RNG::setSeed)
// and builds its planner under one lock.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "sim/map/occupancy_grid.hpp"
#include "sim/world/world_spec.hpp"

namespace plansim::sim {

struct GlobalPlannerOptions {
    std::string algorithm = "rrtconnect";  // rrtconnect, rrt, rrtstar, prm, kpiece
    double time_limit = 1.0;               // s of CPU per plan
    // Distance between the states checked along a motion. OMPL's default (1 %
    // of the space's extent, here about 0.5 m) steps straight through a 0.2 m
    // wall, so it is set from the map's cell size.
    double check_step = 0.025;  // m
    // Longest motion the tree grows in one go (OMPL's "range"): OMPL's default,
    // a fifth of the space, mostly tries motions through walls in a building.
    double range = 5.0;  // m; 0: OMPL's default (median plan time on the campus 15 ms → 7 ms)
    bool simplify = true;
    // RRTConnect may take the long way round a ring of corridors; a path
    // longer than accept_ratio × the grid's shortest is planned again with
    // a seed derived from the next attempt, up to `attempts` times, and the shortest kept.
    int attempts = 4;
    double accept_ratio = 1.25;
    double escape_radius = 0.3;  // m: how far a start in an obstacle's margin may move out
};

using Path = std::vector<Vec2>;

class GlobalPlanner {
public:
    // `map` must outlive the planner; it is read at every plan.
    GlobalPlanner(const OccupancyGrid& map, GlobalPlannerOptions options = {});

    // nullopt when no path was found within the time limit, when the goal's
    // cell is occupied or no free cell lies within escape_radius of the start.
    std::optional<Path> plan(Pose2 from, Pose2 to, std::uint64_t seed) const;

    // The names `algorithm` accepts.
    static const std::vector<std::string>& algorithms();

private:
    std::optional<Vec2> nearest_free(Vec2 p, double radius) const;
    std::optional<Path> plan_once(Pose2 from, Pose2 to, std::uint64_t seed) const;

    const OccupancyGrid& map_;
    GlobalPlannerOptions options_;
};

double path_length(const Path& path);

}  // namespace plansim::sim
