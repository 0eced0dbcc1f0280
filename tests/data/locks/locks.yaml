# Locked doors and their keys (a user's domain, tests/test_scrub.py): its scrub: section follows
# the robot's place and room but nothing to the keys, so SCRUB drops the key a plan needs.
domain: locks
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
scrub:
  keep: [robot]
  follow: [at, inroom]
  follow_back: [door]
  connectivity: [connected]
