; a negative precondition: a switch toggled off only where it is not already on
(define (domain negative)
  (:requirements :strips :typing :negative-preconditions)
  (:types switch)
  (:predicates (on ?s - switch) (done ?s - switch))
  (:action turn-on :parameters (?s - switch) :precondition (not (on ?s)) :effect (on ?s))
  (:action finish :parameters (?s - switch) :precondition (and (on ?s) (not (done ?s))) :effect (done ?s)))
