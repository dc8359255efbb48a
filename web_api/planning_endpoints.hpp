// POST /plan and POST /validate: planning/'s planner and validator over JSON,
// with no mission. PDDL that does not parse is a 422 naming the item
// ("domain", "problem", "plan"), the line and the column.
#pragma once

#include <atomic>
#include <cstddef>

#include <nlohmann/json.hpp>

namespace plansim::web_api {

struct PlanningLimits {
    std::size_t max_pddl_bytes = 1 << 20;  // per text field
    std::size_t max_objects = 5000;        // objects + constants of one problem
    double max_time_limit_s = 60;          // planner time a request may ask for
};

// {"domain", "problem", "time_limit_s"?, "seed"?, "anytime"?} -> the plan and
// the planner's statistics. `cancel` stops the search (server shutdown).
nlohmann::json plan_endpoint(const nlohmann::json& body, const PlanningLimits& limits,
                             const std::atomic<bool>* cancel);

// {"domain", "problem", "plan"} -> {"valid", "makespan", ...the first fault}.
nlohmann::json validate_endpoint(const nlohmann::json& body, const PlanningLimits& limits);

}  // namespace plansim::web_api
