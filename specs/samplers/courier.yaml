# Courier(n, k) tasks: rearrangement(k) goals, and the agent carries a bag of n slots.
sampler: courier
description: k inreceptacle goals with a bag of n slots.
domain: courier
split: grounded
parameters:
  k: {default: 5, min: 1, doc: the number of goal literals}
  n: {default: 5, min: 1, doc: the number of bag slots}
domain_parameters:
  bag_slots: n
start:
  input: start
goal:
  literal: inreceptacle(i, r)
  count: k
  choose: {i: item, r: receptacle}
  distinct: [i]
  where: "exists(a, b: room): within(i, a) and within(r, b) and a != b"
