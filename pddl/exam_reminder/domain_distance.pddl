;; The exam-reminder domain with the travel the world really has: a trip takes
;; its corridor distance over the robot's speed, is possible only between
;; connected waypoints, and the robot must stay in the room for the whole of a
;; notification (the paper's domain asks it only at the start, so a plan may
;; drive the robot away while it is still speaking).
(define (domain exam_reminder_distance)
  (:requirements :strips :typing :fluents :durative-actions)
  (:types waypoint robot)
  (:predicates
    (robot_at ?v - robot ?wp - waypoint)
    (connected ?from ?to - waypoint)
    (visited ?wp - waypoint)
    (notified ?wp - waypoint))
  (:functions
    (distance ?from ?to - waypoint)  ; metres along the corridors
    (speed ?v - robot))              ; metres per second

  ;; Drive from one waypoint to a connected one. No distance is given from a
  ;; waypoint to itself, so the action does not apply there.
  (:durative-action goto_waypoint
    :parameters (?v - robot ?from ?to - waypoint)
    :duration (= ?duration (/ (distance ?from ?to) (speed ?v)))
    :condition (and
      (at start (robot_at ?v ?from))
      (at start (connected ?from ?to)))
    :effect (and
      (at start (not (robot_at ?v ?from)))
      (at end (visited ?to))
      (at end (robot_at ?v ?to))))

  ;; Tell the students in the room how much time is left, staying there throughout.
  (:durative-action notify_waypoint
    :parameters (?m - robot ?loc - waypoint)
    :duration (= ?duration 20)
    :condition (and
      (at start (visited ?loc))
      (at start (robot_at ?m ?loc))
      (over all (robot_at ?m ?loc)))
    :effect (and
      (at end (notified ?loc)))))
