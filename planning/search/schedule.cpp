#include "planning/search/schedule.hpp"

namespace plansim::search {

std::optional<std::vector<double>> earliest_times(int nodes,
                                                  const std::vector<TemporalConstraint>& constraints) {
    std::vector<double> t(static_cast<size_t>(nodes), 0.0);
    // Bellman-Ford for longest paths. Constraints come mostly in step order,
    // so a pass or two settles them; a change on pass `nodes` means a positive
    // cycle: the network is inconsistent.
    constexpr double kSlack = 1e-9;  // ignore float noise when comparing times
    for (int pass = 0; pass <= nodes; ++pass) {
        bool changed = false;
        for (const auto& c : constraints) {
            const double need = t[c.from] + c.weight;
            if (need > t[c.to] + kSlack) {
                if (c.to == 0) return std::nullopt;  // nothing may move the origin
                t[c.to] = need;
                changed = true;
            }
        }
        if (!changed) return t;
    }
    return std::nullopt;
}

}  // namespace plansim::search
