(define (problem conditional-1) (:domain conditional)
  (:objects s1 s2 s3 - shelf r1 r2 - room)
  (:init (in s1 r1) (in s2 r1) (in s3 r2) (dusty s1) (dusty s2) (dusty s3))
  (:goal (and (clean s1) (clean s2) (clean s3))))
