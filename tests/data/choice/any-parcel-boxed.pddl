; Bin n (at c2) is to be full, of any parcel: a lies in box x at c1, next to it, far at c6. The
; shortest plan (4 steps) unboxes a; one that fetches far takes 12. Each parcel is picked up by an
; action of its own (unbox, pick).
(define (problem any-parcel-boxed)
  (:domain choice)
  (:objects c0 c1 c2 c3 c4 c5 c6 - cell a far - parcel n - bin x - box)
  (:init (at c0) (free) (in-box a x) (box-at x c1) (parcel-at far c6) (bin-at n c2)
         (next c0 c1) (next c1 c0) (next c1 c2) (next c2 c1) (next c2 c3) (next c3 c2)
         (next c3 c4) (next c4 c3) (next c4 c5) (next c5 c4) (next c5 c6) (next c6 c5))
  (:goal (full n)))
