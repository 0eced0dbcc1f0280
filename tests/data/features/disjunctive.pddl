; a disjunction over facts actions change: either key opens the door
(define (domain disjunctive)
  (:requirements :strips :typing :disjunctive-preconditions)
  (:types key)
  (:predicates (has ?k - key) (red ?k - key) (open))
  (:action take :parameters (?k - key) :precondition (red ?k) :effect (has ?k))
  (:action open-door :parameters (?a ?b - key)
    :precondition (or (has ?a) (has ?b)) :effect (open)))
