(define (problem existential-1) (:domain existential)
  (:objects l1 l2 l3 - lamp)
  (:init (plugged l3))
  (:goal (bright)))
