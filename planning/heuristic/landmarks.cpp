#include "planning/heuristic/landmarks.hpp"

#include <algorithm>
#include <utility>

namespace plansim::heuristic {

using grounding::FactId;

namespace {

// Back-chaining stops after this many achievers and facts walked in
// reachability tests (a few hundred tests on a task of 100,000 actions):
// the landmarks found until then are landmarks all the same.
constexpr size_t kWorkLimit = 40'000'000;

template <typename T>
std::vector<T> sort_unique(std::vector<T> v) {
    std::sort(v.begin(), v.end());
    v.erase(std::unique(v.begin(), v.end()), v.end());
    return v;
}

}  // namespace

LandmarkGraph::LandmarkGraph(const grounding::Task& task) : task_(task) {
    build_achievers();
    initial_.assign(task.facts.size(), 0);
    for (FactId f : task.initial_facts) initial_[f] = 1;
    std::vector<int> open;
    for (FactId g : task.goal.positive) is_goal_[landmark_of({g}, open)] = 1;
    size_t work = 0;
    const size_t per_test = achievers_.size() + task.facts.size();
    for (size_t next = 0; next < open.size() && work < kWorkLimit; ++next) {
        const int landmark = open[next];
        const std::vector<FactId> facts = facts_[landmark];
        if (std::any_of(facts.begin(), facts.end(), [&](FactId f) { return initial_[f]; })) continue;
        work += per_test;
        const std::vector<int> first = first_achievers(facts);
        if (!first.empty()) order_before(landmark, first, open);  // else unreachable: FF says dead end
    }
    children_.resize(facts_.size());
    for (int l = 0; l < size(); ++l)
        for (int p : parents_[l]) children_[p].push_back(l);
}

// What every first achiever of `landmark` needs comes before it: the facts
// all of them share, and each predicate all of them need a fact of.
void LandmarkGraph::order_before(int landmark, const std::vector<int>& first, std::vector<int>& open) {
    std::vector<FactId> shared = achievers_[first[0]].preconditions;
    for (size_t i = 1; i < first.size() && !shared.empty(); ++i) {
        const auto& pre = achievers_[first[i]].preconditions;
        std::erase_if(shared, [&](FactId q) { return !std::binary_search(pre.begin(), pre.end(), q); });
    }
    for (FactId q : shared) add_parent(landmark, landmark_of({q}, open));
    for (const auto& facts : disjunctions(first)) add_parent(landmark, landmark_of(facts, open));
}

// LAMA's disjunctive landmarks: for a predicate that a condition of every
// first achiever has, the facts of it they need, when that is two to four
// facts and none holds at the start.
std::vector<std::vector<FactId>> LandmarkGraph::disjunctions(const std::vector<int>& first) const {
    constexpr size_t kLargest = 4;
    if (first.size() < 2) return {};
    std::map<pddl::Name, std::pair<size_t, std::vector<FactId>>> by_predicate;  // achievers, facts
    for (int a : first) {
        std::map<pddl::Name, std::vector<FactId>> mine;
        for (FactId q : achievers_[a].preconditions) mine[task_.facts[q].name].push_back(q);
        for (auto& [name, facts] : mine) {
            auto& [count, all] = by_predicate[name];
            ++count;
            all.insert(all.end(), facts.begin(), facts.end());
        }
    }
    std::vector<std::vector<FactId>> out;
    for (auto& [name, entry] : by_predicate) {
        auto& [count, facts] = entry;
        if (count < first.size()) continue;
        facts = sort_unique(std::move(facts));
        if (facts.size() < 2 || facts.size() > kLargest) continue;
        if (std::any_of(facts.begin(), facts.end(), [&](FactId f) { return initial_[f]; })) continue;
        out.push_back(std::move(facts));
    }
    return out;
}

void LandmarkGraph::add_parent(int landmark, int parent) {
    auto& list = parents_[landmark];
    if (parent != landmark && std::find(list.begin(), list.end(), parent) == list.end() &&
        !precedes(landmark, parent))
        list.push_back(parent);
}

bool LandmarkGraph::holds(int landmark, const temporal::FactSet& facts) const {
    const auto& mine = facts_[landmark];
    return std::any_of(mine.begin(), mine.end(), [&](FactId f) { return facts.test(f); });
}

// One relaxed achiever per action, and one more per conditional effect that
// has a positive condition. Numeric conditions are dropped: with more
// actions possible, fewer facts are shared by all achievers, so what is
// found is still a landmark.
void LandmarkGraph::build_achievers() {
    for (const auto& a : task_.actions) {
        std::vector<FactId> pre = a.at_start.positive;
        pre.insert(pre.end(), a.over_all.positive.begin(), a.over_all.positive.end());
        Achiever base{sort_unique(pre), {}};
        for (const auto* e : {&a.start_effects, &a.end_effects}) {
            base.adds.insert(base.adds.end(), e->adds.begin(), e->adds.end());
            for (const auto& c : e->conditional) {
                if (c.condition.positive.empty()) {
                    base.adds.insert(base.adds.end(), c.adds.begin(), c.adds.end());
                    continue;
                }
                std::vector<FactId> both = pre;
                both.insert(both.end(), c.condition.positive.begin(), c.condition.positive.end());
                achievers_.push_back({sort_unique(std::move(both)), sort_unique(c.adds)});
            }
        }
        base.adds = sort_unique(std::move(base.adds));
        achievers_.push_back(std::move(base));
    }
    // A derived fact's rules achieve it: every plan makes their bodies true.
    for (const auto& a : task_.axioms) achievers_.push_back({sort_unique(a.body.positive), {a.head}});
    achievers_of_.resize(task_.facts.size());
    consumers_.resize(task_.facts.size());
    for (int a = 0; a < static_cast<int>(achievers_.size()); ++a) {
        for (FactId f : achievers_[a].adds) achievers_of_[f].push_back(a);
        for (FactId f : achievers_[a].preconditions) consumers_[f].push_back(a);
    }
}

// The achievers of a landmark that the delete relaxation can apply before
// it holds: reachability from the initial state with every achiever of it left out.
std::vector<int> LandmarkGraph::first_achievers(const std::vector<FactId>& landmark) const {
    std::vector<int> unmet(achievers_.size());
    for (size_t a = 0; a < achievers_.size(); ++a)
        unmet[a] = static_cast<int>(achievers_[a].preconditions.size());
    std::vector<char> reached(task_.facts.size(), 0), excluded(achievers_.size(), 0);
    for (FactId f : landmark)
        for (int a : achievers_of_[f]) excluded[a] = 1;
    std::vector<FactId> frontier;
    auto reach = [&](FactId g) {
        if (!std::exchange(reached[g], 1)) frontier.push_back(g);
    };
    for (FactId g : task_.initial_facts) reach(g);
    for (size_t a = 0; a < achievers_.size(); ++a)
        if (unmet[a] == 0 && !excluded[a])
            for (FactId g : achievers_[a].adds) reach(g);
    while (!frontier.empty()) {
        const FactId g = frontier.back();
        frontier.pop_back();
        for (int a : consumers_[g])
            if (--unmet[a] == 0 && !excluded[a])
                for (FactId h : achievers_[a].adds) reach(h);
    }
    std::vector<int> first;
    for (FactId f : landmark)
        for (int a : achievers_of_[f])
            if (unmet[a] == 0) first.push_back(a);
    return sort_unique(std::move(first));
}

int LandmarkGraph::landmark_of(const std::vector<FactId>& facts, std::vector<int>& open) {
    const auto [it, added] = by_facts_.emplace(facts, size());
    if (!added) return it->second;
    facts_.push_back(facts);
    parents_.emplace_back();
    is_goal_.push_back(0);
    open.push_back(it->second);
    return it->second;
}

// Whether `a` is an ancestor of `b` (or `b` itself): an ordering that would
// close a cycle is left out, since no landmark of a cycle could be reached.
bool LandmarkGraph::precedes(int a, int b) const {
    std::vector<int> stack{b};
    std::vector<char> seen(facts_.size(), 0);
    while (!stack.empty()) {
        const int l = stack.back();
        stack.pop_back();
        if (l == a) return true;
        if (std::exchange(seen[l], 1)) continue;
        stack.insert(stack.end(), parents_[l].begin(), parents_[l].end());
    }
    return false;
}

ReachedLandmarks LandmarkCount::initial(const temporal::TemporalState& init) const {
    ReachedLandmarks reached(graph_.size());
    for (int l = 0; l < graph_.size(); ++l)
        if (graph_.holds(l, init.facts)) reached.set(l);
    return reached;
}

ReachedLandmarks LandmarkCount::after(const ReachedLandmarks& before,
                                      const temporal::TemporalState& now) const {
    ReachedLandmarks reached = before;
    for (int l = 0; l < graph_.size(); ++l)
        if (!before.test(l) && graph_.holds(l, now.facts) && due(l, before)) reached.set(l);
    return reached;
}

int LandmarkCount::value(const ReachedLandmarks& reached, const temporal::TemporalState& now) const {
    int count = 0;
    for (int l = 0; l < graph_.size(); ++l) {
        if (!reached.test(l)) {
            ++count;
            continue;
        }
        if (graph_.holds(l, now.facts)) continue;
        const auto& children = graph_.children(l);
        const bool needed_again = graph_.is_goal(l) || std::any_of(children.begin(), children.end(),
                                                                   [&](int c) { return !reached.test(c); });
        count += needed_again;
    }
    return count;
}

bool LandmarkCount::due(int landmark, const ReachedLandmarks& reached) const {
    const auto& parents = graph_.parents(landmark);
    return std::all_of(parents.begin(), parents.end(), [&](int p) { return reached.test(p); });
}

}  // namespace plansim::heuristic
