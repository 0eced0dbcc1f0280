# Lifted rearrangement(k) tasks: k classrelation goals over item and receptacle classes.
sampler: lifted-rearrangement
description: k classrelation goals over class pairs not related yet, weighted by their instances.
domain: lifted-rearrangement
split: lifted
parameters:
  k: {default: 5, min: 1, doc: the number of goal literals}
start:
  input: start
goal:
  literal: classrelation(ic, rc)
  count: k
  choose: {ic: iclass, rc: rclass}
  distinct: {ic: items}   # unlike Taskography's: a class in no more goals than it has items (one item meets one)
  where: |                          # not met yet, and an item and a receptacle of the classes exist
    not (exists(i: item, r: receptacle): supports(r, i) and classof(i, ic) and classof(r, rc))
    and (exists(i: item): classof(i, ic)) and (exists(r: receptacle): classof(r, rc))
  weight:                           # o_count + r_count - 2, as Taskography's sampler
    expression: items + receptacles - 2
    counts:
      items: {of: "x: item", where: "classof(x, ic)"}              # the items of class ic
      receptacles: {of: "x: receptacle", where: "classof(x, rc)"}  # the receptacles of class rc
