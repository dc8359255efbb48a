// The PDDL 2.1 parser, feature by feature, on small inline domains and problems.
#include "planning/pddl/parser.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "planning/pddl/error.hpp"
#include "planning/pddl/printer.hpp"

namespace plansim::pddl {
namespace {

using Kind = Condition::Kind;
using EKind = Effect::Kind;
using NKind = NumericExpr::Kind;

// The seed paper's domain, as written there.
const char* kTurtlebot = R"(
(define (domain turtlebot)
  (:requirements :strips :typing :fluents :disjunctive-preconditions :durative-actions)
  (:types waypoint robot)
  (:predicates (robot_at ?v - robot ?wp - waypoint) (connected ?from ?to - waypoint)
               (visited ?wp - waypoint) (notified ?wp - waypoint))
  (:durative-action goto_waypoint :parameters (?v - robot ?from ?to - waypoint)
    :duration (= ?duration 10)
    :condition (and (at start (robot_at ?v ?from)))
    :effect (and (at end (visited ?to)) (at start (not (robot_at ?v ?from))) (at end (robot_at ?v ?to))))
  (:durative-action notify_waypoint :parameters (?m - robot ?loc - waypoint)
    :duration (= ?duration 20)
    :condition (and (at start (visited ?loc)) (at start (robot_at ?m ?loc)))
    :effect (and (at end (notified ?loc)) (at end (robot_at ?m ?loc)))))
)";

Domain domain(const std::string& text) { return parse_domain(text, "test.pddl"); }

// A domain with one instant action whose precondition and effect are given.
Domain with_action(const std::string& pre, const std::string& eff, const std::string& extra = "") {
    return domain(R"(
(define (domain d) (:requirements :adl :fluents)
  (:types robot place - object)
  (:constants home - place)
  (:predicates (at ?r - robot ?p - place) (free ?p - place) (busy))
  (:functions (fuel ?r - robot) (cost) - number)
  )" + extra + R"(
  (:action act :parameters (?r - robot ?p ?q - place)
    :precondition )" +
                  pre + R"(
    :effect )" + eff +
                  "))");
}

const Action& the_action(const Domain& d) { return d.actions.at(0); }

TEST(Parser, ReadsTheSeedPapersDomain) {
    const Domain d = domain(kTurtlebot);
    EXPECT_EQ(d.name, "turtlebot");
    EXPECT_EQ(d.requirements, (std::vector<Name>{"strips", "typing", "fluents", "disjunctive-preconditions",
                                                 "durative-actions"}));
    ASSERT_EQ(d.types.size(), 2u);
    EXPECT_EQ(d.types[0], (TypeDecl{"waypoint", {"object"}}));
    ASSERT_EQ(d.predicates.size(), 4u);
    EXPECT_EQ(d.predicates[1].parameters,
              (std::vector<TypedName>{{"?from", {"waypoint"}}, {"?to", {"waypoint"}}}));
    ASSERT_EQ(d.durative_actions.size(), 2u);
    const DurativeAction& go = d.durative_actions[0];
    EXPECT_EQ(go.name, "goto_waypoint");
    EXPECT_EQ(go.location.line, 7);
    ASSERT_EQ(go.duration.size(), 1u);
    EXPECT_EQ(go.duration[0].comparison, Comparison::Equal);
    EXPECT_EQ(go.duration[0].value, NumericExpr::number(10));
    EXPECT_FALSE(go.duration[0].time.has_value());
    ASSERT_EQ(go.condition.kind, Kind::And);
    const Condition& at_start = go.condition.children.at(0);
    EXPECT_EQ(at_start.kind, Kind::Timed);
    EXPECT_EQ(at_start.time, TimeSpec::AtStart);
    EXPECT_EQ(at_start.children.at(0).atom, (Atom{"robot_at", {{"?v"}, {"?from"}}}));
    const Effect& del = go.effect.children.at(1);
    EXPECT_EQ(del.kind, EKind::Timed);
    EXPECT_EQ(del.children.at(0).kind, EKind::Delete);
    EXPECT_EQ(go.effect.children.at(2).time, TimeSpec::AtEnd);
    EXPECT_EQ(d.file, "test.pddl");
}

TEST(Parser, NamesAreCaseInsensitive) {
    const Domain d = domain(R"(
(DEFINE (DOMAIN Mixed) (:REQUIREMENTS :STRIPS :Typing)
  (:Types Robot)
  (:Predicates (At ?R - ROBOT))
  (:Action Go :Parameters (?X - robot) :Precondition (AT ?x) :Effect (NOT (at ?X))))
)");
    EXPECT_EQ(d.name, "mixed");
    EXPECT_EQ(d.requirements, (std::vector<Name>{"strips", "typing"}));
    EXPECT_EQ(d.types.at(0).name, "robot");
    EXPECT_EQ(d.predicates.at(0).parameters.at(0), (TypedName{"?r", {"robot"}}));
    EXPECT_EQ(the_action(d).precondition.atom, (Atom{"at", {{"?x"}}}));
    EXPECT_EQ(the_action(d).effect.atom, (Atom{"at", {{"?x"}}}));
}

TEST(Parser, TypeHierarchyWithEitherAndImplicitSupertypes) {
    const Domain d = domain(R"(
(define (domain t) (:requirements :typing)
  (:types truck car - vehicle vehicle - thing box - object
          hybrid - (either car boat) boat)
  (:constants depot - (either thing box))
  (:predicates (in ?x - (either box thing) ?v - vehicle)))
)");
    // "thing" is named only as a supertype: declared by that use, after the listed types.
    ASSERT_EQ(d.types.size(), 7u);
    EXPECT_EQ(d.types[0], (TypeDecl{"truck", {"vehicle"}}));
    EXPECT_EQ(d.types[2], (TypeDecl{"vehicle", {"thing"}}));
    EXPECT_EQ(d.types[3], (TypeDecl{"box", {"object"}}));
    EXPECT_EQ(d.types[4], (TypeDecl{"hybrid", {"car", "boat"}}));
    EXPECT_EQ(d.types[6], (TypeDecl{"thing", {"object"}}));
    EXPECT_TRUE(d.is_subtype("truck", "thing"));
    EXPECT_TRUE(d.is_subtype("hybrid", "vehicle"));
    EXPECT_FALSE(d.is_subtype("boat", "vehicle"));
    EXPECT_EQ(d.constants.at(0), (TypedName{"depot", {"thing", "box"}}));
    EXPECT_EQ(d.predicates.at(0).parameters.at(0).types, (std::vector<Name>{"box", "thing"}));
}

TEST(Parser, ObjectTypeIsImplicitAndMayBeNamed) {
    const Domain d = domain(R"(
(define (domain t) (:types object a - object b)
  (:predicates (p ?x ?y - object ?z)))
)");
    EXPECT_EQ(d.types, (std::vector<TypeDecl>{{"a", {"object"}}, {"b", {"object"}}}));
    for (const TypedName& p : d.predicates.at(0).parameters) EXPECT_EQ(p.types, std::vector<Name>{"object"});
}

TEST(Parser, NegativeAndDisjunctivePreconditions) {
    const Domain d =
        with_action("(and (not (free ?p)) (or (at ?r ?p) (busy)) (imply (busy) (free ?q)))", "()");
    const Condition& pre = the_action(d).precondition;
    ASSERT_EQ(pre.children.size(), 3u);
    EXPECT_EQ(pre.children[0].kind, Kind::Not);
    EXPECT_EQ(pre.children[0].children.at(0).atom, (Atom{"free", {{"?p"}}}));
    EXPECT_EQ(pre.children[1].kind, Kind::Or);
    EXPECT_EQ(pre.children[1].children.at(1).atom, (Atom{"busy", {}}));
    EXPECT_EQ(pre.children[2].kind, Kind::Imply);
    EXPECT_EQ(pre.children[2].children.size(), 2u);
    EXPECT_TRUE(the_action(d).effect.children.empty());
}

TEST(Parser, EqualityBetweenTermsAndBetweenNumbers) {
    const Domain d = with_action(
        "(and (= ?p ?q) (not (= ?p home)) (= (fuel ?r) 3) (= 2 (cost)) (< (fuel ?r) (cost)))", "()");
    const Condition& pre = the_action(d).precondition;
    EXPECT_EQ(pre.children[0].kind, Kind::Equality);
    EXPECT_EQ(pre.children[0].atom.args, (std::vector<Term>{{"?p"}, {"?q"}}));
    EXPECT_EQ(pre.children[1].children.at(0).kind, Kind::Equality);
    EXPECT_EQ(pre.children[1].children.at(0).atom.args.at(1), Term{"home"});
    EXPECT_EQ(pre.children[2].kind, Kind::Compare);
    EXPECT_EQ(pre.children[2].comparison, Comparison::Equal);
    EXPECT_EQ(pre.children[2].operands.at(0), NumericExpr::fluent({"fuel", {{"?r"}}}));
    EXPECT_EQ(pre.children[2].operands.at(1), NumericExpr::number(3));
    EXPECT_EQ(pre.children[3].kind, Kind::Compare);
    EXPECT_EQ(pre.children[4].comparison, Comparison::Less);
}

TEST(Parser, QuantifiersBindTheirVariables) {
    const Domain d = with_action(
        "(and (exists (?o - robot) (at ?o ?p)) (forall (?x ?y - place) (imply (free ?x) (free ?y))))",
        "(and (forall (?x - place) (when (free ?x) (not (free ?x)))) (when (busy) (at ?r home)))");
    const Action& a = the_action(d);
    const Condition& ex = a.precondition.children.at(0);
    EXPECT_EQ(ex.kind, Kind::Exists);
    EXPECT_EQ(ex.variables, (std::vector<TypedName>{{"?o", {"robot"}}}));
    EXPECT_EQ(a.precondition.children.at(1).kind, Kind::Forall);
    EXPECT_EQ(a.precondition.children.at(1).variables.size(), 2u);
    const Effect& fa = a.effect.children.at(0);
    EXPECT_EQ(fa.kind, EKind::Forall);
    EXPECT_EQ(fa.children.at(0).kind, EKind::When);
    EXPECT_EQ(fa.children.at(0).condition.at(0).atom, (Atom{"free", {{"?x"}}}));
    EXPECT_EQ(fa.children.at(0).children.at(0).kind, EKind::Delete);
    EXPECT_EQ(a.effect.children.at(1).children.at(0).atom, (Atom{"at", {{"?r"}, {"home"}}}));
}

TEST(Parser, NumericEffectsAndExpressions) {
    const Domain d = with_action(
        "(>= (fuel ?r) (+ 1 (cost) 2 3))",
        "(and (assign (fuel ?r) (- 5)) (increase (cost) (* 2 (fuel ?r) 3)) (decrease (fuel ?r) (- 7 (cost)))"
        " (scale-up (cost) (/ (fuel ?r) 2)) (scale-down (fuel ?r) 2))");
    const Action& a = the_action(d);
    // (+ 1 (cost) 2 3) folds left into (+ (+ (+ 1 (cost)) 2) 3).
    const NumericExpr& sum = a.precondition.operands.at(1);
    ASSERT_EQ(sum.kind, NKind::Add);
    EXPECT_EQ(sum.children.at(1), NumericExpr::number(3));
    const NumericExpr& inner = sum.children.at(0).children.at(0);
    EXPECT_EQ(inner.kind, NKind::Add);
    EXPECT_EQ(inner.children.at(0), NumericExpr::number(1));
    EXPECT_EQ(inner.children.at(1), NumericExpr::fluent({"cost", {}}));
    const std::vector<Effect>& e = a.effect.children;
    EXPECT_EQ(e.at(0).op, AssignOp::Assign);
    EXPECT_EQ(e.at(0).value.at(0).kind, NKind::Negate);
    EXPECT_EQ(e.at(1).op, AssignOp::Increase);
    EXPECT_EQ(e.at(1).target, (Atom{"cost", {}}));
    EXPECT_EQ(e.at(1).value.at(0).kind, NKind::Multiply);
    EXPECT_EQ(e.at(2).value.at(0).kind, NKind::Subtract);
    EXPECT_EQ(e.at(3).op, AssignOp::ScaleUp);
    EXPECT_EQ(e.at(3).value.at(0).kind, NKind::Divide);
    EXPECT_EQ(e.at(4).op, AssignOp::ScaleDown);
    EXPECT_EQ(d.functions.at(1), (FunctionDecl{"cost", {}, "number"}));
}

TEST(Parser, EmptyAndMissingPreconditions) {
    for (const std::string pre : {"()", "(and)"}) {
        const Domain d = with_action(pre, "(busy)");
        EXPECT_TRUE(the_action(d).precondition.is_true()) << pre;
    }
    const Domain d = domain(R"((define (domain d) (:predicates (p))
        (:action a :parameters () :effect (p)) (:action b :precondition () :effect ())))");
    EXPECT_TRUE(d.actions.at(0).precondition.is_true());
    EXPECT_TRUE(d.actions.at(0).parameters.empty());
    EXPECT_TRUE(d.actions.at(1).effect.children.empty());
}

