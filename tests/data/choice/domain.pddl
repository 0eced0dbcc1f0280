; A courier on a line of cells who carries one parcel at a time and stores parcels in bins: a goal
; that asks for a full bin, or for a parcel stored, leaves the plan to choose which parcel, or
; which bin.
(define (domain choice)
  (:requirements :strips :typing)
  (:types cell parcel bin)
  (:predicates (at ?c - cell) (next ?a ?b - cell) (parcel-at ?p - parcel ?c - cell)
               (holding ?p - parcel) (free) (bin-at ?b - bin ?c - cell) (full ?b - bin)
               (stored ?p - parcel))
  (:action move :parameters (?a ?b - cell)
    :precondition (and (at ?a) (next ?a ?b))
    :effect (and (not (at ?a)) (at ?b)))
  (:action pick :parameters (?p - parcel ?c - cell)
    :precondition (and (at ?c) (parcel-at ?p ?c) (free))
    :effect (and (not (parcel-at ?p ?c)) (not (free)) (holding ?p)))
  (:action store :parameters (?p - parcel ?b - bin ?c - cell)
    :precondition (and (at ?c) (bin-at ?b ?c) (holding ?p))
    :effect (and (free) (not (holding ?p)) (full ?b) (stored ?p))))
