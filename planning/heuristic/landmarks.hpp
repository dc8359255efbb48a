// Fact landmarks of a task without time, and LAMA's landmark-count
// heuristic over them. A landmark is a fact every plan makes true at some
// point; the count of those a path has not yet reached (plus the reached
// ones it must reach again) guides greedy search where FF's heuristic sits
// on wide plateaus (the cells of visit-all, the cars of city-car). Found by
// back-chaining from the goals (Hoffmann, Porteous and Sebastia): the
// conditions shared by every first achiever of a landmark are landmarks
// before it, the first achievers being those the delete relaxation reaches
// without the landmark itself (Richter, Helmert and Westphal's test). Where
// the first achievers share no condition but each needs a fact of one
// predicate (a parcel in one truck or another), the set of those facts is a
// disjunctive landmark, as in LAMA: one of them holds in every plan. No
// reasonable orderings, no action costs.
#pragma once

#include <map>
#include <vector>

#include "planning/grounding/task.hpp"
#include "planning/temporal/temporal_state.hpp"

namespace plansim::heuristic {

class LandmarkGraph {
public:
    // Made for instantaneous actions: a durative one would count as one
    // action with its start and invariant conditions and both effects.
    explicit LandmarkGraph(const grounding::Task& task);

    int size() const { return static_cast<int>(facts_.size()); }
    // One fact, or (disjunctive) a few of which one must hold.
    const std::vector<grounding::FactId>& facts(int landmark) const { return facts_[landmark]; }
    bool holds(int landmark, const temporal::FactSet& facts) const;
    // Greedy-necessary orderings: each of these holds right before the
    // landmark first does, in every plan.
    const std::vector<int>& parents(int landmark) const { return parents_[landmark]; }
    const std::vector<int>& children(int landmark) const { return children_[landmark]; }
    bool is_goal(int landmark) const { return is_goal_[landmark]; }

private:
    struct Achiever {
        std::vector<grounding::FactId> preconditions;
        std::vector<grounding::FactId> adds;
    };
    void build_achievers();
    std::vector<int> first_achievers(const std::vector<grounding::FactId>& landmark) const;
    void order_before(int landmark, const std::vector<int>& first, std::vector<int>& open);
    std::vector<std::vector<grounding::FactId>> disjunctions(const std::vector<int>& first) const;
    int landmark_of(const std::vector<grounding::FactId>& facts, std::vector<int>& open);
    void add_parent(int landmark, int parent);
    bool precedes(int a, int b) const;

    const grounding::Task& task_;
    std::vector<Achiever> achievers_;
    std::vector<std::vector<int>> achievers_of_;  // fact -> achievers adding it
    std::vector<std::vector<int>> consumers_;     // fact -> achievers needing it
    std::vector<char> initial_;
    std::vector<std::vector<grounding::FactId>> facts_;
    std::map<std::vector<grounding::FactId>, int> by_facts_;
    std::vector<std::vector<int>> parents_, children_;
    std::vector<char> is_goal_;
};

// The landmarks a path has reached: LAMA's accepted set. A landmark is
// reached when it holds and its parents were reached before.
using ReachedLandmarks = temporal::FactSet;

class LandmarkCount {
public:
    explicit LandmarkCount(const LandmarkGraph& graph) : graph_(graph) {}
    ReachedLandmarks initial(const temporal::TemporalState& init) const;
    ReachedLandmarks after(const ReachedLandmarks& before, const temporal::TemporalState& now) const;
    // Landmarks not reached, plus reached goals and reached parents of
    // unreached landmarks that no longer hold.
    int value(const ReachedLandmarks& reached, const temporal::TemporalState& now) const;

private:
    bool due(int landmark, const ReachedLandmarks& reached) const;
    const LandmarkGraph& graph_;
};

}  // namespace plansim::heuristic
