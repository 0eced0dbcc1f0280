# Lifted courier(n, k) tasks: k classrelation goals over item and receptacle classes.
sampler: lifted-courier
description: k classrelation goals, a bag of n slots, over class pairs not related yet, weighted by their instances.
domain: lifted-courier
split: lifted
parameters:
  k: {default: 5, min: 1, doc: the number of goal literals}
  n: {default: 5, min: 1, doc: the number of bag slots}
domain_parameters:
  bag_slots: n
start:
  input: start
goal:
  literal: classrelation(ic, rc)
  count: k
  choose: {ic: iclass, rc: rclass}
  where: "not (exists(i: item, r: receptacle): supports(r, i) and classof(i, ic) and classof(r, rc))"
  weight:                           # o_count + r_count - 2, as Taskography's sampler
    expression: items + receptacles - 2
    counts:
      items: {of: "x: item", where: "classof(x, ic)"}              # the items of class ic
      receptacles: {of: "x: receptacle", where: "classof(x, rc)"}  # the receptacles of class rc
