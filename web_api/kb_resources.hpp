// The ROSPlan knowledge-base services as JSON resources over one mission's
// KnowledgeBase: the domain services (name, types, predicates, functions,
// operators and their details), the state services (instances, propositions,
// fluents, goals, metric, a state query) and the exogenous updates (add or
// remove a fact or a goal). PDDL is exchanged as text, "(robot_at kenny wp0)".
// A KnowledgeError becomes a 422 whose code is the KB's ("unknown_predicate").
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "planning/knowledge/knowledge_base.hpp"

namespace plansim::web_api {

// `resource` is the path under /kb/: "domain", "types", "predicates",
// "functions", "operators", "instances", "propositions", "fluents", "goals",
// "metric". `filter` is the query parameter that narrows it ("type",
// "predicate", "function"), empty for all. Unknown resource: 404.
nlohmann::json kb_read(const knowledge::KnowledgeBase& kb, const std::string& resource,
                       const std::string& filter);
nlohmann::json kb_operator(const knowledge::KnowledgeBase& kb, const std::string& name);
// {"items": ["(robot_at kenny wp0)", ...]}
nlohmann::json kb_query(const knowledge::KnowledgeBase& kb, const nlohmann::json& body);

enum class KbItem { fact, goal };
// Adds or removes one fact or goal; returns {"revision", "update"}.
nlohmann::json kb_update(knowledge::KnowledgeBase& kb, KbItem item, bool add, const std::string& text);

}  // namespace plansim::web_api
