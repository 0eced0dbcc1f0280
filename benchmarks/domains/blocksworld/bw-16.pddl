(define (problem bw-16-3) (:domain blocksworld)
  (:objects b1 b2 b3 b4 b5 b6 b7 b8 b9 b10 b11 b12 b13 b14 b15 b16 - block)
  (:init (ontable b5) (on b12 b5) (on b11 b12) (on b14 b11) (on b4 b14) (on b7 b4) (on b1 b7) (on b2 b1) (clear b2) (ontable b13) (clear b13) (ontable b16) (on b15 b16) (clear b15) (ontable b6) (clear b6) (ontable b3) (clear b3) (ontable b9) (clear b9) (ontable b10) (on b8 b10) (clear b8) (handempty))
  (:goal (and (ontable b11) (on b5 b11) (on b12 b5) (on b7 b12) (on b10 b7) (on b6 b10) (on b16 b6) (ontable b9) (on b4 b9) (on b1 b4) (on b15 b1) (ontable b13) (ontable b8) (on b3 b8) (ontable b14) (on b2 b14))))
