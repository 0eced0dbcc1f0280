(define (domain flat-rearrangement)
  (:requirements :strips :typing :negative-preconditions)
  (:types
    agent - object
    location - object
    receptacle - object
    item - object
  )
  (:predicates
    (atlocation ?a - agent ?l - location)
    (receptacleatlocation ?r - receptacle ?l - location)
    (itematlocation ?i - item ?l - location)
    (inreceptacle ?i - item ?r - receptacle)
    (inanyreceptacle ?i - item)
    (holds ?a - agent ?i - item)
    (holdsany ?a - agent)
    (receptacleopeningtype ?r - receptacle)
    (receptacleopened ?r - receptacle)
  )

  (:action gotolocation
    :parameters (?a - agent ?lstart - location ?lend - location)
    :precondition (atlocation ?a ?lstart)
    :effect (and
      (atlocation ?a ?lend)
      (not (atlocation ?a ?lstart))))

  (:action openreceptacle
    :parameters (?a - agent ?r - receptacle ?l - location)
    :precondition (and
      (atlocation ?a ?l)
      (receptacleatlocation ?r ?l)
      (receptacleopeningtype ?r)
      (not (receptacleopened ?r)))
    :effect (receptacleopened ?r))

  (:action closereceptacle
    :parameters (?a - agent ?r - receptacle ?l - location)
    :precondition (and
      (atlocation ?a ?l)
      (receptacleatlocation ?r ?l)
      (receptacleopeningtype ?r)
      (receptacleopened ?r))
    :effect (not (receptacleopened ?r)))

  (:action pickupitemnoreceptacle
    :parameters (?a - agent ?i - item ?l - location)
    :precondition (and
      (atlocation ?a ?l)
      (itematlocation ?i ?l)
      (not (holdsany ?a))
      (not (inanyreceptacle ?i)))
    :effect (and
      (holdsany ?a)
      (holds ?a ?i)
      (not (itematlocation ?i ?l))))

  (:action pickupiteminreceptacle
    :parameters (?a - agent ?i - item ?r - receptacle ?l - location)
    :precondition (and
      (atlocation ?a ?l)
      (itematlocation ?i ?l)
      (inreceptacle ?i ?r)
      (not (receptacleopeningtype ?r))
      (not (holdsany ?a)))
    :effect (and
      (holdsany ?a)
      (holds ?a ?i)
      (not (inreceptacle ?i ?r))
      (not (inanyreceptacle ?i))
      (not (itematlocation ?i ?l))))

  (:action pickupiteminopeningreceptacle
    :parameters (?a - agent ?i - item ?r - receptacle ?l - location)
    :precondition (and
      (atlocation ?a ?l)
      (itematlocation ?i ?l)
      (inreceptacle ?i ?r)
      (receptacleopeningtype ?r)
      (receptacleopened ?r)
      (not (holdsany ?a)))
    :effect (and
      (holdsany ?a)
      (holds ?a ?i)
      (not (inreceptacle ?i ?r))
      (not (inanyreceptacle ?i))
      (not (itematlocation ?i ?l))))

  (:action putiteminreceptacle
    :parameters (?a - agent ?i - item ?r - receptacle ?l - location)
    :precondition (and
      (atlocation ?a ?l)
      (receptacleatlocation ?r ?l)
      (not (receptacleopeningtype ?r))
      (holds ?a ?i))
    :effect (and
      (inreceptacle ?i ?r)
      (inanyreceptacle ?i)
      (itematlocation ?i ?l)
      (not (holdsany ?a))
      (not (holds ?a ?i))))

  (:action putiteminopeningreceptacle
    :parameters (?a - agent ?i - item ?r - receptacle ?l - location)
    :precondition (and
      (atlocation ?a ?l)
      (receptacleatlocation ?r ?l)
      (receptacleopeningtype ?r)
      (receptacleopened ?r)
      (holds ?a ?i))
    :effect (and
      (inreceptacle ?i ?r)
      (inanyreceptacle ?i)
      (itematlocation ?i ?l)
      (not (holdsany ?a))
      (not (holds ?a ?i))))
)
