# A robot with `hands` hands carries things between rooms whose doors it must open first,
# and charges the tools lying at its base. A complete tgc domain spec (see docs/language.md).
domain: carry
parameters:
  hands: {default: 2, min: 1, doc: how many things the robot holds at once}

types:
  room:
  thing:
  tool: thing                       # a tool is a thing: anything a thing can do, a tool can
  robot:

constants:
  base: room                        # a room every problem has

predicates:
  at: "r: robot, x: room"
  lies: "t: thing, x: room"
  door: "x, y: room"
  open: "x, y: room"
  charged: "t: tool"
  "hand{k}":                        # hand1, hand2, ...: one predicate per hand
    foreach: for k in 1..hands
    parameters: "r: robot, t: thing"

derived:
  busy:                             # true while the robot holds anything
    parameters: "r: robot"
    body: "exists(t: thing): any(hand{k}(r, t) for k in 1..hands)"

actions:
  open-door:
    parameters: "r: robot, x, y: room"
    precondition: at(r, x) and door(x, y) and not open(x, y)
    effect: open(x, y) and open(y, x)

  move:
    parameters: "r: robot, x, y: room"
    precondition: at(r, x) and x != y and open(x, y)
    effect: at(r, y) and not at(r, x)

  "pick{k}":                        # pick1, pick2, ...: one action per hand
    foreach: for k in 1..hands
    parameters: "r: robot, t: thing, x: room"
    precondition: |
      at(r, x) and lies(t, x)
      and not (exists(u: thing): hand{k}(r, u))
    effect: hand{k}(r, t) and not lies(t, x)

  "drop{k}":
    foreach: for k in 1..hands
    parameters: "r: robot, t: thing, x: room"
    precondition: at(r, x) and hand{k}(r, t)
    effect: lies(t, x) and not hand{k}(r, t)

  recharge:
    parameters: "r: robot"
    precondition: at(r, base) and not busy(r)
    effect: |
      forall(t: tool): when lies(t, base): charged(t)
