// The check of the paper's algorithm 2: does the rest of the plan still work
// from what the knowledge base believes now? The steps not yet dispatched are
// validated with planning/'s validator against a problem generated from the
// knowledge base at this moment, in which the effects still to come of the
// running actions are timed initial literals at their expected ends.
#pragma once

#include <vector>

#include "planning/plan/plan.hpp"
#include "planning/validation/validator.hpp"
#include "server/mission/dispatcher.hpp"
#include "server/mission/knowledge_writer.hpp"

namespace plansim::mission {

// `remaining` carries absolute planned times; they are made relative to `now`,
// shifted by how late the earliest of them is. `goal` is what the plan is
// for (GoalLedger::plan_goals): a goal dropped or deferred is not the rest's to reach.
validation::ValidationResult validate_rest(KnowledgeWriter& knowledge, double now,
                                           const std::vector<plan::PlanStep>& remaining,
                                           const std::vector<PendingEnd>& pending,
                                           const pddl::Condition& goal);

}  // namespace plansim::mission
