; a recursive derived predicate: power flows along closed wires from the source
(define (domain recursive)
  (:requirements :strips :typing :derived-predicates)
  (:types node)
  (:predicates (source ?n - node) (wire ?a ?b - node) (closed ?a ?b - node) (powered ?n - node))
  (:derived (powered ?n - node)
    (or (source ?n) (exists (?m - node) (and (powered ?m) (wire ?m ?n) (closed ?m ?n)))))
  (:action close :parameters (?a ?b - node) :precondition (wire ?a ?b) :effect (closed ?a ?b)))
