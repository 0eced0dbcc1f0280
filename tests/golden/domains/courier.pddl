(define (domain courier)
  (:requirements :strips :typing :negative-preconditions :equality)
  (:types
    agent - object
    location - object
    receptacle - object
    item - object
    room - object
    place - object
    bagslot - object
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
    (inroom ?a - agent ?r - room)
    (inplace ?a - agent ?p - place)
    (placeinroom ?p - place ?r - room)
    (locationinplace ?l - location ?p - place)
    (roomplace ?p - place ?r - room)
    (placelocation ?l - location ?p - place)
    (roomsconnected ?r1 - room ?r2 - room)
    (slotholdsany ?s - bagslot)
    (inslot ?i - item ?s - bagslot)
    (smallitem ?i - item)
    (mediumitem ?i - item)
    (largeitem ?i - item)
  )

  (:action gotolocation
    :parameters (?a - agent ?lstart - location ?lend - location ?p - place)
    :precondition (and
      (inplace ?a ?p)
      (atlocation ?a ?lstart)
      (locationinplace ?lstart ?p)
      (locationinplace ?lend ?p))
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

  (:action gotoroom
    :parameters (?a - agent ?rstart - room ?rend - room ?pstart - place ?pend - place ?lstart - location ?lend - location)
    :precondition (and
      (inroom ?a ?rstart)
      (inplace ?a ?pstart)
      (atlocation ?a ?lstart)
      (roomplace ?pstart ?rstart)
      (placeinroom ?pstart ?rstart)
      (placelocation ?lstart ?pstart)
      (locationinplace ?lstart ?pstart)
      (roomplace ?pend ?rend)
      (placeinroom ?pend ?rend)
      (placelocation ?lend ?pend)
      (locationinplace ?lend ?pend)
      (roomsconnected ?rstart ?rend))
    :effect (and
      (inroom ?a ?rend)
      (inplace ?a ?pend)
      (atlocation ?a ?lend)
      (not (inroom ?a ?rstart))
      (not (inplace ?a ?pstart))
      (not (atlocation ?a ?lstart))))

  (:action gotoplace
    :parameters (?a - agent ?pstart - place ?pend - place ?lstart - location ?lend - location ?r - room)
    :precondition (and
      (inroom ?a ?r)
      (inplace ?a ?pstart)
      (atlocation ?a ?lstart)
      (placeinroom ?pstart ?r)
      (placelocation ?lstart ?pstart)
      (locationinplace ?lstart ?pstart)
      (placeinroom ?pend ?r)
      (placelocation ?lend ?pend)
      (locationinplace ?lend ?pend))
    :effect (and
      (inplace ?a ?pend)
      (atlocation ?a ?lend)
      (not (inplace ?a ?pstart))
      (not (atlocation ?a ?lstart))))

  (:action stowinbagoneslot
    :parameters (?a - agent ?i - item ?s1 - bagslot)
    :precondition (and
      (smallitem ?i)
      (holds ?a ?i)
      (not (slotholdsany ?s1)))
    :effect (and
      (inslot ?i ?s1)
      (slotholdsany ?s1)
      (not (holdsany ?a))
      (not (holds ?a ?i))))

  (:action stowinbagtwoslot
    :parameters (?a - agent ?i - item ?s1 - bagslot ?s2 - bagslot)
    :precondition (and
      (mediumitem ?i)
      (holds ?a ?i)
      (not (= ?s1 ?s2))
      (not (slotholdsany ?s1))
      (not (slotholdsany ?s2)))
    :effect (and
      (inslot ?i ?s1)
      (slotholdsany ?s1)
      (inslot ?i ?s2)
      (slotholdsany ?s2)
      (not (holdsany ?a))
      (not (holds ?a ?i))))

  (:action stowinbagthreeslot
    :parameters (?a - agent ?i - item ?s1 - bagslot ?s2 - bagslot ?s3 - bagslot)
    :precondition (and
      (largeitem ?i)
      (holds ?a ?i)
      (not (= ?s1 ?s2))
      (not (= ?s1 ?s3))
      (not (= ?s2 ?s3))
      (not (slotholdsany ?s1))
      (not (slotholdsany ?s2))
      (not (slotholdsany ?s3)))
    :effect (and
      (inslot ?i ?s1)
      (slotholdsany ?s1)
      (inslot ?i ?s2)
      (slotholdsany ?s2)
      (inslot ?i ?s3)
      (slotholdsany ?s3)
      (not (holdsany ?a))
      (not (holds ?a ?i))))

  (:action retrievefrombagoneslot
    :parameters (?a - agent ?i - item ?s1 - bagslot)
    :precondition (and
      (smallitem ?i)
      (inslot ?i ?s1)
      (slotholdsany ?s1)
      (not (holdsany ?a)))
    :effect (and
      (holdsany ?a)
      (holds ?a ?i)
      (not (inslot ?i ?s1))
      (not (slotholdsany ?s1))))

  (:action retrievefrombagtwoslot
    :parameters (?a - agent ?i - item ?s1 - bagslot ?s2 - bagslot)
    :precondition (and
      (mediumitem ?i)
      (inslot ?i ?s1)
      (inslot ?i ?s2)
      (not (= ?s1 ?s2))
      (slotholdsany ?s1)
      (slotholdsany ?s2)
      (not (holdsany ?a)))
    :effect (and
      (holdsany ?a)
      (holds ?a ?i)
      (not (inslot ?i ?s1))
      (not (slotholdsany ?s1))
      (not (inslot ?i ?s2))
      (not (slotholdsany ?s2))))

  (:action retrievefrombagthreeslot
    :parameters (?a - agent ?i - item ?s1 - bagslot ?s2 - bagslot ?s3 - bagslot)
    :precondition (and
      (largeitem ?i)
      (inslot ?i ?s1)
      (inslot ?i ?s2)
      (inslot ?i ?s3)
      (not (= ?s1 ?s2))
      (not (= ?s1 ?s3))
      (not (= ?s2 ?s3))
      (slotholdsany ?s1)
      (slotholdsany ?s2)
      (slotholdsany ?s3)
      (not (holdsany ?a)))
    :effect (and
      (holdsany ?a)
      (holds ?a ?i)
      (not (inslot ?i ?s1))
      (not (slotholdsany ?s1))
      (not (inslot ?i ?s2))
      (not (slotholdsany ?s2))
      (not (inslot ?i ?s3))
      (not (slotholdsany ?s3))))
)
