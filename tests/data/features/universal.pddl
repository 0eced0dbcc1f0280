; a universal condition: the door locks only once every window is shut
(define (domain universal)
  (:requirements :strips :typing :universal-preconditions)
  (:types window)
  (:predicates (shut ?w - window) (locked))
  (:action shut-window :parameters (?w - window) :precondition (and) :effect (shut ?w))
  (:action lock :parameters () :precondition (forall (?w - window) (shut ?w)) :effect (locked)))