// A durative domain whose action is given.
Domain with_durative(const std::string& action) {
    return domain(R"(
(define (domain dd) (:requirements :durative-actions :fluents :conditional-effects :typing)
  (:types robot place)
  (:predicates (at ?r - robot ?p - place) (lit ?p - place) (busy ?r - robot))
  (:functions (dist ?a ?b - place) (speed ?r - robot) (energy ?r - robot))
  (:durative-action )" +
                  action + "))");
}

TEST(Parser, DurativeConditionsInsideAndAndForall) {
    const Domain d = with_durative(R"(move :parameters (?r - robot ?a ?b - place)
    :duration (= ?duration (/ (dist ?a ?b) (speed ?r)))
    :condition (and (at start (at ?r ?a)) (over all (not (busy ?r)))
                    (forall (?p - place) (at end (lit ?p)))
                    (at start (and (lit ?a) (>= (energy ?r) (* 2 (dist ?a ?b))))))
    :effect (and (at start (not (at ?r ?a))) (at end (at ?r ?b))
                 (forall (?p - place) (at end (lit ?p)))
                 (at end (decrease (energy ?r) (* ?duration 2)))))");
    const DurativeAction& a = d.durative_actions.at(0);
    EXPECT_EQ(a.duration.at(0).value.kind, NKind::Divide);
    const std::vector<Condition>& c = a.condition.children;
    EXPECT_EQ(c.at(1).time, TimeSpec::OverAll);
    EXPECT_EQ(c.at(1).children.at(0).kind, Kind::Not);
    EXPECT_EQ(c.at(2).kind, Kind::Forall);
    EXPECT_EQ(c.at(2).children.at(0).time, TimeSpec::AtEnd);
    EXPECT_EQ(c.at(3).children.at(0).kind, Kind::And);
    const Effect& dec = a.effect.children.at(3).children.at(0);
    EXPECT_EQ(dec.op, AssignOp::Decrease);
    EXPECT_EQ(dec.value.at(0).children.at(0).kind, NKind::Duration);
    EXPECT_EQ(a.effect.children.at(2).kind, EKind::Forall);
}

TEST(Parser, ConditionalDurativeEffects) {
    const Domain d = with_durative(R"(look :parameters (?r - robot ?p - place) :duration (= ?duration 1)
    :condition (over all (at ?r ?p))
    :effect (and (when (at start (lit ?p)) (at end (busy ?r)))
                 (when (and (at start (busy ?r)) (over all (lit ?p)))
                       (and (at start (not (busy ?r))) (at end (lit ?p))))
                 (at end (when (lit ?p) (not (lit ?p))))))");
    const DurativeAction& a = d.durative_actions.at(0);
    EXPECT_EQ(a.condition.kind, Kind::Timed);
    const Effect& w = a.effect.children.at(0);
    ASSERT_EQ(w.kind, EKind::When);
    EXPECT_EQ(w.condition.at(0).kind, Kind::Timed);
    EXPECT_EQ(w.condition.at(0).time, TimeSpec::AtStart);
    EXPECT_EQ(w.children.at(0).kind, EKind::Timed);
    EXPECT_EQ(w.children.at(0).time, TimeSpec::AtEnd);
    EXPECT_EQ(a.effect.children.at(1).condition.at(0).children.at(1).time, TimeSpec::OverAll);
    const Effect& inner = a.effect.children.at(2);
    EXPECT_EQ(inner.kind, EKind::Timed);
    EXPECT_EQ(inner.children.at(0).kind, EKind::When);
}

TEST(Parser, DurationInequalities) {
    const auto durations = [](const std::string& spec) {
        return with_durative("wait :parameters (?r - robot) :duration " + spec +
                             " :condition () :effect (at end (busy ?r))")
            .durative_actions.at(0)
            .duration;
    };
    const std::vector<DurationConstraint> both =
        durations("(and (>= ?duration 2) (<= ?duration (energy ?r)))");
    ASSERT_EQ(both.size(), 2u);
    EXPECT_EQ(both[0].comparison, Comparison::GreaterEqual);
    EXPECT_EQ(both[1].comparison, Comparison::LessEqual);
    EXPECT_EQ(both[1].value, NumericExpr::fluent({"energy", {{"?r"}}}));
    const std::vector<DurationConstraint> timed =
        durations("(and (at start (<= ?duration 10)) (at end (= ?duration 4)))");
    EXPECT_EQ(timed.at(0).time, TimeSpec::AtStart);
    EXPECT_EQ(timed.at(1).time, TimeSpec::AtEnd);
    EXPECT_TRUE(durations("()").empty());
}

TEST(Parser, ProblemWithObjectsInitFluentsTimedLiteralsGoalAndMetric) {
    const Domain d = domain(R"(
(define (domain tr) (:requirements :typing :fluents :timed-initial-literals)
  (:types robot place) (:constants base - place)
  (:predicates (at ?r - robot ?p - place) (open ?p - place))
  (:functions (fuel ?r - robot) (used)))
)");
    const Problem p = parse_problem(R"(
(define (problem p1) (:domain TR) (:requirements :timed-initial-literals)
  (:objects r1 r2 - robot a b - place)
  (:init (at r1 base) (= (fuel r1) 10.5) (= (fuel r2) -2) (= (used) 0)
         (at 10.5 (open a)) (at 20 (not (open a))))
  (:goal (and (at r1 a) (forall (?r - robot) (not (at ?r b)))))
  (:metric maximize (- (+ (* 2 (total-time)) (used)) (fuel r1))))
)",
                                    "p1.pddl", d);
    EXPECT_EQ(p.name, "p1");
    EXPECT_EQ(p.domain_name, "tr");
    EXPECT_EQ(p.requirements, std::vector<Name>{"timed-initial-literals"});
    EXPECT_EQ(p.objects.at(3), (TypedName{"b", {"place"}}));
    EXPECT_EQ(p.init, (std::vector<Atom>{{"at", {{"r1"}, {"base"}}}}));
    EXPECT_EQ(p.init_fluents.at(0), (FluentValue{{"fuel", {{"r1"}}}, 10.5}));
    EXPECT_EQ(p.init_fluents.at(1).value, -2);
    EXPECT_EQ(p.timed_literals.at(0), (TimedLiteral{10.5, {"open", {{"a"}}}, true}));
    EXPECT_EQ(p.timed_literals.at(1), (TimedLiteral{20, {"open", {{"a"}}}, false}));
    EXPECT_EQ(p.goal.children.at(1).kind, Kind::Forall);
    ASSERT_TRUE(p.metric.has_value());
    EXPECT_FALSE(p.metric->minimize);
    const NumericExpr& time = p.metric->expression.children.at(0).children.at(0).children.at(1);
    EXPECT_EQ(time, NumericExpr::fluent({"total-time", {}}));
    EXPECT_EQ(p.file, "p1.pddl");
}

