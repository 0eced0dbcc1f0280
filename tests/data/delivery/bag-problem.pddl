; Parcel a from c1 to c6 and b from c2 to c5 on the line c0 - c1 - ... - c6, the courier at c0.
; One at a time the shortest plan has 17 steps (a first); with a stowed while b travels, 12.
(define (problem overlapping)
  (:domain delivery-bag)
  (:objects c0 c1 c2 c3 c4 c5 c6 - cell a b - parcel)
  (:init (at c0) (free) (parcel-at a c1) (parcel-at b c2)
         (next c0 c1) (next c1 c0) (next c1 c2) (next c2 c1) (next c2 c3) (next c3 c2)
         (next c3 c4) (next c4 c3) (next c4 c5) (next c5 c4) (next c5 c6) (next c6 c5))
  (:goal (and (parcel-at a c6) (parcel-at b c5))))
