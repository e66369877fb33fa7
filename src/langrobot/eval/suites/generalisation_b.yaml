# Generalisation set B: 40 more instructions for the honest measure of issue 11, written
# after the grammar work on the corpus and committed BEFORE any change is made for them.
# Everyday English, four scenes (three not used elsewhere); expectations follow from the
# text on the task's scene (docs/suites.md), never from a planner's output. The figure
# measured at the commit that added this file (docs/offline-planner.md) is the one that counts.

# ---- the default scene: center [red-1, red-2, green-1, blue-1], right [green-2, blue-2]
- id: GB01
  class: polite
  text: Would you be so kind as to put the blue cube from the right side on the green plate?
  expect:
    final: {green plane: [blue], right: [green]}
    unchanged: [center]
    moves: 1
- id: GB02
  class: sort order
  text: Sort every cube onto the plate matching its colour, reds last.
  expect:
    final: &sorted_default
      red plane: [red, red]
      green plane: [green, green]
      blue plane: [blue, blue]
      storage area: []
      surface: []
    moves: 6
    order:
      - last: [{color: red}, {color: red}]
        any_order: true
- id: GB03
  class: counts
  text: Put two cubes of different colours on the storage area.
  expect:
    moves: 2
    order:
      - count: {to: storage area}
        equals: 2
      - count: {to: storage area, color: red}
        max: 1
      - count: {to: storage area, color: green}
        max: 1
      - count: {to: storage area, color: blue}
        max: 1
- id: GB04
  class: order within a move
  text: Move the green cubes onto the blue plate, the one from the centre first.
  expect:
    final: {blue plane: [green, green], center: [red, red, blue], right: [blue]}
    moves: 2
    order:
      - first: [{color: green, from: center, to: blue plane}]
- id: GB05
  class: tower
  text: Could you build a tower of all six cubes on the storage area, blues at the bottom?
  expect:
    final: {surface: []}
    moves: 6
    order:
      - count: {to: storage area}
        equals: 6
      - first: [{color: blue}, {color: blue}]
        any_order: true
- id: GB06
  class: sort
  text: Take every cube off the table and put it on a plate of its own colour.
  expect:
    final: *sorted_default
    moves: 6
- id: GB07
  class: reference
  text: Place the reds on the storage area and then put one blue cube on top of them.
  expect:
    final: {storage area: [red, red, blue]}
    moves: 3
- id: GB08
  class: clearing
  text: Please empty the centre, putting everything on the blue plate.
  expect:
    final: {center: []}
    unchanged: [right]
    moves: 4
    order:
      - count: {from: center, to: blue plane}
        equals: 4
- id: GB09
  class: exception
  text: Sort the cubes, but leave one blue cube on the table.
  expect:
    final:
      red plane: [red, red]
      green plane: [green, green]
      blue plane: [blue]
      storage area: []
      surface: [blue]
    moves: 5
- id: GB10
  class: another
  text: Put a green cube on the red plate and another green cube on the blue plate.
  expect:
    final: {red plane: [green], blue plane: [green], center: [red, red, blue], right: [blue]}
    moves: 2
- id: GB11
  class: composite
  text: Make a stack on the green plate with the two blue cubes, then put the stack's top cube back on the table.
  expect:
    final: {green plane: [blue], red plane: [], blue plane: [], storage area: [], surface: [red, red, green, green, blue]}
    moves: 3
- id: GB12
  class: ambiguous
  text: Move the cube on the far right to the storage area.
  note: Two cubes lie in the right zone; the text does not single one out.
  expect: {refused: true, reason_contains: [ambiguous, which, far]}
- id: GB13
  class: stack order
  text: Put all the cubes in storage, the green ones at the very bottom.
  expect:
    final: {surface: []}
    moves: 6
    order:
      - count: {to: storage area}
        equals: 6
      - first: [{color: green}, {color: green}]
        any_order: true
- id: GB14
  class: sort order
  text: Build one stack per colour on the matching plates, starting with blue.
  expect:
    final: *sorted_default
    moves: 6
    order:
      - first: [{color: blue}, {color: blue}]
        any_order: true
- id: GB15
  class: goal
  text: Please sort the cubes so that each plate ends up with two cubes of its colour.
  expect:
    final: *sorted_default
    moves: 6

# ---- mixed plates: green plane [red-1], blue plane [green-1, blue-1], left [red-2],
#      right [blue-2], top [green-2]
- id: GB16
  class: sort
  text: Sort all the cubes by colour.
  scene: &mixed
    seed: 21
    cubes:
      green plane: [red]
      blue plane: [green, blue]
      left: [red]
      right: [blue]
      top: [green]
  note: The blue plate's blue top must step aside so that its green bottom cube can leave.
  expect:
    final: *sorted_default
    moves: 7
- id: GB17
  class: plate to plate
  text: Take the red cube off the green plate and put it on the red plate.
  scene: *mixed
  expect:
    final: {red plane: [red], green plane: []}
    unchanged: [blue plane, left, right, top]
    moves: 1
- id: GB18
  class: plate top
  text: Move the blue cube on top of the blue plate to the storage area.
  scene: *mixed
  expect:
    final: {storage area: [blue], blue plane: [green]}
    unchanged: [green plane, left, right, top]
    moves: 1
