;; The exam-reminder domain of the seed paper: a social assistive robot goes to
;; the exam rooms of a campus and tells the students there how much time is left.
;; Reproduced as the paper gives it. Travel takes a fixed 10 s, needs no
;; connection between waypoints, and notify_waypoint asks for the robot at the
;; room only at its start; domain_distance.pddl tightens all three.
(define (domain exam_reminder)
  (:requirements :strips :typing :fluents :disjunctive-preconditions :durative-actions)
  (:types waypoint robot)
  (:predicates
    (robot_at ?v - robot ?wp - waypoint)
    (connected ?from ?to - waypoint)
    (visited ?wp - waypoint)
    (notified ?wp - waypoint))

  ;; Drive from one waypoint to another.
  (:durative-action goto_waypoint
    :parameters (?v - robot ?from ?to - waypoint)
    :duration (= ?duration 10)
    :condition (and
      (at start (robot_at ?v ?from)))
    :effect (and
      (at start (not (robot_at ?v ?from)))
      (at end (visited ?to))
      (at end (robot_at ?v ?to))))

  ;; Tell the students in the room how much time is left.
  (:durative-action notify_waypoint
    :parameters (?m - robot ?loc - waypoint)
    :duration (= ?duration 20)
    :condition (and
      (at start (visited ?loc))
      (at start (robot_at ?m ?loc)))
    :effect (and
      (at end (notified ?loc))
      (at end (robot_at ?m ?loc)))))
