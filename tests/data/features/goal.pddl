; goals that are not conjunctions: some box is packed, and every box is closed or packed
(define (domain goal)
  (:requirements :strips :typing :disjunctive-preconditions :existential-preconditions :universal-preconditions)
  (:types box)
  (:predicates (packed ?b - box) (closed ?b - box) (ready ?b - box))
  (:action pack :parameters (?b - box) :precondition (ready ?b) :effect (packed ?b))
  (:action close :parameters (?b - box) :precondition (and) :effect (closed ?b)))
