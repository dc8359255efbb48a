// The relaxed-plan heuristic on small ground tasks, where its value can be
// counted by hand: conditional effects are achievers only through their
// conditions (FF's treatment), a snap counts once however many of its
// effects the relaxed plan uses, and a fluent that only feeds another read
// one still widens.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "planning/grounding/grounder.hpp"
#include "planning/heuristic/relaxed_plan.hpp"
#include "planning/pddl/model.hpp"
#include "planning/temporal/temporal_state.hpp"

namespace {

using namespace plansim;

// A truck that carries whatever is in it, as IPC's logistics ADL moves
// parcels: by a conditional effect of the drive, not by an unload.
constexpr const char* kCarryDomain = R"(
(define (domain carry)
  (:requirements :typing :conditional-effects)
  (:types parcel place)
  (:predicates (at ?x - parcel ?p - place) (truck-at ?p - place) (in ?x - parcel))
  (:action load
    :parameters (?x - parcel ?p - place)
    :precondition (and (at ?x ?p) (truck-at ?p))
    :effect (in ?x))
  (:action drive
    :parameters (?from ?to - place)
    :precondition (truck-at ?from)
    :effect (and (truck-at ?to) (not (truck-at ?from))
                 (forall (?x - parcel) (when (in ?x) (and (at ?x ?to) (not (at ?x ?from))))))))
)";

struct Evaluated {
    grounding::Task task;
    heuristic::Evaluation initial;
};

Evaluated evaluate_initial(const std::string& domain, const std::string& problem) {
    const pddl::Model m = pddl::load_model(domain, "domain.pddl", problem, "problem.pddl");
    Evaluated out{grounding::ground(m.domain, m.problem), {}};
    const temporal::SnapApplier applier(out.task);
    heuristic::RelaxedPlanHeuristic h(out.task);
    h.set_time_aware(false);
    out.initial = h.evaluate(applier.initial_state());
    return out;
}

std::vector<std::string> helpful_names(const Evaluated& e) {
    std::vector<std::string> out;
    for (const auto& snap : e.initial.helpful) out.push_back(e.task.actions[snap.index].text());
    std::sort(out.begin(), out.end());
    return out;
}

TEST(RelaxedPlanHeuristic, AConditionalEffectAchievesOnlyThroughItsCondition) {
    const Evaluated e = evaluate_initial(kCarryDomain, R"(
(define (problem one) (:domain carry)
  (:objects p1 - parcel a b - place)
  (:init (at p1 a) (truck-at a))
  (:goal (at p1 b))))");
    // Load, then drive: the drive alone carries nothing. Counting its
    // conditional effect as unconditional gave 1, and "drive" as the only
    // helpful action.
    EXPECT_EQ(e.initial.value, 2);
    EXPECT_EQ(helpful_names(e), (std::vector<std::string>{"(load p1 a)"}));
}

TEST(RelaxedPlanHeuristic, ASnapCountsOnceForAllTheEffectsItServes) {
    const Evaluated e = evaluate_initial(kCarryDomain, R"(
(define (problem two) (:domain carry)
  (:objects p1 p2 - parcel a b - place)
  (:init (at p1 a) (at p2 a) (in p1) (in p2) (truck-at a))
  (:goal (and (at p1 b) (at p2 b)))))");
    // One drive moves both parcels: two conditional effects, one action.
    EXPECT_EQ(e.initial.value, 1);
    EXPECT_EQ(helpful_names(e), (std::vector<std::string>{"(drive a b)"}));
}

TEST(RelaxedPlanHeuristic, AFluentThatFeedsAReadOneStillWidens) {
    // fuel is read by the goal; rate only by the effect that raises fuel. A
    // heuristic that dropped every effect on a fluent no condition names
    // would never raise rate; one that applied "fill" once, before
    // "open-valve" raised rate, would never raise fuel. Either calls the
    // goal unreachable.
    const Evaluated e = evaluate_initial(R"(
(define (domain pump)
  (:requirements :numeric-fluents)
  (:functions (fuel) (rate) (total-cost))
  (:action fill :parameters () :precondition ()
    :effect (and (increase (fuel) (rate)) (increase (total-cost) 1)))
  (:action open-valve :parameters () :precondition ()
    :effect (and (increase (rate) 1) (increase (total-cost) 1))))
)",
                                         R"(
(define (problem fill-up) (:domain pump)
  (:init (= (fuel) 0) (= (rate) 0) (= (total-cost) 0))
  (:goal (>= (fuel) 5))
  (:metric minimize (total-cost))))");
    EXPECT_NE(e.initial.value, heuristic::kDeadEnd);
}

}  // namespace
