// Landmarks of small ground tasks, where what every plan must do can be
// listed by hand: a parcel two trucks can carry must be in one of them
// (a disjunctive landmark) before it is at its goal, and the count falls as
// a plan reaches them, and rises when a reached goal is undone.
#include "planning/heuristic/landmarks.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "planning/grounding/grounder.hpp"
#include "planning/pddl/model.hpp"
#include "planning/temporal/temporal_state.hpp"

namespace {

using namespace plansim;

constexpr const char* kTrucksDomain = R"(
(define (domain trucks)
  (:requirements :typing)
  (:types parcel truck place)
  (:predicates (at ?x - parcel ?p - place) (truck-at ?t - truck ?p - place) (in ?x - parcel ?t - truck))
  (:action load
    :parameters (?x - parcel ?t - truck ?p - place)
    :precondition (and (at ?x ?p) (truck-at ?t ?p))
    :effect (and (in ?x ?t) (not (at ?x ?p))))
  (:action unload
    :parameters (?x - parcel ?t - truck ?p - place)
    :precondition (and (in ?x ?t) (truck-at ?t ?p))
    :effect (and (at ?x ?p) (not (in ?x ?t))))
  (:action drive
    :parameters (?t - truck ?from ?to - place)
    :precondition (truck-at ?t ?from)
    :effect (and (truck-at ?t ?to) (not (truck-at ?t ?from)))))
)";

constexpr const char* kTwoTrucks = R"(
(define (problem two-trucks) (:domain trucks)
  (:objects p - parcel t1 t2 - truck a b c - place)
  (:init (at p a) (truck-at t1 a) (truck-at t2 b))
  (:goal (at p c))))";

struct Ground {
    grounding::Task task;
    std::vector<std::vector<std::string>> landmarks;  // each landmark's facts, as text
};

Ground ground(const char* problem) {
    const pddl::Model m = pddl::load_model(kTrucksDomain, "domain.pddl", problem, "problem.pddl");
    return {grounding::ground(m.domain, m.problem), {}};
}

std::vector<std::string> texts(const grounding::Task& task, const std::vector<grounding::FactId>& facts) {
    std::vector<std::string> out;
    for (auto f : facts) out.push_back(task.fact_text(f));
    std::sort(out.begin(), out.end());
    return out;
}

int find(const grounding::Task& task, const heuristic::LandmarkGraph& g,
         const std::vector<std::string>& facts) {
    for (int l = 0; l < g.size(); ++l)
        if (texts(task, g.facts(l)) == facts) return l;
    return -1;
}

int action(const grounding::Task& task, const std::string& text) {
    for (size_t a = 0; a < task.actions.size(); ++a)
        if (task.actions[a].text() == text) return static_cast<int>(a);
    return -1;
}

TEST(Landmarks, AParcelTwoTrucksCanCarryIsInOneOfThemBeforeItArrives) {
    const Ground g = ground(kTwoTrucks);
    const heuristic::LandmarkGraph graph(g.task);
    const int goal = find(g.task, graph, {"(at p c)"});
    const int in_a_truck = find(g.task, graph, {"(in p t1)", "(in p t2)"});
    const int truck_at_c = find(g.task, graph, {"(truck-at t1 c)", "(truck-at t2 c)"});
    ASSERT_GE(goal, 0);
    ASSERT_GE(in_a_truck, 0);
    ASSERT_GE(truck_at_c, 0);
    EXPECT_TRUE(graph.is_goal(goal));
    const auto& before_goal = graph.parents(goal);
    EXPECT_NE(std::find(before_goal.begin(), before_goal.end(), in_a_truck), before_goal.end());
    EXPECT_NE(std::find(before_goal.begin(), before_goal.end(), truck_at_c), before_goal.end());
    // Neither truck needs to be anywhere in particular first: t1 is at a already.
    EXPECT_EQ(find(g.task, graph, {"(truck-at t1 a)", "(truck-at t2 a)"}), -1);
}

TEST(Landmarks, TheCountFallsAlongAPlanAndRisesWhenAReachedGoalIsUndone) {
    const Ground g = ground(R"(
(define (problem there-and-back) (:domain trucks)
  (:objects p - parcel t1 - truck a c - place)
  (:init (at p a) (truck-at t1 a))
  (:goal (at p c))))");
    const heuristic::LandmarkGraph graph(g.task);
    const heuristic::LandmarkCount count(graph);
    temporal::SnapApplier applier(g.task);
    temporal::TemporalState s = applier.initial_state();
    heuristic::ReachedLandmarks reached = count.initial(s);
    // (at p c), (in p t1), (truck-at t1 c) are still to come.
    EXPECT_EQ(count.value(reached, s), 3);
    std::vector<int> values;
    for (const char* step : {"(load p t1 a)", "(drive t1 a c)", "(unload p t1 c)", "(load p t1 c)"}) {
        const int a = action(g.task, step);
        ASSERT_GE(a, 0) << step;
        auto next = applier.apply(s, {temporal::SnapKind::Instant, a});
        ASSERT_TRUE(next) << step;
        s = std::move(*next);
        reached = count.after(reached, s);
        values.push_back(count.value(reached, s));
    }
    EXPECT_EQ(values, (std::vector<int>{2, 1, 0, 1}));
}

}  // namespace