TEST(Parser, PredicateNamedAtBesideTimedForms) {
    // tiny-robot's (at ?r ?l) predicate: (at r1 a) is a fact, (at 5 (at r1 b)) a timed literal.
    const Domain d = domain(R"(
(define (domain tiny) (:requirements :typing :durative-actions)
  (:types robot location) (:predicates (at ?r - robot ?l - location))
  (:durative-action go :parameters (?r - robot ?a ?b - location) :duration (= ?duration 1)
    :condition (at start (at ?r ?a)) :effect (and (at start (not (at ?r ?a))) (at end (at ?r ?b)))))
)");
    const Problem p = parse_problem(R"((define (problem q) (:domain tiny)
        (:objects r1 - robot a b - location) (:init (at r1 a) (at 5 (at r1 b))) (:goal (at r1 b))))",
                                    "q", d);
    EXPECT_EQ(p.init.at(0), (Atom{"at", {{"r1"}, {"a"}}}));
    EXPECT_EQ(p.timed_literals.at(0).atom, (Atom{"at", {{"r1"}, {"b"}}}));
    EXPECT_EQ(p.goal.atom, (Atom{"at", {{"r1"}, {"b"}}}));
    EXPECT_EQ(d.durative_actions.at(0).condition.children.at(0).atom.name, "at");
}

