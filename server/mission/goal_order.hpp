#pragma once
// The order a mission puts on its goals: (before, after) pairs of goal texts
// ("visit room 1, then room 2"), from the spec's goal_order or a sentence.

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace plansim::mission {

using GoalOrder = std::vector<std::pair<std::string, std::string>>;

// A pair of `order` that closes a cycle (its `after` would have to come
// before itself), or none: an order with a cycle never releases its goals.
std::optional<std::pair<std::string, std::string>> order_cycle(const GoalOrder& order);

}  // namespace plansim::mission
