#include "sim/navigation/global_planner.hpp"

#include <algorithm>
#include <cmath>
#include <mutex>
#include <stdexcept>

#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/kpiece/KPIECE1.h>
#include <ompl/geometric/planners/prm/PRM.h>
#include <ompl/geometric/planners/rrt/RRT.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include "sim/map/geodesic.hpp"
#include "sim/random/seed.hpp"

namespace plansim::sim {
namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;

std::mutex& ompl_seed_lock() {
    static std::mutex lock;
    return lock;
}

ob::PlannerPtr make_planner(const std::string& name, const ob::SpaceInformationPtr& si) {
    if (name == "rrtconnect") return std::make_shared<og::RRTConnect>(si);
    if (name == "rrt") return std::make_shared<og::RRT>(si);
    if (name == "rrtstar") return std::make_shared<og::RRTstar>(si);
    if (name == "prm") return std::make_shared<og::PRM>(si);
    if (name == "kpiece") return std::make_shared<og::KPIECE1>(si);
    throw std::invalid_argument("unknown global planner '" + name +
                                "' (known: rrtconnect, rrt, rrtstar, prm, kpiece)");
}

void set_pose(ob::ScopedState<ob::SE2StateSpace>& s, Pose2 p) {
    s->setX(p.x);
    s->setY(p.y);
    s->setYaw(p.yaw);
}

}  // namespace

GlobalPlanner::GlobalPlanner(const OccupancyGrid& map, GlobalPlannerOptions options)
    : map_(map), options_(std::move(options)) {
    const auto& known = algorithms();
    if (std::find(known.begin(), known.end(), options_.algorithm) == known.end())
        throw std::invalid_argument("unknown global planner '" + options_.algorithm +
                                    "' (known: rrtconnect, rrt, rrtstar, prm, kpiece)");
    if (options_.time_limit <= 0) throw std::invalid_argument("global planner time_limit must be positive");
    if (options_.check_step <= 0) throw std::invalid_argument("global planner check_step must be positive");
}

const std::vector<std::string>& GlobalPlanner::algorithms() {
    static const std::vector<std::string> names{"rrtconnect", "rrt", "rrtstar", "prm", "kpiece"};
    return names;
}

std::optional<Vec2> GlobalPlanner::nearest_free(Vec2 p, double radius) const {
    if (!map_.occupied(p)) return p;
    const Cell c = map_.cell(p);
    const int r = int(std::ceil(radius / map_.resolution()));
    std::optional<Vec2> best;
    double best_d = radius;
    for (int dy = -r; dy <= r; ++dy)
        for (int dx = -r; dx <= r; ++dx) {
            const Cell n{c.x + dx, c.y + dy};
            if (map_.occupied(n)) continue;
            const Vec2 q = map_.centre(n);
            const double d = std::hypot(q.x - p.x, q.y - p.y);
            if (d < best_d) {
                best_d = d;
                best = q;
            }
        }
    return best;
}

std::optional<Path> GlobalPlanner::plan(Pose2 from, Pose2 to, std::uint64_t seed) const {
    if (map_.occupied(Vec2{to.x, to.y})) return std::nullopt;
    // A robot pushed into an obstacle's margin (it may touch a wall) starts
    // from the nearest free cell, as move_base's recovery would clear it.
    const auto free_start = nearest_free({from.x, from.y}, options_.escape_radius);
    if (!free_start) return std::nullopt;
    // No path on the grid: say so at once instead of sampling until the time limit.
    if (!connected(map_, *free_start, {to.x, to.y})) return std::nullopt;
    Path prefix;
    if (free_start->x != from.x || free_start->y != from.y) {
        prefix.push_back({from.x, from.y});
        from.x = free_start->x;
        from.y = free_start->y;
    }
    std::optional<Path> best;
    for (int attempt = 0; attempt < std::max(1, options_.attempts); ++attempt) {
        auto path = plan_once(from, to, derive_seed(seed, attempt));
        if (path && (!best || path_length(*path) < path_length(*best))) best = std::move(path);
        // Good enough unless the grid has a path shorter by accept_ratio; the
        // search gives up past that length, so a good path costs little to check.
        if (best &&
            !shortest_length(map_, *free_start, {to.x, to.y}, path_length(*best) / options_.accept_ratio))
            break;
    }
    if (!best) return std::nullopt;
    prefix.insert(prefix.end(), best->begin(), best->end());
    return prefix;
}

std::optional<Path> GlobalPlanner::plan_once(Pose2 from, Pose2 to, std::uint64_t seed) const {
    std::lock_guard lock(ompl_seed_lock());
    // Re-seeding after the first plan makes OMPL log that sampling may not be
    // deterministic; it is, as every plan builds its samplers after the seed.
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    ompl::RNG::setSeed(std::uint32_t(seed) | 1);  // OMPL takes 32 bits and refuses 0

    auto space = std::make_shared<ob::SE2StateSpace>();
    ob::RealVectorBounds bounds(2);
    const Vec2 o = map_.origin();
    bounds.setLow(0, o.x);
    bounds.setLow(1, o.y);
    bounds.setHigh(0, o.x + map_.width() * map_.resolution());
    bounds.setHigh(1, o.y + map_.height() * map_.resolution());
    space->setBounds(bounds);
    og::SimpleSetup setup(space);
    const OccupancyGrid& map = map_;
    setup.setStateValidityChecker([&map](const ob::State* s) {
        const auto* se2 = s->as<ob::SE2StateSpace::StateType>();
        return !map.occupied(Vec2{se2->getX(), se2->getY()});
    });
    setup.getSpaceInformation()->setStateValidityCheckingResolution(options_.check_step /
                                                                    space->getMaximumExtent());
    auto planner = make_planner(options_.algorithm, setup.getSpaceInformation());
    if (options_.range > 0 && planner->params().hasParam("range"))
        planner->params().setParam("range", std::to_string(options_.range));
    setup.setPlanner(planner);
    ob::ScopedState<ob::SE2StateSpace> start(space), goal(space);
    set_pose(start, from);
    set_pose(goal, to);
    setup.setStartAndGoalStates(start, goal, 0.05);
    if (setup.solve(options_.time_limit) != ob::PlannerStatus::EXACT_SOLUTION) return std::nullopt;

    og::PathGeometric& path = setup.getSolutionPath();
    Path out;
    if (options_.simplify) {
        // The steps of simplifyMax, without its wall-clock limit, so the result
        // depends on the seed alone.
        og::PathSimplifier simplifier(setup.getSpaceInformation());
        simplifier.reduceVertices(path);
        simplifier.collapseCloseVertices(path);
        simplifier.shortcutPath(path);
        simplifier.reduceVertices(path);
    }
    for (const ob::State* s : path.getStates()) {
        const auto* se2 = s->as<ob::SE2StateSpace::StateType>();
        out.push_back({se2->getX(), se2->getY()});
    }
    return out;
}

double path_length(const Path& path) {
    double length = 0;
    for (std::size_t i = 1; i < path.size(); ++i)
        length += std::hypot(path[i].x - path[i - 1].x, path[i].y - path[i - 1].y);
    return length;
}

}  // namespace plansim::sim
