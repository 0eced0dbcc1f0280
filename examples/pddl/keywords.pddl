; names that begin with a word of PDDL (flashfill writes (assigned ?x)): keywords are whole words
(define (domain keywords)
  (:requirements :strips :typing :negative-preconditions)
  (:types andthing)
  (:predicates (assigned ?x - andthing) (decreased ?x - andthing) (scale-upped ?x - andthing)
               (notable ?x - andthing) (forallx) (whenever) (increased) (eitherway))
  (:action assign-it :parameters (?x - andthing) :precondition (not (assigned ?x))
    :effect (and (assigned ?x) (decreased ?x) (scale-upped ?x) (notable ?x) (forallx) (whenever) (increased) (eitherway))))
