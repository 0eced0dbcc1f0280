(define (problem negative-1) (:domain negative)
  (:objects a b - switch)
  (:init (on b))
  (:goal (and (done a) (done b))))
