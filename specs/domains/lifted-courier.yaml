# Lifted courier(n, k): Taskography domain v5 (taskographyv5.pddl, Agia et al., CoRL 2021).
# Courier's bag with lifted rearrangement's class goals.
domain: lifted-courier
description: Hierarchical courier(n, k) with goals over item and receptacle classes.
extends: [courier, lifted-rearrangement]
