# The roads domain with a cost per action: a short hop costs 1, a flight 10, so the cheapest
# plan (three hops) is longer than the shortest (one flight).
domain: roads
parameters:
  flight: {default: 10, min: 0, doc: what a flight costs}
types:
  place:
predicates:
  at: "p: place"
  road: "a, b: place"
actions:
  hop:
    parameters: "a, b: place"
    precondition: at(a) and road(a, b)
    effect: at(b) and not at(a)
    cost: 1
  fly:
    parameters: "a, b: place"
    precondition: at(a)
    effect: at(b) and not at(a)
    cost: flight
