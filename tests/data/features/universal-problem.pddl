(define (problem universal-1) (:domain universal)
  (:objects w1 w2 w3 - window)
  (:init (shut w2))
  (:goal (locked)))
