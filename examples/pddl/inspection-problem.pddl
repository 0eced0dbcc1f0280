(define (problem inspection-1) (:domain inspection)
  (:objects d1 d2 d3 d4 d5 d6 d7 d8 - day s1 s2 s3 - site j1 j2 j3 j4 j5 j6 j7 j8 j9 j10 - job)
  (:init (today d1) (next d1 d2) (next d2 d3) (next d3 d4) (next d4 d5) (next d5 d6) (next d6 d7) (next d7 d8) (due j1 d3 s1) (due j1 d4 s3) (due j2 d1 s1) (due j2 d7 s3) (due j3 d1 s2) (due j3 d5 s1) (due j4 d5 s1) (due j4 d1 s1) (due j5 d4 s2) (due j5 d1 s1) (due j6 d1 s3) (due j6 d4 s1) (due j7 d7 s3) (due j7 d1 s1) (due j8 d6 s3) (due j8 d5 s1) (due j9 d5 s3) (due j9 d4 s1) (due j10 d2 s1) (due j10 d5 s1))
  (:goal (and (done j1) (done j2) (done j3) (done j4) (done j5) (done j6) (done j7) (done j8) (done j9) (done j10) (signed s1) (signed s2) (signed s3))))
