// Shared by the knowledge-base and problem-generator tests: a small inline
// domain that exercises every service, and the paths of the scenario and the
// benchmarks (skipped when absent).
#pragma once

#include <filesystem>
#include <string>

#include "planning/pddl/ast.hpp"
#include "planning/pddl/parser.hpp"

namespace plansim::knowledge::test_support {

// Types with a hierarchy and a constant, a durative and two plain actions,
// numeric conditions and effects, negative, quantified and conditional parts.
inline const char* kDomain = R"(
(define (domain rover)
  (:requirements :strips :typing :fluents :durative-actions :negative-preconditions
                 :conditional-effects :universal-preconditions :timed-initial-literals)
  (:types waypoint room - place robot)
  (:constants base - waypoint)
  (:predicates (robot_at ?r - robot ?p - place) (connected ?a ?b - place)
               (visited ?p - place) (notified ?p - place) (door_open ?r - room))
  (:functions (battery ?r - robot) (distance ?a ?b - place))
  (:action notify
    :parameters (?r - robot ?p - place)
    :precondition (and (robot_at ?r ?p) (visited ?p) (not (notified ?p)))
    :effect (notified ?p))
  (:action recharge
    :parameters (?r - robot)
    :precondition (robot_at ?r base)
    :effect (and (assign (battery ?r) 100)
                 (forall (?p - place) (when (notified ?p) (not (visited ?p))))))
  (:durative-action goto
    :parameters (?r - robot ?from ?to - place)
    :duration (= ?duration (distance ?from ?to))
    :condition (and (at start (robot_at ?r ?from)) (over all (connected ?from ?to))
                    (at start (>= (battery ?r) 5)) (at end (not (notified ?to))))
    :effect (and (at start (not (robot_at ?r ?from))) (at end (robot_at ?r ?to))
                 (at end (visited ?to)) (at end (decrease (battery ?r) 5)))))
)";

inline const char* kProblem = R"(
(define (problem mission) (:domain rover)
  (:objects kenny - robot wp1 wp2 - waypoint lab - room)
  (:init (robot_at kenny base) (connected base wp1) (connected wp1 wp2) (connected wp2 lab)
         (visited base) (= (battery kenny) 80) (= (distance base wp1) 10)
         (= (distance wp1 wp2) 5) (= (distance wp2 lab) 3)
         (at 50 (door_open lab)) (at 100 (not (door_open lab))))
  (:goal (and (notified wp1) (notified lab) (visited base)))
  (:metric minimize (total-time)))
)";

inline pddl::Domain inline_domain() { return pddl::parse_domain(kDomain, "rover.pddl"); }
inline pddl::Problem inline_problem(const pddl::Domain& d) {
    return pddl::parse_problem(kProblem, "mission.pddl", d);
}

inline std::filesystem::path benchmarks_dir() {
    return std::filesystem::path(PLANSIM_SHARED_DIR) / "benchmarks";
}
inline std::filesystem::path exam_reminder_dir() {
    return std::filesystem::path(PLANSIM_SOURCE_DIR) / "pddl" / "exam_reminder";
}

// The domain file of benchmark problem `n` (1-based) of `dir`, as the
// benchmarks' README lays them out.
inline std::filesystem::path benchmark_domain(const std::filesystem::path& dir, int n) {
    const std::string nn = (n < 10 ? "0" : "") + std::to_string(n);
    const auto own = dir / ("domain-p" + nn + ".pddl");
    return std::filesystem::exists(own) ? own : dir / "domain.pddl";
}
inline std::filesystem::path benchmark_problem(const std::filesystem::path& dir, int n) {
    const std::string nn = (n < 10 ? "0" : "") + std::to_string(n);
    return dir / ("p" + nn + ".pddl");
}

inline pddl::Atom atom(pddl::Name name, std::initializer_list<const char*> args) {
    pddl::Atom a{std::move(name), {}};
    for (const char* s : args) a.args.push_back({s});
    return a;
}

inline pddl::Condition fact_condition(pddl::Atom a) {
    pddl::Condition c;
    c.kind = pddl::Condition::Kind::Atom;
    c.atom = std::move(a);
    return c;
}

}  // namespace plansim::knowledge::test_support
