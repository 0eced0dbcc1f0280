# Wipe(k) tasks: k dirty dining tables to clean, the robot starting at a random door place.
sampler: wipe
domain: wipe.yaml                 # beside this file
split: grounded
parameters:
  k: {default: 1, min: 1}
start:
  input: start
goal:
  literal: clean(t)
  count: k
  choose: {t: receptacle}
  distinct: [t]
  where: "classof(t, dining_table)"
suite:                            # a quick suite: 2 training problems on 1 scene, 4 test ones on 2
  train: {problems: 2, scenes: 1}
  test: {problems: 4, scenes: 2}
