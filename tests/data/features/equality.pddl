; equality: a token moves only between two different cells
(define (domain equality)
  (:requirements :strips :typing :equality :negative-preconditions)
  (:types cell)
  (:predicates (at ?c - cell) (visited ?c - cell))
  (:action move :parameters (?from ?to - cell)
    :precondition (and (at ?from) (not (= ?from ?to)))
    :effect (and (at ?to) (visited ?to) (not (at ?from)))))
