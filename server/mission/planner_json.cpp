#include "server/mission/planner_json.hpp"

namespace plansim::mission {

nlohmann::json to_json(const planner::PlannerStatistics& s) {
    return {{"grounding_s", s.grounding_seconds},
            {"search_s", s.search_seconds},
            {"facts", s.facts},
            {"actions", s.actions},
            {"evaluated", s.evaluated},
            {"expanded", s.expanded},
            {"generated", s.generated},
            {"plans_found", s.plan_makespans.size()}};
}

}  // namespace plansim::mission
