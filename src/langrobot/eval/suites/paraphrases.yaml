# Instructions written for langrobot (none copied from the thesis): paraphrases and new
# combinations on scenes other than the default, in British and American spelling, with
# references ("it", "them", "both", "the same cube", "the remaining cubes").
# Expectations follow from the text on the task's scene (docs/suites.md).

# ---- scene A: cubes in left, top and bottom; ids red-1, blue-1 (left), green-1,
#      green-2 (top), blue-2 (bottom)
- id: P01
  class: sort
  text: Sort every cube onto the plate of its colour.
  scene: &scene_a
    seed: 1
    cubes: {left: [red, blue], top: [green, green], bottom: [blue]}
  expect:
    final: &a_sorted
      red plane: [red]
      green plane: [green, green]
      blue plane: [blue, blue]
      storage area: []
      surface: []
    moves: 5
- id: P02
  class: single
  text: Put the red cube on the red plane.
  scene: *scene_a
  expect:
    final: {red plane: [red], left: [blue]}
    unchanged: [top, bottom]
    moves: 1
- id: P03
  class: stack
  text: Take the blue cube from the bottom zone and put it on the blue plane, then put the other blue cube on top of it.
  scene: *scene_a
  expect:
    final: {blue plane: [blue, blue], left: [red], bottom: []}
    unchanged: [top]
    moves: 2
    order:
      - first: [{color: blue, from: bottom, to: blue plane}, {color: blue, from: left, to: blue plane}]
- id: P04
  class: storage
  text: Move both green cubes from the top zone to the storage area.
  scene: *scene_a
  expect:
    final: {storage area: [green, green], top: []}
    unchanged: [left, bottom]
    moves: 2
- id: P05
  class: mixed stack
  text: Stack cubes on the green plate with blue at the bottom, red in the middle and green on top.
  scene: *scene_a
  expect:
    final:
      red plane: []
      green plane: [blue, red, green]
      blue plane: []
      storage area: []
      surface: [green, blue]
    moves: 3
- id: P06
  class: sort
  text: Colour-sort the cubes, but do the greens last.
  scene: *scene_a
  expect:
    final: *a_sorted
    moves: 5
    order:
      - last: [{color: green}, {color: green}]
- id: P07
  class: sort
  text: Sort the blue cubes onto the blue plane and leave everything else where it is.
  scene: *scene_a
  expect:
    final: {blue plane: [blue, blue], left: [red], bottom: []}
    unchanged: [top, red plane, green plane, storage area]
    moves: 2
- id: P08
  class: storage
  text: Put the cube from the bottom zone in storage, then bring it back out onto the blue plane.
  scene: *scene_a
  expect:
    final: {blue plane: [blue], storage area: [], bottom: []}
    unchanged: [left, top]
    moves: 2
    order:
      - first: [{color: blue, from: bottom, to: storage area}, {from: storage area, to: blue plane}]
      - same_cube: [{to: storage area}, {from: storage area}]
- id: P09
  class: sort
  text: Sort all of the cubes by colour, starting with the ones in the top zone.
  scene: *scene_a
  expect:
    final: *a_sorted
    moves: 5
    order:
      - first: [{from: top}, {from: top}]

# ---- scene B: a stack starts on the storage plate; ids blue-1 (storage, bottom),
#      red-1 (storage, top), green-1 (left), red-2, blue-2 (center)
- id: P10
  class: storage
  text: Empty the storage area onto the matching colour plates.
  scene: &scene_b
    seed: 2
    cubes: {storage area: [blue, red], left: [green], center: [red, blue]}
  expect:
    final: {red plane: [red], blue plane: [blue], storage area: [], green plane: []}
    unchanged: [left, center]
    moves: 2
    order:
      - first: [{color: red, from: storage area, to: red plane}, {color: blue, from: storage area, to: blue plane}]
