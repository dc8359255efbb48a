// The planner's statistics as JSON, written once for every place that shows
// them (a mission's plan records, POST /plan); the OpenAPI document's
// PlannerStatistics schema describes this form. planning/ itself knows no
// JSON, so the serialisation lives with its first JSON user.
#pragma once

#include <nlohmann/json.hpp>

#include "planning/planner/planner.hpp"

namespace plansim::mission {

// {grounding_s, search_s, facts, actions, evaluated, expanded, generated, plans_found}
nlohmann::json to_json(const planner::PlannerStatistics& stats);

}  // namespace plansim::mission
