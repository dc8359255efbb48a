// The model the fuzz targets read problems and plans against: the paper's
// exam-reminder domain, compiled in so a target needs no files.
#pragma once

#include "planning/pddl/parser.hpp"

namespace plansim::fuzz {

inline pddl::Domain exam_domain() {
    return pddl::parse_domain(R"pddl((define (domain exam_reminder)
  (:requirements :strips :typing :fluents :durative-actions)
  (:types waypoint robot)
  (:predicates (robot_at ?v - robot ?wp - waypoint) (connected ?from ?to - waypoint)
               (visited ?wp - waypoint) (notified ?wp - waypoint))
  (:functions (distance ?from ?to - waypoint) (speed ?v - robot))
  (:durative-action goto_waypoint
    :parameters (?v - robot ?from ?to - waypoint)
    :duration (= ?duration (/ (distance ?from ?to) (speed ?v)))
    :condition (and (at start (robot_at ?v ?from)) (at start (connected ?from ?to)))
    :effect (and (at start (not (robot_at ?v ?from))) (at end (visited ?to)) (at end (robot_at ?v ?to))))
  (:durative-action notify_waypoint
    :parameters (?m - robot ?loc - waypoint)
    :duration (= ?duration 20)
    :condition (and (at start (visited ?loc)) (over all (robot_at ?m ?loc)))
    :effect (at end (notified ?loc)))))pddl",
                              "fuzz-domain");
}

inline pddl::Problem exam_problem(const pddl::Domain& domain) {
    return pddl::parse_problem(R"pddl((define (problem two_rooms) (:domain exam_reminder)
  (:objects wp0 wp1 wp2 - waypoint kenny - robot)
  (:init (robot_at kenny wp0) (= (speed kenny) 0.2)
         (connected wp0 wp1) (connected wp1 wp2) (connected wp2 wp0)
         (= (distance wp0 wp1) 14) (= (distance wp1 wp2) 12) (= (distance wp2 wp0) 26))
  (:goal (and (notified wp1) (notified wp2)))))pddl",
                               "fuzz-problem", domain);
}

}  // namespace plansim::fuzz
