# Lifted rearrangement(k): Taskography domain v4 (taskographyv4.pddl, Agia et al., CoRL 2021).
# Goals name classes, not instances: classrelation(apple, fridge) asks for some apple in some
# fridge. Items and receptacles carry their class; picking and putting keep classrelation true.
domain: lifted-rearrangement
description: Hierarchical rearrangement(k) with goals over item and receptacle classes.
extends: rearrangement

types: [rclass, iclass]

predicates:
  receptacleclass: "r: receptacle, rc: rclass"
  itemclass: "i: item, ic: iclass"
  classrelation: "ic: iclass, rc: rclass"     # some item of class ic is in a receptacle of class rc

actions:
  pickupiteminreceptacle:
    parameters: "a: agent, i: item, ic: iclass, r: receptacle, rc: rclass, l: location"
    precondition:
      - atlocation(a, l) and itematlocation(i, l) and inreceptacle(i, r)
      - itemclass(i, ic) and receptacleclass(r, rc)
      - not receptacleopeningtype(r) and not holdsany(a)
    effect: &pickup |
      holdsany(a) and holds(a, i) and not inreceptacle(i, r) and not inanyreceptacle(i)
      and not itematlocation(i, l) and not classrelation(ic, rc)

  pickupiteminopeningreceptacle:
    parameters: "a: agent, i: item, ic: iclass, r: receptacle, rc: rclass, l: location"
    precondition:
      - atlocation(a, l) and itematlocation(i, l) and inreceptacle(i, r)
      - itemclass(i, ic) and receptacleclass(r, rc)
      - receptacleopeningtype(r) and receptacleopened(r) and not holdsany(a)
    effect: *pickup

  putiteminreceptacle:
    parameters: "a: agent, i: item, ic: iclass, r: receptacle, rc: rclass, l: location"
    precondition:
      - atlocation(a, l) and receptacleatlocation(r, l) and not receptacleopeningtype(r) and holds(a, i)
      - itemclass(i, ic) and receptacleclass(r, rc)
    effect: &put |
      inreceptacle(i, r) and inanyreceptacle(i) and itematlocation(i, l)
      and not holdsany(a) and not holds(a, i) and classrelation(ic, rc)

  putiteminopeningreceptacle:
    parameters: "a: agent, i: item, ic: iclass, r: receptacle, rc: rclass, l: location"
    precondition:
      - atlocation(a, l) and receptacleatlocation(r, l) and receptacleopeningtype(r) and receptacleopened(r) and holds(a, i)
      - itemclass(i, ic) and receptacleclass(r, rc)
    effect: *put

scene:
  objects:
    iclass: {vocabulary: items}
    rclass: {vocabulary: receptacles}
  facts:
    itemclass(i, c): classof(i, c)
    receptacleclass(r, c): classof(r, c)
    classrelation(ic, rc): "exists(i: item, r: receptacle): supports(r, i) and classof(i, ic) and classof(r, rc)"

scrub:
  follow: [itemclass, receptacleclass]        # a kept instance keeps its class,
  follow_back: [itemclass, receptacleclass]   # and a kept class all its instances
  instances: [itemclass, receptacleclass]     # or, in the instance mode, the nearest one
