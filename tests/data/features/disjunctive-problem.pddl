(define (problem disjunctive-1) (:domain disjunctive)
  (:objects k1 k2 - key)
  (:init (red k2))
  (:goal (open)))
