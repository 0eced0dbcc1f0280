# A robot wipes the dirty tables of a building with a sponge it must wet at a sink first: a domain
# of its own, bound to any scene, with a sampler and SCRUB relations (docs/own-domain.md).
domain: wipe
types:
  room:
  place:
  receptacle:
  robot:
  sponge:
predicates:
  at: "r: robot, p: place"
  inroom: "p: place, x: room"
  door: "p: place, x: room"
  connected: "x, y: room"
  table: "t: receptacle"
  sink: "s: receptacle"
  near: "t: receptacle, p: place"
  dirty: "t: receptacle"
  clean: "t: receptacle"
  wet: "s: sponge"
actions:
  move:
    parameters: "r: robot, p, q: place, x: room"
    precondition: at(r, p) and inroom(p, x) and inroom(q, x)
    effect: at(r, q) and not at(r, p)
  cross:
    parameters: "r: robot, p, q: place, x, y: room"
    precondition: at(r, p) and door(p, x) and door(q, y) and connected(x, y)
    effect: at(r, q) and not at(r, p)
  soak:
    parameters: "r: robot, s: sponge, k: receptacle, p: place"
    precondition: at(r, p) and near(k, p) and sink(k)
    effect: wet(s)
  wipe:
    parameters: "r: robot, s: sponge, t: receptacle, p: place"
    precondition: at(r, p) and near(t, p) and table(t) and wet(s) and dirty(t)
    effect: clean(t) and not dirty(t) and not wet(s)
scene:
  inputs:
    start: {kind: place, where: "exists(x: room): door(start, x)"}
  objects:
    room: room
    place: place
    receptacle: receptacle
    robot: [robot]
    sponge: [sponge1]
  facts:
    at(r, p): p == start
    inroom(p, x): parent(p, x)
    door(p, x): door(p, x)
    connected(x, y): connected(x, y)
    table(t): classof(t, dining_table)   # the class as scene files spell it (or diningtable)
    sink(s): classof(s, sink)
    near(t, p): within(t, p)
    dirty(t): classof(t, dining_table)

scrub:
  keep: [robot, sponge, receptacle]   # the sink no goal leads to: keep receptacles
  follow: [at, near, inroom]
  follow_back: [door]
  connectivity: [connected]
