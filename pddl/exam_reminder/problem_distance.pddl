;; The exam-reminder mission on the campus with distances: kenny starts in the
;; lobby (wp0) and must remind the five exam rooms wp1..wp5. Waypoints (metres):
;; wp0 lobby (0, 0), wp1 (8, 6), wp2 (20, 6), wp3 (28, -4), wp4 (14, -10),
;; wp5 (-6, -8); corridors run along the axes, so a distance is the sum of the
;; coordinate differences. kenny drives at 0.2 m/s (a TurtleBot3 Burger tops
;; out at 0.22 m/s). His dock (-3.2, 0) is in the lobby, reached from wp0 only:
;; no goal names it unless a mission sends him home.
(define (problem exam_reminder_distance_five_rooms)
  (:domain exam_reminder_distance)
  (:objects
    dock wp0 wp1 wp2 wp3 wp4 wp5 - waypoint
    kenny - robot)
  (:init
    (robot_at kenny wp0)
    (= (speed kenny) 0.2)
    (connected dock wp0) (connected wp0 dock) (= (distance dock wp0) 3.2) (= (distance wp0 dock) 3.2)
    (connected wp0 wp1) (connected wp0 wp2) (connected wp0 wp3) (connected wp0 wp4) (connected wp0 wp5)
    (connected wp1 wp0) (connected wp1 wp2) (connected wp1 wp3) (connected wp1 wp4) (connected wp1 wp5)
    (connected wp2 wp0) (connected wp2 wp1) (connected wp2 wp3) (connected wp2 wp4) (connected wp2 wp5)
    (connected wp3 wp0) (connected wp3 wp1) (connected wp3 wp2) (connected wp3 wp4) (connected wp3 wp5)
    (connected wp4 wp0) (connected wp4 wp1) (connected wp4 wp2) (connected wp4 wp3) (connected wp4 wp5)
    (connected wp5 wp0) (connected wp5 wp1) (connected wp5 wp2) (connected wp5 wp3) (connected wp5 wp4)
    (= (distance wp0 wp1) 14) (= (distance wp0 wp2) 26) (= (distance wp0 wp3) 32) (= (distance wp0 wp4) 24) (= (distance wp0 wp5) 14)
    (= (distance wp1 wp0) 14) (= (distance wp1 wp2) 12) (= (distance wp1 wp3) 30) (= (distance wp1 wp4) 22) (= (distance wp1 wp5) 28)
    (= (distance wp2 wp0) 26) (= (distance wp2 wp1) 12) (= (distance wp2 wp3) 18) (= (distance wp2 wp4) 22) (= (distance wp2 wp5) 40)
    (= (distance wp3 wp0) 32) (= (distance wp3 wp1) 30) (= (distance wp3 wp2) 18) (= (distance wp3 wp4) 20) (= (distance wp3 wp5) 38)
    (= (distance wp4 wp0) 24) (= (distance wp4 wp1) 22) (= (distance wp4 wp2) 22) (= (distance wp4 wp3) 20) (= (distance wp4 wp5) 22)
    (= (distance wp5 wp0) 14) (= (distance wp5 wp1) 28) (= (distance wp5 wp2) 40) (= (distance wp5 wp3) 38) (= (distance wp5 wp4) 22))
  (:goal (and
    (notified wp1)
    (notified wp2)
    (notified wp3)
    (notified wp4)
    (notified wp5)))
  (:metric minimize (total-time)))
