# Rearrangement(k) tasks (Taskography's grounded sampler): put k items into receptacles.
sampler: rearrangement
description: k inreceptacle goals; each item moves to a receptacle in another room.
domain: rearrangement
split: grounded
parameters:
  k: {default: 1, min: 1, doc: the number of goal literals}
start:
  input: start                      # the domain's scene input, drawn at random among door places
goal:
  literal: inreceptacle(i, r)
  count: k
  choose: {i: item, r: receptacle}
  distinct: [i]                     # goal items are drawn without replacement
  where: "exists(a, b: room): within(i, a) and within(r, b) and a != b"