TEST(Parser, ConstantsServeAsObjectsAndMayBeRepeated) {
    const Domain d = domain(R"((define (domain c) (:types place) (:constants home - place)
        (:predicates (safe ?p - place))))");
    const Problem p = parse_problem(
        "(define (problem q) (:domain c) (:objects home - place) (:init (safe home)) (:goal (safe home)))",
        "q", d);
    EXPECT_EQ(p.init.at(0), (Atom{"safe", {{"home"}}}));
    const Problem bare =
        parse_problem("(define (problem q) (:domain c) (:init) (:goal (safe home)))", "q", d);
    EXPECT_TRUE(bare.objects.empty());
}

TEST(Parser, AnObjectDeclaredWithTwoTypesBelongsToBoth) {
    // As tms-2011 does: kiln0 fills both a kiln8 and a kiln20 slot.
    const Domain d = domain(R"((define (domain k) (:types kiln8 kiln20 - kiln)
        (:predicates (small ?k - kiln8) (large ?k - kiln20))))");
    const Problem p = parse_problem(R"((define (problem q) (:domain k)
        (:objects kiln0 - kiln8 kiln0 - kiln20) (:init (small kiln0) (large kiln0)) (:goal ())))",
                                    "q", d);
    ASSERT_EQ(p.objects.size(), 1u);
    EXPECT_EQ(p.objects[0], (TypedName{"kiln0", {"kiln8", "kiln20"}}));
    EXPECT_TRUE(p.goal.is_true());
    EXPECT_EQ(parse_problem(to_pddl(p), "again", d), p);
}

