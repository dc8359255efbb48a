#include "planning/temporal/axiom_evaluator.hpp"

#include <algorithm>
#include <utility>

namespace plansim::temporal {

AxiomEvaluator::AxiomEvaluator(const grounding::Task& task) : task_(task) {
    if (task.axioms.empty()) return;
    layer_of_.assign(task.facts.size(), -1);
    for (const auto& a : task.axioms)
        if (std::exchange(layer_of_[a.head], a.layer) < 0) heads_.push_back(a.head);
    same_layer_consumers_.resize(task.facts.size());
    rules_of_.resize(task.facts.size());
    for (size_t i = 0; i < task.axioms.size(); ++i) {
        const auto& a = task.axioms[i];
        rules_of_[a.head].push_back(static_cast<int>(i));
        if (layers_.empty() || task.axioms[layers_.back().first].layer != a.layer) layers_.push_back({i, i});
        layers_.back().second = i + 1;
        for (FactId f : a.body.positive)
            if (layer_of_[f] == a.layer) same_layer_consumers_[f].push_back(static_cast<int>(i));
    }
    unmet_.resize(task.axioms.size());
}

void AxiomEvaluator::close(FactSet& facts, const std::vector<double>& values) const {
    if (empty()) return;
    for (FactId f : heads_) facts.reset(f);
    for (const auto& [begin, end] : layers_) {
        queue_.clear();
        // What lower layers and base facts decide is final now; what this
        // layer derives counts down as it comes true.
        for (size_t i = begin; i < end; ++i) {
            const auto& a = task_.axioms[i];
            int unmet = 0;
            bool possible =
                std::none_of(a.body.negative.begin(), a.body.negative.end(),
                             [&](FactId f) { return facts.test(f); }) &&
                std::all_of(a.body.numeric.begin(), a.body.numeric.end(),
                            [&](const grounding::NumericCondition& c) { return c.holds(values); });
            for (size_t k = 0; possible && k < a.body.positive.size(); ++k) {
                const FactId f = a.body.positive[k];
                if (layer_of_[f] == a.layer)
                    ++unmet;
                else
                    possible = facts.test(f);
            }
            unmet_[i] = possible ? unmet : -1;
            if (unmet == 0 && possible) queue_.push_back(a.head);
        }
        while (!queue_.empty()) {
            const FactId f = queue_.back();
            queue_.pop_back();
            if (facts.test(f)) continue;
            facts.set(f);
            for (int i : same_layer_consumers_[f])
                if (unmet_[i] > 0 && --unmet_[i] == 0) queue_.push_back(task_.axioms[i].head);
        }
    }
}

const AxiomEvaluator::Support& AxiomEvaluator::support(FactId derived) const {
    auto [it, fresh] = support_.try_emplace(derived);
    if (!fresh) return it->second;
    // What the rules of `derived` read, through other derived facts.
    Support& out = it->second;
    std::vector<char> seen(task_.facts.size(), 0);
    std::vector<FactId> todo{derived};
    seen[derived] = 1;
    while (!todo.empty()) {
        const FactId g = todo.back();
        todo.pop_back();
        for (int i : rules_of_[g]) {
            const auto& a = task_.axioms[i];
            for (const auto* list : {&a.body.positive, &a.body.negative})
                for (FactId f : *list) {
                    if (std::exchange(seen[f], 1)) continue;
                    (is_derived(f) ? todo : out.facts).push_back(f);
                }
            for (const auto& c : a.body.numeric) {
                c.lhs.collect_vars(out.vars);
                c.rhs.collect_vars(out.vars);
            }
        }
    }
    std::sort(out.facts.begin(), out.facts.end());
    std::sort(out.vars.begin(), out.vars.end());
    out.vars.erase(std::unique(out.vars.begin(), out.vars.end()), out.vars.end());
    return out;
}

}  // namespace plansim::temporal
