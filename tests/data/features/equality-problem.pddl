(define (problem equality-1) (:domain equality)
  (:objects c1 c2 c3 - cell)
  (:init (at c1))
  (:goal (and (visited c2) (visited c3))))
