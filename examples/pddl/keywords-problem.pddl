(define (problem keywords-1) (:domain keywords)
  (:objects or-item - andthing)
  (:init)
  (:goal (and (assigned or-item) (scale-upped or-item) (eitherway))))