- id: GB19
  class: on top
  text: Put the cube from the top zone on the green plate, on top of the red one.
  scene: *mixed
  expect:
    final: {green plane: [red, green], top: []}
    unchanged: [blue plane, left, right]
    moves: 1
- id: GB20
  class: zone target
  text: Gather the blue cubes in the right zone.
  scene: *mixed
  expect:
    final: {right: [blue, blue], blue plane: [green]}
    unchanged: [green plane, left, top]
    moves: 1
- id: GB21
  class: clearing
  text: Clear the blue plate and put its cubes in storage.
  scene: *mixed
  expect:
    final: {storage area: [blue, green], blue plane: []}
    unchanged: [green plane, left, right, top]
    moves: 2
- id: GB22
  class: swap
  text: Swap the red cube in the left zone with the green cube in the top zone.
  scene: *mixed
  expect:
    final: {left: [green], top: [red]}
    unchanged: [green plane, blue plane, right]
    moves: 2
- id: GB23
  class: relative clause
  text: Put every cube that is not on a plate into the storage area.
  scene: *mixed
  expect:
    final: {surface: []}
    unchanged: [green plane, blue plane]
    moves: 3
    order:
      - count: {to: storage area}
        equals: 3
- id: GB24
  class: protect
  text: Leave the plates as they are and move the red cube from the left zone to the right zone.
  scene: *mixed
  expect:
    final: {right: [blue, red], left: []}
    unchanged: [any plate, top]
    moves: 1

# ---- sparse: bottom [red-1, green-1], center [blue-1]
- id: GB25
  class: stack order
  text: Stack all three cubes on the red plate, red first, then green, then blue.
  scene: &sparse
    seed: 22
    cubes:
      bottom: [red, green]
      center: [blue]
  expect:
    final: {red plane: [red, green, blue], surface: []}
    moves: 3
- id: GB26
  class: pace
  text: Put each cube on its own plate, one after another.
  scene: *sparse
  expect:
    final: {red plane: [red], green plane: [green], blue plane: [blue], storage area: [], surface: []}
    moves: 3
- id: GB27
  class: on a cube
  text: Put the blue cube on the green one.
  scene: *sparse
  expect:
    final: {bottom: [red, green, blue], center: []}
    moves: 1
- id: GB28
  class: zone target
  text: Move everything from the bottom zone to the centre.
  scene: *sparse
  expect:
    final: {center: [blue, red, green], bottom: []}
    moves: 2
- id: GB29
  class: reference
  text: Put the red cube in storage, then the green cube on it, then the blue cube on the green cube.
  scene: *sparse
  expect:
    final: {storage area: [red, green, blue], surface: []}
    moves: 3
- id: GB30
  class: protect
  text: Move the red cube to the top zone and leave the others alone.
  scene: *sparse
  expect:
    final: {top: [red], bottom: [green], center: [blue]}
    moves: 1

# ---- a full storage stack: storage [green-1, red-1, blue-1, green-2], center [red-2],
#      right [blue-2]
- id: GB31
  class: unstack
  text: Take the top two cubes off the storage stack and put them on the green plate.
  scene: &storage
    seed: 23
    cubes:
      storage area: [green, red, blue, green]
      center: [red]
      right: [blue]
  expect:
    final: {green plane: [green, blue], storage area: [green, red]}
    unchanged: [center, right]
    moves: 2
- id: GB32
  class: clearing
  text: Unstack the storage area completely, putting each cube on its colour's plate.
  scene: *storage
  expect:
    final: {red plane: [red], green plane: [green, green], blue plane: [blue], storage area: []}
    unchanged: [center, right]
    moves: 4
- id: GB33
  class: exception
  text: Sort the cubes that are not in storage.
  scene: *storage
  expect:
    final: {red plane: [red], blue plane: [blue], green plane: [], center: [], right: []}
    unchanged: [storage area]
    moves: 2
- id: GB34
  class: on top
  text: Put the red cube from the center on top of the storage stack.
  scene: *storage
  expect:
    final: {storage area: [green, red, blue, green, red], center: []}
    unchanged: [right]
    moves: 1
- id: GB35
  class: sort
  text: Sort everything.
  scene: *storage
  expect:
    final: *sorted_default
    moves: 6

# ---- must be refused
- id: GB36
  class: outside the registry
  text: Turn the blue cube upside down.
  expect: {refused: true, reason_contains: [turn, upside]}
- id: GB37
  class: too many
  text: Put the two red cubes on the red plate.
  scene: *sparse
  expect: {refused: true, reason_contains: [two, red, "2", only]}
- id: GB38
  class: outside the registry
  text: Sort the cubes and then do nothing else except wave.
  expect: {refused: true, reason_contains: [wave]}
- id: GB39
  class: covered
  text: Move the green cube under the blue one on the blue plate to the green plate.
  scene: *mixed
  note: The green cube is covered, and the text does not allow moving the blue one.
  expect: {refused: true, reason_contains: [cover, under, top]}
- id: GB40
  class: unsupported selection
  text: Put the red cube that is the closest to you on the green plate.
  expect: {refused: true, reason_contains: [closest, close, ambiguous, which]}
