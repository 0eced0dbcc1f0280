(define (problem s1) (:domain storage-like)
  (:objects h1 - hoist c1 c2 - crate d1 - depot s1 s2 - store)
  (:init (at h1 d1) (on c1 d1) (clear c1) (clear s1) (clear s2) (on c2 s2) (clear c2))
  (:goal (and (on c1 c2))))
