; Two parcels, each to go one cell right: a from c1 to c2, b from c5 to c6; the courier starts at
; c0 of the line c0 - c1 - ... - c6. The shortest plan (10 steps) delivers a first, then b.
(define (problem two-parcels)
  (:domain delivery)
  (:objects c0 c1 c2 c3 c4 c5 c6 - cell a b - parcel)
  (:init (at c0) (free) (parcel-at a c1) (parcel-at b c5)
         (next c0 c1) (next c1 c0) (next c1 c2) (next c2 c1) (next c2 c3) (next c3 c2)
         (next c3 c4) (next c4 c3) (next c4 c5) (next c5 c4) (next c5 c6) (next c6 c5))
  (:goal (and (parcel-at a c2) (parcel-at b c6))))
