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

# Derivations from raw scenes (Gibson .npz, Spark-DSG, tgc's raw scene files).
derive:
  support_radius: 2.0     # m: an item lies in the nearest receptacle of its room this close
  voxel: 0.1              # m: the side of the grid cells that become locations
