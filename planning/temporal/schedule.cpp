#include "planning/temporal/schedule.hpp"

#include <algorithm>

namespace plansim::temporal {

std::optional<std::vector<double>> earliest_times(int nodes,
                                                  const std::vector<TemporalConstraint>& constraints) {
    // Longest paths by Bellman-Ford, with the constraints that point forward
    // (from an earlier node to a later one) relaxed in node order: one pass
    // then settles every forward chain, so a longest path needs at most one
    // more pass per backward constraint (an upper bound) it uses. More passes
    // than that mean a positive cycle: the network is inconsistent. This finds
    // it in a few passes instead of one per node. Past kMaxPasses the network
    // counts as inconsistent: search loses that successor (a schedule whose
    // steps push each other back through so many upper bounds is rare), and
    // no plan can come out wrong, since every plan is validated.
    constexpr size_t kMaxPasses = 32;
    std::vector<const TemporalConstraint*> forward, backward;
    for (const auto& c : constraints) (c.from < c.to ? forward : backward).push_back(&c);
    std::stable_sort(forward.begin(), forward.end(),
                     [](const TemporalConstraint* a, const TemporalConstraint* b) { return a->to < b->to; });
    std::vector<double> t(static_cast<size_t>(nodes), 0.0);
    constexpr double kSlack = 1e-9;  // ignore float noise when comparing times
    auto relax = [&](const TemporalConstraint& c) {
        const double need = t[c.from] + c.weight;
        if (need <= t[c.to] + kSlack) return false;
        t[c.to] = need;
        return true;
    };
    const size_t passes = std::min(backward.size() + 2, kMaxPasses);
    for (size_t pass = 0; pass < passes; ++pass) {
        bool changed = false;
        for (const auto* c : forward) changed |= relax(*c);
        for (const auto* c : backward) changed |= relax(*c);
        if (t[0] > kSlack) return std::nullopt;  // nothing may move the origin
        if (!changed) return t;
    }
    return std::nullopt;
}

}  // namespace plansim::temporal
