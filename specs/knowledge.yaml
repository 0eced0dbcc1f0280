# Plannable attributes of Gibson 3D scene graph classes, as Taskography uses them
# (Agia et al., CoRL 2021, appendix A.1). Data, not code: scene loaders and domain bindings
# read it, and a user can point tgc at a copy with other classes.

# The Gibson 3DSG object vocabulary (the COCO classes its detector labels; Armeni et al., 2019).
# A scene object of a class outside this list is an error; one inside it that is neither a
# receptacle nor an item below is kept out of the plannable scene.
vocabulary: [
  person, bicycle, car, motorcycle, airplane, bus, train, truck, boat, traffic_light,
  fire_hydrant, stop_sign, parking_meter, bench, bird, cat, dog, horse, sheep, cow, elephant,
  bear, zebra, giraffe, backpack, umbrella, handbag, tie, suitcase, frisbee, skis, snowboard,
  sports_ball, kite, baseball_bat, baseball_glove, skateboard, surfboard, tennis_racket, bottle,
  wine_glass, cup, fork, knife, spoon, bowl, banana, apple, sandwich, orange, broccoli, carrot,
  hot_dog, pizza, donut, cake, chair, couch, potted_plant, bed, dining_table, toilet, tv, laptop,
  mouse, remote, keyboard, cell_phone, microwave, oven, toaster, sink, refrigerator, book, clock,
  vase, scissors, teddy_bear, hair_drier, toothbrush]

# Objects that hold items. `openable` ones must be opened before use.
receptacles: [bed, bench, boat, chair, couch, dining_table, microwave, oven, refrigerator, sink,
              toaster, toilet]
openable: [microwave, oven, refrigerator]

# Items the agent can carry, by size class; an item of size s takes item_slots[s] bag slots.
item_slots: {small: 1, medium: 2, large: 3}
items:
  small: [apple, banana, book, bottle, bowl, cell_phone, cup, knife, mouse, orange, remote, spoon,
          tie, toothbrush, wine_glass, baseball_glove]
  medium: [cake, clock, frisbee, laptop, teddy_bear, vase, baseball_bat]
  large: [backpack, bicycle, handbag, keyboard, kite, potted_plant, sports_ball, suitcase,
          surfboard, tv, umbrella, motorcycle]

# Labels other sources use (Hydra / Spark-DSG labelspaces, ADE20k- and Matterport-style names) for a
# class of the vocabulary. A Spark-DSG label that is neither a class nor a synonym becomes a class
# of its own (see docs/scenes.md).
synonyms:
  table: dining_table
  desk: dining_table
  kitchen_table: dining_table
  coffee_table: dining_table
  sofa: couch
  armchair: chair
  stool: chair
  fridge: refrigerator
  television: tv
  tv_monitor: tv
  monitor: tv
  plant: potted_plant
  flowerpot: potted_plant
  mug: cup
  glass: wine_glass
  phone: cell_phone
  cellphone: cell_phone
  mobile_phone: cell_phone
  basin: sink
  washbasin: sink
  bag: handbag
  computer: laptop
  notebook: book
  stuffed_animal: teddy_bear
  hairdryer: hair_drier

# Derivations from raw scenes (Gibson .npz, Spark-DSG, tgc's raw scene files).
derive:
  support_radius: 2.0     # m: an item lies in the nearest receptacle of its room this close
  voxel: 0.1              # m: the side of the grid cells that become locations
