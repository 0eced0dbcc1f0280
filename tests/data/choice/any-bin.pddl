; Parcels a (at c1) and c (at c5) are to be stored, in any bin: n lies at c2, f at c6. The shortest
; plan (10 steps) stores a in n and c in f; one that stores both in n walks back (12 steps).
(define (problem any-bin)
  (:domain choice)
  (:objects c0 c1 c2 c3 c4 c5 c6 - cell a c - parcel n f - bin)
  (:init (at c0) (free) (parcel-at a c1) (parcel-at c c5) (bin-at n c2) (bin-at f c6)
         (next c0 c1) (next c1 c0) (next c1 c2) (next c2 c1) (next c2 c3) (next c3 c2)
         (next c3 c4) (next c4 c3) (next c4 c5) (next c5 c4) (next c5 c6) (next c6 c5))
  (:goal (and (stored a) (stored c))))
