# A hand-written scene in tgc's raw form: rooms with centroids and objects with classes and
# positions (metres). tgc derives places, locations, which receptacle holds which item, and,
# since `connections` is absent, the doors (a spanning tree over the room centroids).
tgc_scene: 1
name: small_flat
rooms:
  - {id: 1, category: kitchen, floor: a, centroid: [0.0, 0.0, 0.0]}
  - {id: 2, category: living_room, floor: a, centroid: [6.0, 0.0, 0.0]}
  - {id: 3, category: bedroom, floor: a, centroid: [6.0, 6.0, 0.0]}
objects:
  - {id: 10, class: refrigerator, position: [-1.5, 1.0, 0.9], room: 1}
  - {id: 11, class: sink, position: [1.5, 1.2, 0.9], room: 1}
  - {id: 12, class: dining_table, position: [6.5, -1.0, 0.7], room: 2}
  - {id: 13, class: bed, position: [7.0, 7.0, 0.5], room: 3}
  - {id: 20, class: apple, position: [6.6, -0.8, 0.8], room: 2}      # on the dining table
  - {id: 21, class: cup, position: [1.4, 1.0, 1.0], room: 1}         # in the sink
  - {id: 22, class: book, position: [4.0, 5.0, 0.0], room: 3}        # on the floor, far from the bed
  - {id: 23, class: teddy_bear, position: [7.2, 6.8, 0.6], room: 3}  # on the bed
