;; The exam-reminder mission: kenny starts in the lobby (wp0) and must remind
;; the five exam rooms wp1..wp5. Every waypoint is connected to every other one
;; (the paper's domain does not read `connected`; the world and its faults do).
(define (problem exam_reminder_five_rooms)
  (:domain exam_reminder)
  (:objects
    wp0 wp1 wp2 wp3 wp4 wp5 - waypoint
    kenny - robot)
  (:init
    (robot_at kenny wp0)
    (connected wp0 wp1) (connected wp0 wp2) (connected wp0 wp3) (connected wp0 wp4) (connected wp0 wp5)
    (connected wp1 wp0) (connected wp1 wp2) (connected wp1 wp3) (connected wp1 wp4) (connected wp1 wp5)
    (connected wp2 wp0) (connected wp2 wp1) (connected wp2 wp3) (connected wp2 wp4) (connected wp2 wp5)
    (connected wp3 wp0) (connected wp3 wp1) (connected wp3 wp2) (connected wp3 wp4) (connected wp3 wp5)
    (connected wp4 wp0) (connected wp4 wp1) (connected wp4 wp2) (connected wp4 wp3) (connected wp4 wp5)
    (connected wp5 wp0) (connected wp5 wp1) (connected wp5 wp2) (connected wp5 wp3) (connected wp5 wp4))
  (:goal (and
    (notified wp1)
    (notified wp2)
    (notified wp3)
    (notified wp4)
    (notified wp5)))
  (:metric minimize (total-time)))