TEST(Parser, FactsAndGoalsAlone) {
    const Domain d = domain(kTurtlebot);
    const Problem p = parse_problem(
        "(define (problem m) (:domain turtlebot) (:objects kenny - robot wp0 wp1 - waypoint) "
        "(:init (robot_at kenny wp0)) (:goal (visited wp1)))",
        "m", d);
    EXPECT_EQ(parse_fact("(ROBOT_AT kenny wp1)", "request", d, p), (Atom{"robot_at", {{"kenny"}, {"wp1"}}}));
    const Condition g = parse_goal("(and (notified wp1) (visited wp0))", "request", d, p);
    EXPECT_EQ(g.children.size(), 2u);
    EXPECT_THROW(parse_fact("(robot_at kenny wp9)", "request", d, p), PddlError);
    EXPECT_THROW(parse_fact("(robot_at ?x wp1)", "request", d, p), PddlError);
    EXPECT_THROW(parse_goal("(visited wp1) (visited wp0)", "request", d, p), PddlError);
}

TEST(Parser, NumbersReadWholeOrNotAtAll) {
    double v = 0;
    EXPECT_TRUE(parse_number("10", v));
    EXPECT_EQ(v, 10);
    EXPECT_TRUE(parse_number("-2.5", v));
    EXPECT_EQ(v, -2.5);
    EXPECT_TRUE(parse_number(".5", v));
    EXPECT_EQ(v, 0.5);
    EXPECT_TRUE(parse_number("1e3", v));
    EXPECT_EQ(v, 1000);
    EXPECT_TRUE(parse_number("+4", v));
    EXPECT_EQ(v, 4);
    for (const char* bad : {"1.2.3", "", "-", "inf", "nan", "-inf", "1e999", "10s", "0x10", "+-1", "abc"})
        EXPECT_FALSE(parse_number(bad, v)) << bad;
}

