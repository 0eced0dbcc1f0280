(define (problem derived-1) (:domain derived)
  (:objects r1 r2 - room)
  (:init (lit r2))
  (:goal (and (used r1) (used r2))))
