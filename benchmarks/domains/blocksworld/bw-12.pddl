(define (problem bw-12-2) (:domain blocksworld)
  (:objects b1 b2 b3 b4 b5 b6 b7 b8 b9 b10 b11 b12 - block)
  (:init (ontable b10) (on b12 b10) (on b7 b12) (clear b7) (ontable b4) (on b5 b4) (on b8 b5) (on b3 b8) (on b11 b3) (on b2 b11) (on b1 b2) (clear b1) (ontable b9) (clear b9) (ontable b6) (clear b6) (handempty))
  (:goal (and (ontable b1) (ontable b10) (ontable b4) (on b11 b4) (ontable b2) (on b8 b2) (on b5 b8) (ontable b7) (on b9 b7) (ontable b12) (ontable b3) (on b6 b3))))
