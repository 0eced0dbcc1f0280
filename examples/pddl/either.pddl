; (either ...) parameters and predicate arguments, as IPC storage writes them, and a predicate
; declaration that repeats a parameter name, as logistics00 does
(define (domain storage-like)
  (:requirements :strips :typing)
  (:types area crate hoist - object depot store - area)
  (:predicates (at ?h - hoist ?a - area) (on ?c - crate ?x - (either area crate)) (clear ?x - (either area crate)) (lifting ?h - hoist ?c - crate) (in ?c ?c))
  (:action drop :parameters (?h - hoist ?c - crate ?x - (either store crate) ?a - area)
    :precondition (and (at ?h ?a) (lifting ?h ?c) (clear ?x))
    :effect (and (on ?c ?x) (clear ?c) (not (clear ?x)) (not (lifting ?h ?c))))
  (:action lift :parameters (?h - hoist ?c - crate ?x - (either area crate) ?a - area)
    :precondition (and (at ?h ?a) (on ?c ?x) (clear ?c))
    :effect (and (lifting ?h ?c) (clear ?x) (not (on ?c ?x)) (not (clear ?c)))))
