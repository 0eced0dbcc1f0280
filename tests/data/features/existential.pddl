; an existential condition over facts actions change: a light shines once some lamp is lit
(define (domain existential)
  (:requirements :strips :typing :existential-preconditions)
  (:types lamp)
  (:predicates (lit ?l - lamp) (plugged ?l - lamp) (bright))
  (:action light :parameters (?l - lamp) :precondition (plugged ?l) :effect (lit ?l))
  (:action shine :parameters () :precondition (exists (?l - lamp) (lit ?l)) :effect (bright)))
