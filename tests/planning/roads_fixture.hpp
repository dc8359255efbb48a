// The "roads" domain that the planner and external-planner tests share: a
// robot drives from place to place along roads, 5 s a drive, and the road
// must be there for the whole drive. Each test brings its own problem.
#pragma once

namespace plansim::test_support {

inline const char* kRoadsDomain = R"((define (domain roads)
  (:requirements :strips :typing :durative-actions)
  (:types place)
  (:predicates (at ?p - place) (road ?a ?b - place))
  (:durative-action drive
    :parameters (?a ?b - place)
    :duration (= ?duration 5)
    :condition (and (at start (at ?a)) (over all (road ?a ?b)))
    :effect (and (at start (not (at ?a))) (at end (at ?b)))))
)";

}  // namespace plansim::test_support
