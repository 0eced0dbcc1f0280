# Rearrangement(k): Taskography domain v2 (taskographyv2.pddl, Agia et al., CoRL 2021).
# Flat rearrangement with the scene graph's hierarchy: the agent walks between rooms through
# their door places, between the places of a room, and between the locations of a place.
domain: rearrangement
description: Hierarchical rearrangement(k) over rooms, places and locations of a 3D scene graph.
extends: flat-rearrangement

types: [agent, room, place, location, receptacle, item]

predicates:
  inroom: "a: agent, r: room"
  inplace: "a: agent, p: place"
  placeinroom: "p: place, r: room"                        # hierarchy: the place lies in the room
  locationinplace: "l: location, p: place"                # hierarchy: the location lies in the place
  roomplace: "p: place, r: room"                          # the place is the door (centre) of the room
  placelocation: "l: location, p: place"                  # the location is the centre of the place
  roomsconnected: "r1, r2: room"                          # connectivity: a door leads from r1 to r2

actions:
  gotoroom:
    parameters: "a: agent, rstart, rend: room, pstart, pend: place, lstart, lend: location"
    precondition:
      - inroom(a, rstart) and inplace(a, pstart) and atlocation(a, lstart)
      # the agent starts and ends at doors
      - roomplace(pstart, rstart) and placeinroom(pstart, rstart)
      - placelocation(lstart, pstart) and locationinplace(lstart, pstart)
      - roomplace(pend, rend) and placeinroom(pend, rend)
      - placelocation(lend, pend) and locationinplace(lend, pend)
      - roomsconnected(rstart, rend)
    effect: |
      inroom(a, rend) and inplace(a, pend) and atlocation(a, lend)
      and not inroom(a, rstart) and not inplace(a, pstart) and not atlocation(a, lstart)

  gotoplace:
    parameters: "a: agent, pstart, pend: place, lstart, lend: location, r: room"
    precondition:
      - inroom(a, r) and inplace(a, pstart) and atlocation(a, lstart)
      # the agent starts and ends at place centres
      - placeinroom(pstart, r) and placelocation(lstart, pstart) and locationinplace(lstart, pstart)
      - placeinroom(pend, r) and placelocation(lend, pend) and locationinplace(lend, pend)
    effect: |
      inplace(a, pend) and atlocation(a, lend)
      and not inplace(a, pstart) and not atlocation(a, lstart)

  gotolocation:
    parameters: "a: agent, lstart, lend: location, p: place"
    precondition: inplace(a, p) and atlocation(a, lstart) and locationinplace(lstart, p) and locationinplace(lend, p)
    effect: atlocation(a, lend) and not atlocation(a, lstart)

scene:
  objects:
    room: room
    place: place
  facts:
    inroom(a, r): parent(start, r)
    inplace(a, p): p == start
    placeinroom(p, r): parent(p, r)
    locationinplace(l, p): parent(l, p)
    roomplace(p, r): door(p, r)
    placelocation(l, p): center(l, p)
    roomsconnected(r1, r2): connected(r1, r2)

scrub:
  follow: [inroom, inplace, locationinplace, placeinroom]
  follow_back: [roomplace, placelocation]
  connectivity: [roomsconnected]
