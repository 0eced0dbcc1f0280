# The Taskography benchmark suites (Agia et al., CoRL 2021, Table 1 and appendix A.1), named
# as officially, and the splits their problems are drawn on. `tgc suites` lists them;
# `tgc sample NAME (--scenes DIR | --generate tiny|medium) --seed N --out DIR` makes one.

# Train and test problems come from disjoint scene lists (the official split of the Gibson
# tiny and medium scenes). A source without these scene names (a generated building, your own
# folder) is split by count instead: the first `generated.train` scenes (in name order) train,
# the next `generated.test` test. Problems are spread evenly over a split's scenes.
splits:
  tiny:
    grounded:
      train: {problems: 40, scenes: [allensville, beechwood, coffeen, collierville, corozal, cosmos, darden, forkland, hiteman, lakeville, leonardo, marstons, mcdade, merom, muleshoe, newfields, ranchester, wainscott, wiconisco, woodbine]}
      test: {problems: 55, scenes: [benevolence, hanson, klickitat, lindenwood, markleeville, onaga, pinesdale, pomaria, shelbyville, tolstoy, uvalda]}
    lifted:
      train: {problems: 40, scenes: [allensville, beechwood, coffeen, collierville, corozal, darden, forkland, hiteman, lakeville, leonardo, marstons, merom, mifflinburg, muleshoe, newfields, noxapater, ranchester, wainscott, wiconisco, woodbine]}
      test: {problems: 70, scenes: [benevolence, cosmos, hanson, ihlen, klickitat, lindenwood, markleeville, mcdade, onaga, pinesdale, pomaria, shelbyville, tolstoy, uvalda]}
    generated: {grounded: {train: 20, test: 11}, lifted: {train: 20, test: 14}}
  medium:
    # The medium test scenes are every scene of the source outside the training list.
    grounded:
      train: {problems: 40, scenes: [athens, browntown, cochranton, cottonport, eagan, goodfield, hildebran, newcomb, stilwell, thrall]}
      test: {problems: 172, scenes: rest}
    lifted:
      train: {problems: 40, scenes: [athens, browntown, cochranton, cottonport, eagan, goodfield, hildebran, newcomb, stilwell, thrall]}
      test: {problems: 182, scenes: rest}
    generated: {grounded: {train: 10, test: 43}, lifted: {train: 10, test: 46}}

# name: sampler, its parameters, the split. Every suite also has a `NAMEscrub` variant whose
# problems are sparsified by SCRUB.
suites:
  taskographyv1tiny1: {sampler: flat-rearrangement, params: {k: 1}, split: tiny}
  taskographyv2tiny1: {sampler: rearrangement, params: {k: 1}, split: tiny}
  taskographyv2tiny2: {sampler: rearrangement, params: {k: 2}, split: tiny}
  taskographyv2tiny5: {sampler: rearrangement, params: {k: 5}, split: tiny}
  taskographyv2tiny10: {sampler: rearrangement, params: {k: 10}, split: tiny}
  taskographyv3tiny5bagslots5: {sampler: courier, params: {k: 5, n: 5}, split: tiny}
  taskographyv3tiny10bagslots3: {sampler: courier, params: {k: 10, n: 3}, split: tiny}
  taskographyv3tiny10bagslots5: {sampler: courier, params: {k: 10, n: 5}, split: tiny}
  taskographyv3tiny10bagslots7: {sampler: courier, params: {k: 10, n: 7}, split: tiny}
  taskographyv3tiny10bagslots10: {sampler: courier, params: {k: 10, n: 10}, split: tiny}
  taskographyv4tiny5: {sampler: lifted-rearrangement, params: {k: 5}, split: tiny}
  taskographyv5tiny5bagslots5: {sampler: lifted-courier, params: {k: 5, n: 5}, split: tiny}
  taskographyv1medium1: {sampler: flat-rearrangement, params: {k: 1}, split: medium}
  taskographyv2medium1: {sampler: rearrangement, params: {k: 1}, split: medium}
  taskographyv2medium2: {sampler: rearrangement, params: {k: 2}, split: medium}
  taskographyv2medium5: {sampler: rearrangement, params: {k: 5}, split: medium}
  taskographyv2medium10: {sampler: rearrangement, params: {k: 10}, split: medium}
  taskographyv3medium5bagslots5: {sampler: courier, params: {k: 5, n: 5}, split: medium}
  taskographyv3medium10bagslots3: {sampler: courier, params: {k: 10, n: 3}, split: medium}
  taskographyv3medium10bagslots5: {sampler: courier, params: {k: 10, n: 5}, split: medium}
  taskographyv3medium10bagslots7: {sampler: courier, params: {k: 10, n: 7}, split: medium}
  taskographyv3medium10bagslots10: {sampler: courier, params: {k: 10, n: 10}, split: medium}
  taskographyv4medium5: {sampler: lifted-rearrangement, params: {k: 5}, split: medium}
  taskographyv5medium5bagslots5: {sampler: lifted-courier, params: {k: 5, n: 5}, split: medium}