- id: P11
  class: sort
  text: Sort everything by color, the cubes in storage included.
  scene: *scene_b
  expect:
    final:
      red plane: [red, red]
      green plane: [green]
      blue plane: [blue, blue]
      storage area: []
      surface: []
    moves: 5
- id: P12
  class: single
  text: Move the top cube of the storage stack to the green plane.
  scene: *scene_b
  expect:
    final: {green plane: [red], storage area: [blue]}
    unchanged: [left, center]
    moves: 1
- id: P13
  class: storage
  text: Take the red cube off the storage stack and put it on the red plane, then put the blue cube that was under it on the blue plane.
  scene: *scene_b
  expect:
    final: {red plane: [red], blue plane: [blue], storage area: []}
    unchanged: [left, center]
    moves: 2
    order:
      - first: [{cube: red-1, to: red plane}, {cube: blue-1, to: blue plane}]
- id: P14
  class: single
  text: Put the green cube on top of the storage stack.
  scene: *scene_b
  expect:
    final: {storage area: [blue, red, green], left: []}
    unchanged: [center]
    moves: 1
- id: P15
  class: sort
  text: Sort the cubes lying on the table by colour, and do not touch the storage stack.
  scene: *scene_b
  expect:
    final: {red plane: [red], green plane: [green], blue plane: [blue], surface: []}
    unchanged: [storage area]
    moves: 3
- id: P16
  class: storage
  text: Clear the storage area by putting both of its cubes on random free spots on the table.
  scene: *scene_b
  expect:
    final:
      red plane: []
      green plane: []
      blue plane: []
      storage area: []
      surface: [red, red, green, blue, blue]
    moves: 2
    order:
      - sequence: [{cube: red-1, from: storage area, to: surface}, {cube: blue-1, from: storage area, to: surface}]

# ---- scene C: the red plane starts with green, blue; ids green-1, blue-1 (red plane),
#      red-1, red-2 (bottom), green-2 (right)
- id: P17
  class: repair
  text: The red plane holds the wrong cubes. Move them to their own plates, then put both red cubes on the red plane.
  scene: &scene_c
    seed: 3
    cubes: {red plane: [green, blue], bottom: [red, red], right: [green]}
  expect:
    final: {red plane: [red, red], green plane: [green], blue plane: [blue], bottom: []}
    unchanged: [right]
    moves: 4
    order:
      - first: [{cube: blue-1, to: blue plane}, {cube: green-1, to: green plane}]
- id: P18
  class: sort
  text: Sort all the cubes by colour.
  scene: *scene_c
  expect:
    final:
      red plane: [red, red]
      green plane: [green, green]
      blue plane: [blue]
      storage area: []
      surface: []
    moves: 5
- id: P19
  class: single
  text: Lift the blue cube off the red plane and set it down on a random free spot.
  scene: *scene_c
  expect:
    final: {red plane: [green], surface: [red, red, green, blue]}
    moves: 1
    order:
      - first: [{cube: blue-1, from: red plane, to: surface}]
- id: P20
  class: single
  text: Put the green cube from the right zone on top of the red plane stack.
  scene: *scene_c
  expect:
    final: {red plane: [green, blue, green], right: []}
    unchanged: [bottom]
    moves: 1
- id: P21
  class: single
  text: Put one red cube on the blue cube.
  scene: *scene_c
  expect:
    final: {red plane: [green, blue, red], bottom: [red]}
    unchanged: [right]
    moves: 1
- id: P22
  class: storage
  text: Move both red cubes to the storage area one after the other, then put them both on the red plane.
  scene: *scene_c
  expect:
    final: {red plane: [green, blue, red, red], storage area: [], bottom: []}
    unchanged: [right]
    moves: 4
    order:
      - first: [{color: red, to: storage area}, {color: red, to: storage area}, {color: red, from: storage area, to: red plane}, {color: red, from: storage area, to: red plane}]

