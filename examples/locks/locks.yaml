# Locked doors: some doors between rooms are locked, each opened by a key of its own, and the keys
# lie in receptacles around the building. A domain whose set-up a sampler varies per problem: which
# doors are locked, which key opens which, and where each key lies are scene inputs
# (docs/samplers.md, "Drawing the set-up").
domain: locks
parameters:
  keys: {default: 2, min: 1, doc: how many doors are locked (one key each)}

types: [robot, room, place, receptacle, key]

predicates:
  at: "r: robot, p: place"
  inroom: "p: place, x: room"
  door: "p: place, x: room"
  connected: "x, y: room"
  locked: "x, y: room"
  opens: "k: key, x, y: room"
  lies: "k: key, t: receptacle"
  near: "t: receptacle, p: place"
  holds: "r: robot, k: key"

actions:
  move:
    parameters: "r: robot, p, q: place, x: room"
    precondition: at(r, p) and inroom(p, x) and inroom(q, x)
    effect: at(r, q) and not at(r, p)
  cross:
    parameters: "r: robot, p, q: place, x, y: room"
    precondition: at(r, p) and door(p, x) and door(q, y) and connected(x, y) and not locked(x, y)
    effect: at(r, q) and not at(r, p)
  unlock:
    parameters: "r: robot, k: key, p: place, x, y: room"
    precondition: at(r, p) and door(p, x) and holds(r, k) and opens(k, x, y) and locked(x, y)
    effect: not locked(x, y) and not locked(y, x)
  take:
    parameters: "r: robot, k: key, t: receptacle, p: place"
    precondition: at(r, p) and near(t, p) and lies(k, t)
    effect: holds(r, k) and not lies(k, t)

scene:
  inputs:
    start: {kind: place, where: "exists(x: room): door(start, x)"}
    keydoor:                        # a set input: one (key, room, room) per key
      parameters: "k: key, x, y: room"
      each: k
      where: connected(x, y)
      doc: the door each key opens, which is locked
    keyplace:
      parameters: "k: key, t: receptacle"
      each: k
      doc: the receptacle each key lies in
  objects:
    robot: [robot]
    room: room
    place: place
    receptacle: receptacle
    key: {names: "key{k}", foreach: for k in 1..keys}
  facts:
    at(r, p): p == start
    inroom(p, x): parent(p, x)
    door(p, x): door(p, x)
    connected(x, y): connected(x, y)
    locked(x, y): "exists(k: key): keydoor(k, x, y) or keydoor(k, y, x)"
    opens(k, x, y): keydoor(k, x, y) or keydoor(k, y, x)
    lies(k, t): keyplace(k, t)
    near(t, p): within(t, p)

scrub:
  keep: [robot, key, receptacle]    # nothing in a goal leads to the keys or where they lie
  follow: [at, inroom, near]
  follow_back: [door]
  connectivity: [connected]
