(define (problem apartment-tidy-up)
  (:domain rearrangement)
  (:objects
    robot - agent
    room1_kitchen - room
    room2_living_room - room
    room3_bedroom - room
    place1_door_room1_kitchen - place
    place2_receptacle1_refrigerator - place
    place3_door_room2_living_room - place
    place4_receptacle2_dining_table - place
    place5_door_room3_bedroom - place
    place6_receptacle3_shelf - place
    location_xpos1_ypos1_place1_room1_floora - location
    location_xpos2_ypos1_place2_room1_floora - location
    location_xpos5_ypos1_place3_room2_floora - location
    location_xpos6_ypos2_place4_room2_floora - location
    location_xpos6_ypos3_place4_room2_floora - location
    location_xpos9_ypos1_place5_room3_floora - location
    location_xpos9_ypos2_place6_room3_floora - location
    receptacle1_refrigerator - receptacle
    receptacle2_dining_table - receptacle
    receptacle3_shelf - receptacle
    item1_apple_smallitem - item
    item2_book_smallitem - item
  )
  (:init
    (inroom robot room2_living_room)
    (inplace robot place3_door_room2_living_room)
    (atlocation robot location_xpos5_ypos1_place3_room2_floora)
    (roomsconnected room1_kitchen room2_living_room)
    (roomsconnected room2_living_room room1_kitchen)
    (roomsconnected room2_living_room room3_bedroom)
    (roomsconnected room3_bedroom room2_living_room)
    (roomplace place1_door_room1_kitchen room1_kitchen)
    (roomplace place3_door_room2_living_room room2_living_room)
    (roomplace place5_door_room3_bedroom room3_bedroom)
    (placeinroom place1_door_room1_kitchen room1_kitchen)
    (placeinroom place2_receptacle1_refrigerator room1_kitchen)
    (placeinroom place3_door_room2_living_room room2_living_room)
    (placeinroom place4_receptacle2_dining_table room2_living_room)
    (placeinroom place5_door_room3_bedroom room3_bedroom)
    (placeinroom place6_receptacle3_shelf room3_bedroom)
    (placelocation location_xpos1_ypos1_place1_room1_floora place1_door_room1_kitchen)
    (placelocation location_xpos2_ypos1_place2_room1_floora place2_receptacle1_refrigerator)
    (placelocation location_xpos5_ypos1_place3_room2_floora place3_door_room2_living_room)
    (placelocation location_xpos6_ypos2_place4_room2_floora place4_receptacle2_dining_table)
    (placelocation location_xpos9_ypos1_place5_room3_floora place5_door_room3_bedroom)
    (placelocation location_xpos9_ypos2_place6_room3_floora place6_receptacle3_shelf)
    (locationinplace location_xpos1_ypos1_place1_room1_floora place1_door_room1_kitchen)
    (locationinplace location_xpos2_ypos1_place2_room1_floora place2_receptacle1_refrigerator)
    (locationinplace location_xpos5_ypos1_place3_room2_floora place3_door_room2_living_room)
    (locationinplace location_xpos6_ypos2_place4_room2_floora place4_receptacle2_dining_table)
    (locationinplace location_xpos6_ypos3_place4_room2_floora place4_receptacle2_dining_table)
    (locationinplace location_xpos9_ypos1_place5_room3_floora place5_door_room3_bedroom)
    (locationinplace location_xpos9_ypos2_place6_room3_floora place6_receptacle3_shelf)
    (receptacleatlocation receptacle1_refrigerator location_xpos2_ypos1_place2_room1_floora)
    (receptacleatlocation receptacle2_dining_table location_xpos6_ypos3_place4_room2_floora)
    (receptacleatlocation receptacle3_shelf location_xpos9_ypos2_place6_room3_floora)
    (receptacleopeningtype receptacle1_refrigerator)
    (itematlocation item1_apple_smallitem location_xpos6_ypos3_place4_room2_floora)
    (inreceptacle item1_apple_smallitem receptacle2_dining_table)
    (inanyreceptacle item1_apple_smallitem)
    (itematlocation item2_book_smallitem location_xpos6_ypos3_place4_room2_floora)
    (inreceptacle item2_book_smallitem receptacle2_dining_table)
    (inanyreceptacle item2_book_smallitem)
  )
  (:goal (and
    (inreceptacle item1_apple_smallitem receptacle1_refrigerator)
    (inreceptacle item2_book_smallitem receptacle3_shelf)))
)