TEST(Parser, ReadsFiles) {
    const std::string dir = std::string(PLANSIM_SOURCE_DIR) + "/pddl/exam_reminder/";
    if (!std::ifstream(dir + "domain.pddl")) GTEST_SKIP() << "no " << dir;
    const Domain d = read_domain_file(dir + "domain.pddl");
    EXPECT_EQ(d.file, dir + "domain.pddl");
    const Problem p = read_problem_file(dir + "problem.pddl", d);
    EXPECT_NE(p.find_object("kenny"), nullptr);
}

TEST(Parser, AMissingFileIsAnErrorAtLineZero) {
    try {
        read_domain_file("/nonexistent/domain.pddl");
        FAIL() << "no error";
    } catch (const PddlError& e) {
        EXPECT_EQ(e.where(), (SourceLocation{"/nonexistent/domain.pddl", 0, 0}));
        EXPECT_NE(std::string(e.what()).find("/nonexistent/domain.pddl"), std::string::npos);
    }
    EXPECT_THROW(read_domain_file(PLANSIM_SOURCE_DIR), PddlError);  // a directory
}

TEST(Parser, ATypeDeclaredUnderTwoParentsHasBoth) {
    // IPC 2006 storage writes "area - object" and later "area crate - surface".
    const Domain d = domain(R"(
(define (domain t) (:types area - object surface - object area crate - surface))
)");
    ASSERT_EQ(d.types.size(), 3u);
    EXPECT_EQ(d.types[0], (TypeDecl{"area", {"object", "surface"}}));
    EXPECT_TRUE(d.is_subtype("area", "surface"));
    EXPECT_EQ(parse_domain(to_pddl(d), "again"), d);
}

