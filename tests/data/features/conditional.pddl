; a conditional effect: sweeping a room cleans every dusty shelf in it
(define (domain conditional)
  (:requirements :strips :typing :conditional-effects)
  (:types shelf room)
  (:predicates (in ?s - shelf ?r - room) (dusty ?s - shelf) (clean ?s - shelf))
  (:action sweep :parameters (?r - room)
    :precondition (and)
    :effect (forall (?s - shelf) (when (and (in ?s ?r) (dusty ?s)) (and (clean ?s) (not (dusty ?s)))))))
