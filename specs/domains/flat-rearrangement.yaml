# Flat rearrangement: Taskography domain v1 (taskographyv1.pddl, Agia et al., CoRL 2021).
# The agent moves between any two locations; items are picked from and put into receptacles,
# some of which must be opened first.
domain: flat-rearrangement
description: Non-hierarchical rearrangement(k) over the locations of a 3D scene graph.

types: [agent, location, receptacle, item]

predicates:
  atlocation: "a: agent, l: location"                     # the agent is at the location
  receptacleatlocation: "r: receptacle, l: location"      # the receptacle is at the location (static)
  itematlocation: "i: item, l: location"
  inreceptacle: "i: item, r: receptacle"
  inanyreceptacle: "i: item"
  holds: "a: agent, i: item"
  holdsany: "a: agent"
  receptacleopeningtype: "r: receptacle"                  # the receptacle must be opened to use it
  receptacleopened: "r: receptacle"

actions:
  gotolocation:
    parameters: "a: agent, lstart, lend: location"
    precondition: atlocation(a, lstart)
    effect: atlocation(a, lend) and not atlocation(a, lstart)

  openreceptacle:
    parameters: "a: agent, r: receptacle, l: location"
    precondition: atlocation(a, l) and receptacleatlocation(r, l) and receptacleopeningtype(r) and not receptacleopened(r)
    effect: receptacleopened(r)

  closereceptacle:
    parameters: "a: agent, r: receptacle, l: location"
    precondition: atlocation(a, l) and receptacleatlocation(r, l) and receptacleopeningtype(r) and receptacleopened(r)
    effect: not receptacleopened(r)

  pickupitemnoreceptacle:
    parameters: "a: agent, i: item, l: location"
    precondition: atlocation(a, l) and itematlocation(i, l) and not holdsany(a) and not inanyreceptacle(i)
    effect: holdsany(a) and holds(a, i) and not itematlocation(i, l)

  pickupiteminreceptacle:
    parameters: "a: agent, i: item, r: receptacle, l: location"
    precondition:
      - atlocation(a, l) and itematlocation(i, l) and inreceptacle(i, r)
      - not receptacleopeningtype(r) and not holdsany(a)
    effect: &pickup holdsany(a) and holds(a, i) and not inreceptacle(i, r) and not inanyreceptacle(i) and not itematlocation(i, l)

  pickupiteminopeningreceptacle:
    parameters: "a: agent, i: item, r: receptacle, l: location"
    precondition:
      - atlocation(a, l) and itematlocation(i, l) and inreceptacle(i, r)
      - receptacleopeningtype(r) and receptacleopened(r) and not holdsany(a)
    effect: *pickup

  putiteminreceptacle:
    parameters: "a: agent, i: item, r: receptacle, l: location"
    precondition: atlocation(a, l) and receptacleatlocation(r, l) and not receptacleopeningtype(r) and holds(a, i)
    effect: &put inreceptacle(i, r) and inanyreceptacle(i) and itematlocation(i, l) and not holdsany(a) and not holds(a, i)

  putiteminopeningreceptacle:
    parameters: "a: agent, i: item, r: receptacle, l: location"
    precondition: atlocation(a, l) and receptacleatlocation(r, l) and receptacleopeningtype(r) and receptacleopened(r) and holds(a, i)
    effect: *put

# How a scene graph becomes a problem (see docs/scenes.md): objects from scene entities,
# initial facts from rules over the scene's relations. The agent starts at a door place.
scene:
  inputs:
    start:
      kind: place
      where: "exists(r: room): door(start, r)"
      doc: the agent's start place; by default the first room's door
  objects:
    agent: [robot]
    location: location
    receptacle: receptacle
    item: item
  facts:
    atlocation(a, l): center(l, start)
    receptacleatlocation(r, l): parent(r, l)
    itematlocation(i, l): parent(i, l)
    inreceptacle(i, r): supports(r, i)
    inanyreceptacle(i): "exists(r: receptacle): supports(r, i)"
    receptacleopeningtype(r): openable(r)

# What SCRUB follows (see docs/scrub.md): from a kept object to its ancestors, and back
# from what an ancestor needs to be entered.
scrub:
  keep: [agent]
  follow: [atlocation, itematlocation, receptacleatlocation, inreceptacle]
  # items block nothing and receptacles hold any number, so a plan needs no other object than
  # these: no plan after SCRUB proves there is none (docs/scrub.md)
  complete: [authors, paths, routes]
  # and paths keeps every room of a shortest route between them, so an optimal plan too: its
  # optimum is the full problem's (tgc plan --bound searches it; tgc scrub --check tests it)
  optimal: [paths]