TEST(Parser, ATypeMarkerMayTouchItsType) {
    // "?g -goods" is "?g - goods" to VAL (temporal IPC domains write it).
    const Domain d = domain(R"(
(define (domain t) (:types goods)
  (:predicates (loaded ?g -goods) (count ?n - goods)))
)");
    EXPECT_EQ(d.predicates.at(0).parameters.at(0), (TypedName{"?g", {"goods"}}));
}

TEST(Parser, PredicateParametersMayRepeatAName) {
    // IPC 2000 logistics (untyped) declares (in ?obj ?obj); VAL reads it.
    const Domain d = domain("(define (domain t) (:predicates (in ?obj ?obj)))");
    EXPECT_EQ(d.predicates.at(0).parameters.size(), 2u);
}

TEST(Parser, DerivedPredicates) {
    const Domain d = domain(R"(
(define (domain t) (:requirements :derived-predicates)
  (:predicates (edge ?a ?b) (reachable ?a ?b))
  (:derived (reachable ?a ?b) (edge ?a ?b))
  (:derived (reachable ?a ?b) (exists (?c) (and (edge ?a ?c) (reachable ?c ?b))))
  (:action a :parameters (?x ?y) :precondition (reachable ?x ?y) :effect (edge ?y ?x)))
)");
    ASSERT_EQ(d.derived.size(), 2u);
    EXPECT_EQ(d.derived[0].predicate, "reachable");
    EXPECT_EQ(d.derived[1].body.kind, Condition::Kind::Exists);
    EXPECT_TRUE(d.is_derived("reachable"));
    EXPECT_FALSE(d.is_derived("edge"));
    EXPECT_EQ(parse_domain(to_pddl(d), "again"), d);
}

TEST(Parser, PreferencesConstraintsAndIsViolated) {
    const Domain d = domain(R"(
(define (domain t) (:requirements :preferences :constraints)
  (:constants dock)
  (:predicates (at ?x) (notified ?x))
  (:constraints (and (always (not (at dock))) (preference safe (at-most-once (at dock)))))
  (:action go :parameters (?x) :precondition (and (preference near (notified ?x)) (at ?x))
    :effect (notified ?x)))
)");
    EXPECT_EQ(d.constraints.children.at(0).kind, Condition::Kind::Always);
    const Condition& safe = d.constraints.children.at(1);
    EXPECT_EQ(safe.kind, Condition::Kind::Preference);
    EXPECT_EQ(safe.preference, "safe");
    EXPECT_EQ(safe.children.at(0).kind, Condition::Kind::AtMostOnce);
    EXPECT_EQ(d.actions.at(0).precondition.children.at(0).preference, "near");
    const Problem p = parse_problem(R"(
(define (problem q) (:domain t) (:objects r1 r2)
  (:init (at r1))
  (:goal (and (at r1) (preference n2 (notified r2)) (preference (notified r1))))
  (:constraints (and (within 10 (notified r1)) (sometime-before (notified r2) (notified r1))
                     (always-within 5 (at r1) (notified r1)) (hold-during 2 4 (at r1))
                     (hold-after 3 (at r1)) (sometime (at r2)) (sometime-after (at r1) (at r2))
                     (at end (notified r1))))
  (:metric minimize (+ (* 5 (is-violated n2)) (is-violated safe) (is-violated near))))
)",
                                    "p.pddl", d);
    EXPECT_EQ(p.goal.children.at(2).preference, "");
    const Condition& hold = p.constraints.children.at(3);
    EXPECT_EQ(hold.kind, Condition::Kind::HoldDuring);
    EXPECT_EQ(hold.bounds, (std::vector<double>{2, 4}));
    EXPECT_EQ(p.constraints.children.at(2).children.size(), 2u);
    EXPECT_EQ(p.constraints.children.at(7).kind, Condition::Kind::Timed);
    const Domain d2 = parse_domain(to_pddl(d), "again");
    EXPECT_EQ(d2, d);
    EXPECT_EQ(parse_problem(to_pddl(p), "again", d2), p);
    EXPECT_EQ(first_pddl3_construct(p.goal), "preference n2");
    EXPECT_EQ(first_pddl3_construct(p.constraints), "constraint (within ...)");
}

}  // namespace
}  // namespace plansim::pddl