# ---- scene D: seven cubes; ids red-1..3 (center), green-1, blue-1, blue-2 (left),
#      green-2 (top)
- id: P23
  class: sort
  text: Sort the cubes by color, the blue ones first.
  scene: &scene_d
    seed: 4
    cubes: {center: [red, red, red], left: [green, blue, blue], top: [green]}
  expect:
    final: &d_sorted
      red plane: [red, red, red]
      green plane: [green, green]
      blue plane: [blue, blue]
      storage area: []
      surface: []
    moves: 7
    order:
      - first: [{color: blue}, {color: blue}]
- id: P24
  class: sort
  text: Put three red cubes on the red plane and nothing else.
  scene: *scene_d
  expect:
    final: {red plane: [red, red, red], center: []}
    unchanged: [left, top, green plane, blue plane, storage area]
    moves: 3
- id: P25
  class: mixed stack
  text: "Build a tower on the storage plate from the bottom up: green, blue, red."
  scene: *scene_d
  expect:
    final:
      red plane: []
      green plane: []
      blue plane: []
      storage area: [green, blue, red]
      surface: [red, red, green, blue]
    moves: 3
- id: P26
  class: sort
  text: Sort only the cubes in the left zone.
  scene: *scene_d
  expect:
    final: {green plane: [green], blue plane: [blue, blue], left: []}
    unchanged: [center, top, red plane, storage area]
    moves: 3
- id: P27
  class: sort
  text: Sort the cubes by colour, alternating plates so that no plate gets two cubes in a row unless it has to.
  scene: *scene_d
  expect:
    final: *d_sorted
    moves: 7
    order:
      - no_repeat: to
- id: P28
  class: stack
  text: Move the green cube from the top zone to the green plane, then move the one in the left zone onto it.
  scene: *scene_d
  expect:
    final: {green plane: [green, green], left: [blue, blue], top: []}
    unchanged: [center]
    moves: 2
    order:
      - first: [{cube: green-2, to: green plane}, {cube: green-1, to: green plane}]
- id: P29
  class: storage
  text: Place two of the red cubes on the red plane and the third one in storage.
  scene: *scene_d
  expect:
    final: {red plane: [red, red], storage area: [red], center: []}
    unchanged: [left, top]
    moves: 3
- id: P30
  class: mixed stack
  text: "Make two stacks: red then green on the green plane, and red then blue on the blue plane."
  scene: *scene_d
  expect:
    final:
      red plane: []
      green plane: [red, green]
      blue plane: [red, blue]
      storage area: []
      surface: [red, green, blue]
    moves: 4

# ---- scene E: a single blue cube in the top zone (id blue-1)
- id: P31
  class: single
  text: Put the only cube on its matching plate.
  scene: &scene_e
    seed: 5
    cubes: {top: [blue]}
  expect:
    final: {blue plane: [blue], surface: []}
    moves: 1
- id: P32
  class: storage
  text: Move the blue cube into storage and then move the same cube onto the blue plane.
  scene: *scene_e
  expect:
    final: {blue plane: [blue], storage area: [], surface: []}
    moves: 2
    order:
      - sequence: [{cube: blue-1, from: top, to: storage area}, {cube: blue-1, from: storage area, to: blue plane}]
- id: P33
  class: single
  text: Put the blue cube on the red plane, then move it on to the green plane.
  scene: *scene_e
  expect:
    final: {green plane: [blue], red plane: [], surface: []}
    moves: 2
    order:
      - sequence: [{from: top, to: red plane}, {from: red plane, to: green plane}]

# ---- scene F: plates start wrong; ids red-1, green-1 (green plane), green-2 (blue plane),
#      blue-1, red-2 (center)
- id: P34
  class: repair
  text: Tidy up so that every cube ends on the plate of its own colour.
  scene: &scene_f
    seed: 6
    cubes: {green plane: [red, green], blue plane: [green], center: [blue, red]}
  note: The green cube on the green plane has to make way for the red one under it and come back, so six moves are the fewest; more would be moves the text does not need.
  expect:
    final:
      red plane: [red, red]
      green plane: [green, green]
      blue plane: [blue]
      storage area: []
      surface: []
    moves: 6
    order:
      - before: [{cube: green-1, index: 1}, {cube: red-1}]
