(define (problem telegraph-1) (:domain telegraph)
  (:objects s1 s2 s3 - station)
  (:init (linked s1 s2) (linked s2 s3))
  (:goal (and (done s2) (done s3) (not (lit s3)))))
