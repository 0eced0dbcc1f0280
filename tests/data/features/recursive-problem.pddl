(define (problem recursive-1) (:domain recursive)
  (:objects n1 n2 n3 n4 - node)
  (:init (source n1) (wire n1 n2) (wire n2 n3) (wire n3 n4) (closed n2 n3))
  (:goal (powered n4)))
