# Courier(n, k): Taskography domain v3 (taskographyv3.pddl, Agia et al., CoRL 2021).
# Rearrangement with a bag of n slots (bagslot objects of the problem); an item takes as many
# slots as its size class. The family parameter max_item_slots sets the largest size: the
# default 3 gives the official actions stowinbag{one,two,three}slot and retrievefrombag...
domain: courier
description: Hierarchical courier(n, k), rearrangement with a bag of n slots.
extends: rearrangement

parameters:
  max_item_slots:
    default: 3
    min: 1
    doc: the number of bag slots the largest item takes
  item_sizes:
    default: [small, medium, large]
    doc: size class names; an item of size item_sizes[s-1] takes s slots
  bag_slots:
    default: 5
    min: 1
    doc: the number of bag slots (bagslot1 ... bagslotN) in problems bound to a scene

types: [bagslot]

predicates:
  slotholdsany: "s: bagslot"
  inslot: "i: item, s: bagslot"
  "{item_sizes[n - 1]}item":
    foreach: for n in 1..max_item_slots
    parameters: "i: item"

actions:
  "stowinbag{word(n)}slot":
    foreach: for n in 1..max_item_slots
    parameters: "a: agent, i: item, s{k}: bagslot for k in 1..n"
    precondition: |
      {item_sizes[n - 1]}item(i) and holds(a, i)
      and all(s{j} != s{k} for j in 1..n for k in j + 1..n)
      and all(not slotholdsany(s{k}) for k in 1..n)
    effect: |
      all(inslot(i, s{k}) and slotholdsany(s{k}) for k in 1..n)
      and not holdsany(a) and not holds(a, i)

  "retrievefrombag{word(n)}slot":
    foreach: for n in 1..max_item_slots
    parameters: "a: agent, i: item, s{k}: bagslot for k in 1..n"
    precondition: |
      {item_sizes[n - 1]}item(i)
      and all(inslot(i, s{k}) for k in 1..n)
      and all(s{j} != s{k} for j in 1..n for k in j + 1..n)
      and all(slotholdsany(s{k}) for k in 1..n)
      and not holdsany(a)
    effect: |
      holdsany(a) and holds(a, i)
      and all(not inslot(i, s{k}) and not slotholdsany(s{k}) for k in 1..n)

scene:
  objects:
    bagslot:
      names: "bagslot{k}"
      foreach: for k in 1..bag_slots
  facts:
    "{item_sizes[n - 1]}item(i)":
      foreach: for n in 1..max_item_slots
      body: "sized(i, {item_sizes[n - 1]})"

scrub:
  keep: [bagslot]