- id: P35
  class: single
  text: Put the red cube from the centre on top of the green plane stack.
  scene: *scene_f
  expect:
    final: {green plane: [red, green, red], center: [blue]}
    unchanged: [blue plane, red plane, storage area]
    moves: 1
- id: P36
  class: single
  text: Put the blue cube from the centre on the blue plane, on top of the green one.
  scene: *scene_f
  expect:
    final: {blue plane: [green, blue], center: [red]}
    unchanged: [green plane]
    moves: 1
- id: P37
  class: repair
  text: Unstack the green plane by putting its top cube in storage and the one beneath it on the red plane.
  scene: *scene_f
  expect:
    final: {green plane: [], storage area: [green], red plane: [red]}
    unchanged: [blue plane, center]
    moves: 2
    order:
      - sequence: [{cube: green-1, to: storage area}, {cube: red-1, to: red plane}]

# ---- the default scene, new combinations
- id: P38
  class: sort
  text: Sort the cubes by colour, the right-hand zone first.
  expect:
    final: &default_sorted
      red plane: [red, red]
      green plane: [green, green]
      blue plane: [blue, blue]
    moves: 6
    order:
      - first: [{from: right}, {from: right}]
- id: P39
  class: mixed stack
  text: Stack green on red on the blue plate, then put blue on top.
  expect:
    final:
      red plane: []
      green plane: []
      blue plane: [red, green, blue]
      storage area: []
      surface: [red, green, blue]
    moves: 3
- id: P40
  class: storage
  text: Put both blue cubes in storage, then take them back out onto the blue plane.
  expect:
    final: {blue plane: [blue, blue], storage area: [], center: [red, red, green], right: [green]}
    moves: 4
    order:
      - first: [{color: blue, to: storage area}, {color: blue, to: storage area}, {color: blue, from: storage area, to: blue plane}, {color: blue, from: storage area, to: blue plane}]
- id: P41
  class: sort
  text: Place every non-blue cube on its matching plane; the blue ones stay put.
  expect:
    final: {red plane: [red, red], green plane: [green, green], center: [blue], right: [blue]}
    moves: 4
- id: P42
  class: sort + unstack
  text: Sort the reds and the greens, then move one red cube from the red plane back to a random spot.
  expect:
    final:
      red plane: [red]
      green plane: [green, green]
      blue plane: []
      storage area: []
      surface: [red, blue, blue]
    moves: 5
    order:
      - last: [{color: red, from: red plane, to: surface}]
- id: P43
  class: stack
  text: Put the green cube from the right zone on the red plane, and the green one from the center on top of it.
  expect:
    final: {red plane: [green, green], center: [red, red, blue], right: [blue]}
    moves: 2
    order:
      - first: [{color: green, from: right}, {color: green, from: center}]
- id: P44
  class: sort
  text: Sort all cubes by color in the order blue, red, green, and for each color take the center cube before the right-zone one.
  expect:
    final: *default_sorted
    moves: 6
    order:
      - before: [{color: blue}, {color: red}]
      - before: [{color: red}, {color: green}]
      - before: [{color: green, from: center}, {color: green, from: right}]
      - before: [{color: blue, from: center}, {color: blue, from: right}]
- id: P45
  class: storage
  text: Move both red cubes into the storage area, and then sort the remaining cubes by colour.
  note: '"The remaining cubes" are the ones not just moved, so the red cubes stay in storage.'
  expect:
    final: {red plane: [], green plane: [green, green], blue plane: [blue, blue], storage area: [red, red], surface: []}
    moves: 6
    order:
      - first: [{color: red, to: storage area}, {color: red, to: storage area}]
