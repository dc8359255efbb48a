#include "server/mission/goal_order.hpp"

#include <functional>
#include <map>

namespace plansim::mission {

std::optional<std::pair<std::string, std::string>> order_cycle(const GoalOrder& order) {
    std::map<std::string, int> state;  // 0 new, 1 on the path, 2 done
    std::optional<std::pair<std::string, std::string>> cycle;
    std::function<void(const std::string&)> visit = [&](const std::string& g) {
        state[g] = 1;
        for (const auto& [before, after] : order) {
            if (before != g || cycle) continue;
            if (state[after] == 1) cycle = {before, after};
            if (state[after] == 0) visit(after);
        }
        state[g] = 2;
    };
    for (const auto& [before, after] : order)
        if (!cycle && state[before] == 0) visit(before);
    return cycle;
}

}  // namespace plansim::mission
