// The derived facts of a search state: what the task's axioms give from its
// other facts, as the least fixpoint of each layer in turn (stratified
// semantics, as VAL and Fast Downward apply them). Counting each axiom's
// unmet conditions, as Fast Downward's AxiomEvaluator does, fires each axiom
// at most once per state however long the chains of a transitive closure.
#pragma once

#include <unordered_map>
#include <vector>

#include "planning/grounding/task.hpp"
#include "planning/temporal/fact_set.hpp"

namespace plansim::temporal {

class AxiomEvaluator {
public:
    explicit AxiomEvaluator(const grounding::Task& task);

    bool empty() const { return task_.axioms.empty(); }
    bool is_derived(FactId f) const { return !layer_of_.empty() && layer_of_[f] >= 0; }

    // Replaces the derived facts of `facts` by those the others and `values` give.
    void close(FactSet& facts, const std::vector<double>& values) const;

    // What decides `derived`: the facts, none of them derived, and the
    // variables its rules read. A happening that reads it reads them, for
    // the ordering of happenings.
    struct Support {
        std::vector<FactId> facts;
        std::vector<grounding::VarId> vars;
    };
    const Support& support(FactId derived) const;

private:
    const grounding::Task& task_;
    std::vector<int> layer_of_;                           // fact -> its layer, -1 when not derived
    std::vector<FactId> heads_;                           // every derived fact
    std::vector<std::pair<size_t, size_t>> layers_;       // [begin, end) of each layer's axioms
    std::vector<std::vector<int>> same_layer_consumers_;  // fact -> axioms of its layer needing it
    std::vector<std::vector<int>> rules_of_;              // derived fact -> the axioms giving it
    // Scratch, kept between calls: one evaluator serves one search.
    mutable std::vector<int> unmet_;
    mutable std::vector<FactId> queue_;
    mutable std::unordered_map<FactId, Support> support_;
};

}  // namespace plansim::temporal
