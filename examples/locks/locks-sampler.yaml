# Tasks for the locked-doors domain: the robot goes to the door of a room behind a locked door.
# Every problem draws its own set-up: which doors are locked (no door twice), which key opens
# each, and where each key lies (no two keys in one receptacle, none beside the start).
sampler: locks
domain: locks.yaml
split: grounded
start: {input: start}
inputs:
  keydoor: {distinct: [x, y]}
  keyplace:
    distinct: [t]
    where: "not within(t, start)"
goal:
  literal: at(robot, p)
  choose: {p: place}
  where: "exists(k: key, x: room, y: room): keydoor(k, x, y) and door(p, y)"
  count: 1
suite:
  train: {problems: 2}
  test: {problems: 4}
