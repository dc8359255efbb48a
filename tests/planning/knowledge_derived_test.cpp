// The knowledge base on PDDL 2.2 derived predicates and PDDL 3 soft goals and
// constraints: derived facts are answered as their rules give them and are
// read-only; soft goals are listed; constraints survive into the problem.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "planning/knowledge/knowledge_base.hpp"
#include "planning/pddl/parser.hpp"
#include "planning/pddl/printer.hpp"

namespace plansim::knowledge {
namespace {

const char* kGraph = R"(
(define (domain graph) (:requirements :derived-predicates :preferences :constraints)
  (:predicates (door ?a ?b) (reachable ?a ?b) (notified ?a))
  (:derived (reachable ?a ?b) (door ?a ?b))
  (:derived (reachable ?a ?b) (exists (?c) (and (door ?a ?c) (reachable ?c ?b)))))
)";

const char* kRooms = R"(
(define (problem rooms) (:domain graph) (:objects r1 r2 r3)
  (:init (door r1 r2) (door r2 r3))
  (:goal (and (notified r1) (preference all (notified r3))))
  (:constraints (always (reachable r1 r2))))
)";

KnowledgeBase make() {
    pddl::Domain d = pddl::parse_domain(kGraph, "graph.pddl");
    const pddl::Problem p = pddl::parse_problem(kRooms, "rooms.pddl", d);
    return KnowledgeBase(std::move(d), p);
}

bool listed(const std::vector<pddl::Atom>& facts, const std::string& text) {
    return std::any_of(facts.begin(), facts.end(),
                       [&](const pddl::Atom& a) { return pddl::to_pddl(a) == text; });
}

TEST(KnowledgeDerived, DerivedFactsAreAnsweredAsTheRulesGiveThem) {
    KnowledgeBase kb = make();
    EXPECT_TRUE(listed(kb.propositions("reachable"), "(reachable r1 r3)"));
    EXPECT_TRUE(kb.query_state(std::vector<std::string>{"(reachable r1 r3)"}).all_true);
    EXPECT_TRUE(kb.domain().is_derived("reachable"));
    EXPECT_FALSE(kb.state().holds({"reachable", {{"r1"}, {"r3"}}}));  // not stored
    kb.remove_fact("(door r2 r3)");
    EXPECT_FALSE(listed(kb.propositions("reachable"), "(reachable r1 r3)"));
    EXPECT_FALSE(kb.query_state(std::vector<std::string>{"(reachable r1 r3)"}).all_true);
}

TEST(KnowledgeDerived, AnUpdateToADerivedPredicateIsRefusedWithItsReason) {
    KnowledgeBase kb = make();
    const auto before = kb.revision();
    try {
        kb.add_fact("(reachable r3 r1)");
        FAIL() << "accepted";
    } catch (const KnowledgeError& e) {
        EXPECT_EQ(e.code(), KnowledgeError::Code::Invalid);
        EXPECT_NE(std::string(e.what()).find("derived predicate"), std::string::npos) << e.what();
    }
    EXPECT_THROW(kb.remove_fact("(reachable r1 r2)"), KnowledgeError);
    EXPECT_EQ(kb.revision(), before);
}

TEST(KnowledgeDerived, RulesThatNegateThemselvesAreRefusedAtLoad) {
    pddl::Domain d = pddl::parse_domain(
        "(define (domain l) (:predicates (p) (q)) (:derived (p) (not (q)))"
        " (:derived (q) (not (p))))",
        "l.pddl");
    EXPECT_THROW(KnowledgeBase{std::move(d)}, KnowledgeError);
}

TEST(KnowledgeSoftGoals, SoftGoalsAreListedAndNeverOpen) {
    const KnowledgeBase kb = make();
    std::vector<std::string> goals, open;
    for (const auto& g : kb.goals()) goals.push_back(pddl::to_pddl(g));
    for (const auto& g : kb.goals_open()) open.push_back(pddl::to_pddl(g));
    EXPECT_EQ(goals, (std::vector<std::string>{"(notified r1)", "(preference all (notified r3))"}));
    EXPECT_EQ(open, (std::vector<std::string>{"(notified r1)"}));
}

TEST(KnowledgeSoftGoals, TheProblemKeepsItsConstraints) {
    const KnowledgeBase kb = make();
    EXPECT_EQ(pddl::to_pddl(kb.problem().constraints), "(always (reachable r1 r2))");
}

// Removing an object removes the constraints that name it, as it removes its
// goals: the problem generated next must parse.
TEST(KnowledgeSoftGoals, RemovingAnObjectRemovesTheConstraintsThatNameIt) {
    pddl::Domain d = pddl::parse_domain(kGraph, "graph.pddl");
    const pddl::Problem p = pddl::parse_problem(R"(
(define (problem rooms) (:domain graph) (:objects r1 r2 r3)
  (:init (door r1 r2) (door r2 r3))
  (:goal (notified r1))
  (:constraints (and (always (reachable r1 r2)) (sometime (notified r3)))))
)",
                                                "rooms.pddl", d);
    KnowledgeBase kb(d, p);
    kb.remove_instance("r3");
    EXPECT_EQ(pddl::to_pddl(kb.problem().constraints), "(and (always (reachable r1 r2)))");
    EXPECT_NO_THROW(pddl::parse_problem(pddl::to_pddl(kb.problem()), "generated.pddl", d));
    kb.remove_instance("r2");
    EXPECT_EQ(pddl::to_pddl(kb.problem().constraints), "(and)");
}

}  // namespace
}  // namespace plansim::knowledge
