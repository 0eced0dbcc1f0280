(define (problem bw-5-1) (:domain blocksworld)
  (:objects b1 b2 b3 b4 b5 - block)
  (:init (ontable b3) (on b4 b3) (on b5 b4) (on b2 b5) (clear b2) (ontable b1) (clear b1) (handempty))
  (:goal (and (ontable b2) (on b1 b2) (on b5 b1) (ontable b3) (ontable b4))))
