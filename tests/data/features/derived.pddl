; a derived predicate (not recursive): a room is ready when it is lit and warm
(define (domain derived)
  (:requirements :strips :typing :derived-predicates)
  (:types room)
  (:predicates (lit ?r - room) (warm ?r - room) (ready ?r - room) (used ?r - room))
  (:derived (ready ?r - room) (and (lit ?r) (warm ?r)))
  (:action light :parameters (?r - room) :precondition (and) :effect (lit ?r))
  (:action heat :parameters (?r - room) :precondition (and) :effect (warm ?r))
  (:action use :parameters (?r - room) :precondition (ready ?r) :effect (used ?r)))
