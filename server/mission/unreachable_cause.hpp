// Why a goal can no longer be reached, in words a user understands: first
// what the simulated world shows (the goal's room is behind a closed door,
// corridors are blocked, the robot is stuck), then what the knowledge base
// lost on the way (the facts removed, and by whom).
#pragma once

#include <string>
#include <vector>

#include "planning/knowledge/knowledge_base.hpp"
#include "server/mission/events.hpp"
#include "server/mission/goal_ledger.hpp"
#include "server/mission/simulated_world.hpp"

namespace plansim::mission {

struct UnreachableContext {
    const knowledge::KnowledgeBase& kb;
    const SimulatedWorld* world = nullptr;  // none for a symbolic world
    const std::vector<MissionEvent>& events;
    std::string lost_robot;  // non-empty: the robot is at no waypoint, and why
};

std::string explain_unreachable(const GoalRecord& goal, const UnreachableContext& context);

}  // namespace plansim::mission
