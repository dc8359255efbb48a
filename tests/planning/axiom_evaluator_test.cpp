// Derived facts in search states: the least fixpoint of the ground axioms,
// layer by layer, recomputed after every happening, so that a derived fact
// is never stale (a door closed takes back every room reached through it).
#include <gtest/gtest.h>

#include <string>

#include "planning/grounding/grounder.hpp"
#include "planning/pddl/model.hpp"
#include "planning/temporal/temporal_state.hpp"

namespace {

using namespace plansim;

// Rooms reachable through open doors (a transitive closure), and a room
// that is `cut-off` (negation of a derived fact: a higher layer).
constexpr const char* kDoors = R"(
(define (domain doors) (:requirements :derived-predicates :negative-preconditions)
  (:predicates (door ?a ?b) (at ?a) (reachable ?a ?b) (cut-off ?a) (room ?a))
  (:derived (reachable ?a ?b) (door ?a ?b))
  (:derived (reachable ?a ?b) (exists (?c) (and (door ?a ?c) (reachable ?c ?b))))
  (:derived (cut-off ?b) (and (room ?b) (not (exists (?a) (and (at ?a) (reachable ?a ?b))))))
  (:action close :parameters (?a ?b) :precondition (door ?a ?b) :effect (not (door ?a ?b))))
)";

constexpr const char* kChain = R"(
(define (problem chain) (:domain doors) (:objects r0 r1 r2 r3 r4)
  (:init (at r0) (room r0) (room r1) (room r2) (room r3) (room r4)
         (door r0 r1) (door r1 r2) (door r2 r3) (door r3 r4))
  (:goal (cut-off r4)))
)";

struct Ground {
    pddl::Model model;
    grounding::Task task;
};

Ground ground(const std::string& domain, const std::string& problem) {
    pddl::Model m = pddl::load_model(domain, "domain.pddl", problem, "problem.pddl");
    grounding::Task t = grounding::ground(m.domain, m.problem);
    return {std::move(m), std::move(t)};
}

bool holds(const grounding::Task& task, const temporal::TemporalState& s, const std::string& text) {
    for (size_t f = 0; f < task.facts.size(); ++f)
        if (task.fact_text(static_cast<grounding::FactId>(f)) == text)
            return s.facts.test(static_cast<int>(f));
    return false;  // no such fact: never true
}

int action(const grounding::Task& task, const std::string& text) {
    for (size_t i = 0; i < task.actions.size(); ++i)
        if (task.actions[i].text() == text) return static_cast<int>(i);
    ADD_FAILURE() << "no action " << text;
    return 0;
}

TEST(AxiomEvaluator, TheInitialStateHoldsTheTransitiveClosure) {
    const Ground g = ground(kDoors, kChain);
    ASSERT_FALSE(g.task.axioms.empty());
    temporal::SnapApplier applier(g.task);
    const temporal::TemporalState s = applier.initial_state();
    EXPECT_TRUE(holds(g.task, s, "(reachable r0 r4)"));
    EXPECT_TRUE(holds(g.task, s, "(reachable r2 r4)"));
    EXPECT_FALSE(holds(g.task, s, "(reachable r4 r0)"));
    EXPECT_FALSE(holds(g.task, s, "(cut-off r4)"));
    EXPECT_TRUE(holds(g.task, s, "(cut-off r0)"));  // nothing leads back to where the robot is
}

TEST(AxiomEvaluator, AHappeningTakesBackWhatNoLongerFollows) {
    const Ground g = ground(kDoors, kChain);
    temporal::SnapApplier applier(g.task);
    const auto next = applier.apply(applier.initial_state(),
                                    {temporal::SnapKind::Instant, action(g.task, "(close r2 r3)")});
    ASSERT_TRUE(next);
    EXPECT_TRUE(holds(g.task, *next, "(reachable r0 r2)"));
    EXPECT_FALSE(holds(g.task, *next, "(reachable r0 r3)"));
    EXPECT_FALSE(holds(g.task, *next, "(reachable r0 r4)"));
    EXPECT_TRUE(holds(g.task, *next, "(reachable r3 r4)"));
    // The higher layer sees the lower one complete: r3 and r4 are cut off now.
    EXPECT_TRUE(holds(g.task, *next, "(cut-off r3)"));
    EXPECT_TRUE(holds(g.task, *next, "(cut-off r4)"));
    EXPECT_FALSE(holds(g.task, *next, "(cut-off r2)"));
    EXPECT_TRUE(applier.is_goal(*next));
}

// The validator drops derived atoms a problem writes in :init; so does the
// planner, whether or not a rule could give them.
TEST(AxiomEvaluator, ADerivedAtomWrittenInTheInitialStateIsLeftToTheRules) {
    std::string problem = kChain;
    problem.replace(problem.find("(door r0 r1)"), 0, "(reachable r4 r0) (cut-off r4) ");
    const Ground g = ground(kDoors, problem);
    temporal::SnapApplier applier(g.task);
    const temporal::TemporalState s = applier.initial_state();
    EXPECT_FALSE(holds(g.task, s, "(reachable r4 r0)"));
    EXPECT_FALSE(holds(g.task, s, "(cut-off r4)"));  // the rules say r4 is reached
}

TEST(AxiomEvaluator, ANegatedDerivedFactSitsInAHigherLayer) {
    const Ground g = ground(kDoors, kChain);
    int reachable_layer = -1, cut_off_layer = -1;
    for (const auto& a : g.task.axioms)
        (g.task.facts[a.head].name == "reachable" ? reachable_layer : cut_off_layer) = a.layer;
    EXPECT_LT(reachable_layer, cut_off_layer);
}

TEST(AxiomEvaluator, ARuleMayCompareNumbers) {
    const Ground g = ground(R"(
(define (domain tank) (:requirements :derived-predicates :fluents)
  (:predicates (full))
  (:functions (level))
  (:derived (full) (>= (level) 10))
  (:action fill :parameters () :effect (increase (level) 4)))
)",
                            "(define (problem p) (:domain tank) (:init (= (level) 0)) (:goal (full)))");
    temporal::SnapApplier applier(g.task);
    temporal::TemporalState s = applier.initial_state();
    const temporal::Snap fill{temporal::SnapKind::Instant, action(g.task, "(fill)")};
    for (int i = 0; i < 2; ++i) {
        EXPECT_FALSE(holds(g.task, s, "(full)"));
        s = *applier.apply(s, fill);
    }
    EXPECT_FALSE(holds(g.task, s, "(full)"));  // 8
    s = *applier.apply(s, fill);
    EXPECT_TRUE(holds(g.task, s, "(full)"));  // 12
}

}  // namespace
