(define (domain carry)
  (:requirements :strips :typing)
  (:types
    room - object
    thing - object
    tool - thing
    robot - object
  )
  (:constants
    base - room
    box - thing
    drill - tool
  )
  (:predicates
    (at ?r - robot ?x - room)
    (lies ?t - thing ?x - room)
    (door ?x - room ?y - room)
    (open ?x - room ?y - room)
    (charged ?t - tool)
    (hand1 ?r - robot ?t - thing)
    (hand2 ?r - robot ?t - thing)
    (tgc_same ?x - object ?y - object)
    (tgc_not_tgc_same ?x - object ?y - object)
    (tgc_not_lies ?t - thing ?x - room)
    (tgc_not_open ?x - room ?y - room)
    (tgc_not_hand1 ?r - robot ?t - thing)
    (tgc_not_hand2 ?r - robot ?t - thing)
  )

  (:action open-door
    :parameters (?r - robot ?x - room ?y - room)
    :precondition (and
      (at ?r ?x)
      (door ?x ?y)
      (tgc_not_open ?x ?y))
    :effect (and
      (open ?x ?y)
      (not (tgc_not_open ?x ?y))
      (open ?y ?x)
      (not (tgc_not_open ?y ?x))))

  (:action move
    :parameters (?r - robot ?x - room ?y - room)
    :precondition (and
      (at ?r ?x)
      (tgc_not_tgc_same ?x ?y)
      (open ?x ?y))
    :effect (and
      (at ?r ?y)
      (not (at ?r ?x))))

  (:action pick1
    :parameters (?r - robot ?t - thing ?x - room)
    :precondition (and
      (at ?r ?x)
      (lies ?t ?x)
      (tgc_not_hand1 ?r box)
      (tgc_not_hand1 ?r drill))
    :effect (and
      (hand1 ?r ?t)
      (not (tgc_not_hand1 ?r ?t))
      (not (lies ?t ?x))
      (tgc_not_lies ?t ?x)))

  (:action pick2
    :parameters (?r - robot ?t - thing ?x - room)
    :precondition (and
      (at ?r ?x)
      (lies ?t ?x)
      (tgc_not_hand2 ?r box)
      (tgc_not_hand2 ?r drill))
    :effect (and
      (hand2 ?r ?t)
      (not (tgc_not_hand2 ?r ?t))
      (not (lies ?t ?x))
      (tgc_not_lies ?t ?x)))

  (:action drop1
    :parameters (?r - robot ?t - thing ?x - room)
    :precondition (and
      (at ?r ?x)
      (hand1 ?r ?t))
    :effect (and
      (lies ?t ?x)
      (not (tgc_not_lies ?t ?x))
      (not (hand1 ?r ?t))
      (tgc_not_hand1 ?r ?t)))

  (:action drop2
    :parameters (?r - robot ?t - thing ?x - room)
    :precondition (and
      (at ?r ?x)
      (hand2 ?r ?t))
    :effect (and
      (lies ?t ?x)
      (not (tgc_not_lies ?t ?x))
      (not (hand2 ?r ?t))
      (tgc_not_hand2 ?r ?t)))

  (:action recharge--case1
    :parameters (?r - robot)
    :precondition (and
      (at ?r base)
      (tgc_not_hand1 ?r box)
      (tgc_not_hand2 ?r box)
      (tgc_not_hand1 ?r drill)
      (tgc_not_hand2 ?r drill)
      (lies drill base))
    :effect (charged drill))

  (:action recharge--case2
    :parameters (?r - robot)
    :precondition (and
      (at ?r base)
      (tgc_not_hand1 ?r box)
      (tgc_not_hand2 ?r box)
      (tgc_not_hand1 ?r drill)
      (tgc_not_hand2 ?r drill)
      (tgc_not_lies drill base))
    :effect (and))
)
