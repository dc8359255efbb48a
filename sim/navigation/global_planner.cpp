#include "sim/navigation/global_planner.hpp"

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

#include <algorithm>
#include <cmath>
#include <mutex>
#include <stdexcept>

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
  throw std::invalid_argument("unknown global planner '" + name + "' (known: rrtconnect, rrt, rrtstar, prm, kpiece)");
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

std::optional<Path> GlobalPlanner::plan(Pose2 from, Pose2 to, std::uint32_t seed) const {
  if (map_.occupied(Vec2{from.x, from.y}) || map_.occupied(Vec2{to.x, to.y})) return std::nullopt;
  std::lock_guard lock(ompl_seed_lock());
  // Re-seeding after the first plan makes OMPL log that sampling may not be
  // deterministic; it is, as every plan builds its samplers after the seed.
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  ompl::RNG::setSeed(seed == 0 ? 1 : seed);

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
  setup.getSpaceInformation()->setStateValidityCheckingResolution(options_.check_step / space->getMaximumExtent());
  setup.setPlanner(make_planner(options_.algorithm, setup.getSpaceInformation()));
  ob::ScopedState<ob::SE2StateSpace> start(space), goal(space);
  set_pose(start, from);
  set_pose(goal, to);
  setup.setStartAndGoalStates(start, goal, 0.05);
  if (setup.solve(options_.time_limit) != ob::PlannerStatus::EXACT_SOLUTION) return std::nullopt;

  og::PathGeometric& path = setup.getSolutionPath();
  if (options_.simplify) {
    // The steps of simplifyMax, without its wall-clock limit, so the result
    // depends on the seed alone.
    og::PathSimplifier simplifier(setup.getSpaceInformation());
    simplifier.reduceVertices(path);
    simplifier.collapseCloseVertices(path);
    simplifier.shortcutPath(path);
    simplifier.reduceVertices(path);
  }
  Path out;
  for (const ob::State* s : path.getStates()) {
    const auto* se2 = s->as<ob::SE2StateSpace::StateType>();
    out.push_back({se2->getX(), se2->getY()});
  }
  return out;
}

double path_length(const Path& path) {
  double length = 0;
  for (std::size_t i = 1; i < path.size(); ++i) length += std::hypot(path[i].x - path[i - 1].x, path[i].y - path[i - 1].y);
  return length;
}

}  // namespace plansim::sim
