# Generalisation set A: 40 instructions written for the honest measure of issue 11
# BEFORE any grammar work for them. Everyday English, written from what a cell operator
# would type, not from the planner's rules; expectations follow from the text on the
# task's scene (docs/suites.md). Do not tune the grammar on this file and then quote it
# as a generalisation figure: the figure measured before (docs/offline-planner.md) is the
# one that counts.
#
# Outcomes (benchmarks/generalisation_benchmark.py): correct (the checker accepts the
# predicted record; a refusal where one is expected), refused (a plan was expected), or
# wrong (a plan the checker rejects, or a plan where a refusal was expected).

# ---- the default scene: center [red, red, green, blue], right [green, blue]
- id: GA01
  class: polite
  text: Could you put the blue cube from the right zone on the blue plate?
  expect:
    final: {blue plane: [blue], right: [green]}
    unchanged: [center]
    moves: 1
- id: GA02
  class: blocks
  text: Please move both red blocks onto the red plate.
  expect:
    final: {red plane: [red, red], center: [green, blue]}
    unchanged: [right]
    moves: 2
- id: GA03
  class: storage
  text: Stack the two green cubes on the storage area.
  expect:
    final: {storage area: [green, green], center: [red, red, blue], right: [blue]}
    moves: 2
- id: GA04
  class: exception
  text: Sort everything by colour except the blue ones.
  expect:
    final:
      red plane: [red, red]
      green plane: [green, green]
      blue plane: []
      center: [blue]
      right: [blue]
    moves: 4
- id: GA05
  class: zone
  text: Put every cube from the right side into storage.
  expect:
    final: {right: []}
    unchanged: [center]
    moves: 2
    order:
      - count: {to: storage area}
        equals: 2
- id: GA06
  class: tower
  text: "Build a tower on the green plate: red at the bottom, then blue, then green."
  expect:
    final: {green plane: [red, blue, green], red plane: [], blue plane: [], storage area: []}
    moves: 3
- id: GA07
  class: digits
  text: Take 2 red cubes and put them on the blue plane.
  expect:
    final: {blue plane: [red, red], center: [green, blue]}
    unchanged: [right]
    moves: 2
- id: GA08
  class: zone words
  text: Move the green cube in the middle to the red plate.
  expect:
    final: {red plane: [green], center: [red, red, blue]}
    unchanged: [right]
    moves: 1
- id: GA09
  class: polite
  text: I'd like all the cubes sorted onto their matching plates, starting with green.
  expect:
    final: &sorted_default
      red plane: [red, red]
      green plane: [green, green]
      blue plane: [blue, blue]
      storage area: []
      surface: []
    moves: 6
    order:
      - first: [{color: green}, {color: green}]
        any_order: true
- id: GA10
  class: pace
  text: Sort the cubes by colour one at a time, reds first.
  expect:
    final: *sorted_default
    moves: 6
    order:
      - first: [{color: red}, {color: red}]
        any_order: true
- id: GA11
  class: reference
  text: Move the blue cube from the center to storage, and then put it on the green plate.
  expect:
    final: {green plane: [blue], storage area: [], center: [red, red, green]}
    unchanged: [right]
    moves: 2
    order:
      - first: [{color: blue, from: center, to: storage area}, {color: blue, from: storage area, to: green plane}]
- id: GA12
  class: each colour
  text: Put one cube of each colour on the storage area.
  expect:
    moves: 3
    order:
      - count: {to: storage area, color: red}
        equals: 1
      - count: {to: storage area, color: green}
        equals: 1
      - count: {to: storage area, color: blue}
        equals: 1
- id: GA13
  class: stack order
  text: Make a stack of three on the red plane with the blues at the bottom and a red on top.
  expect:
    final: {red plane: [blue, blue, red], green plane: [], storage area: []}
    moves: 3
- id: GA14
  class: question
  text: Can you sort all the cubes, doing the right zone first?
  expect:
    final: *sorted_default
    moves: 6
    order:
      - first: [{from: right}, {from: right}]
        any_order: true
- id: GA15
  class: relative clause
  text: Put the green cube that's on the right onto the blue plate.
  expect:
    final: {blue plane: [green], right: [blue]}
    unchanged: [center]
    moves: 1
- id: GA16
  class: exception
  text: Move everything in the centre to the storage area except the green cube.
  expect:
    final: {center: [green]}
    unchanged: [right]
    moves: 3
    order:
      - count: {to: storage area}
        equals: 3

# ---- stacks that start on plates: red plane [blue, red], green plane [green],
#      storage area [red, green], left [blue]
- id: GA17
  class: sort
  text: Sort the cubes.
  scene: &plates
    seed: 3
    cubes:
      red plane: [blue, red]
      green plane: [green]
      storage area: [red, green]
      left: [blue]
  note: The red plate's blue bottom cube must leave, so its red top goes aside and comes back.
  expect:
    final:
      red plane: [red, red]
      green plane: [green, green]
      blue plane: [blue, blue]
      storage area: []
      surface: []
    moves: 6
- id: GA18
  class: unstack
  text: Take the red cube off the top of the red plane and put it on the table.
  scene: *plates
  expect:
    final: {red plane: [blue], surface: [red, blue]}
    unchanged: [green plane, storage area]
    moves: 1
- id: GA19
  class: on top
  text: Put the blue cube from the left zone on top of the red plane's stack.
  scene: *plates
  expect:
    final: {red plane: [blue, red, blue], left: []}
    unchanged: [green plane, storage area]
    moves: 1
- id: GA20
  class: clear plate
  text: Empty the storage area onto the green plate.
  scene: *plates
  expect:
    final: {green plane: [green, green, red], storage area: []}
    unchanged: [red plane, left]
    moves: 2
- id: GA21
  class: swap
  text: Swap the top cubes of the red plane and the storage area.
  scene: *plates
  note: One of the two has to wait on a free spot while the other moves.
  expect:
    final: {red plane: [blue, green], storage area: [red, red], surface: [blue]}
    unchanged: [green plane]
    moves: 3
- id: GA22
  class: covered
  text: Move the blue cube at the bottom of the red stack to the blue plane.
  scene: *plates
  note: The blue cube is under a red one and the text does not allow moving that one.
  expect: {refused: true, reason_contains: [cover, under, top, expose]}
- id: GA23
  class: plural
  text: Move the green cubes to the blue plane.
  scene: *plates
  expect:
    final: {blue plane: [green, green], green plane: [], storage area: [red]}
    unchanged: [red plane, left]
    moves: 2

# ---- cubes in every zone: left [red], right [green], top [blue], bottom [red],
#      center [green, blue]
- id: GA24
  class: gather
  text: Gather all the red cubes on the storage plate.
  scene: &zones
    seed: 5
    cubes:
      left: [red]
      right: [green]
      top: [blue]
      bottom: [red]
      center: [green, blue]
  expect:
    final: {storage area: [red, red], left: [], bottom: []}
    unchanged: [right, top, center]
    moves: 2
- id: GA25
  class: zone source
  text: Put the cube in the top zone onto the green plane.
  scene: *zones
  expect:
    final: {green plane: [blue], top: []}
    unchanged: [left, right, bottom, center]
    moves: 1
- id: GA26
  class: exception
  text: Sort all the cubes except the ones in the center.
  scene: *zones
  expect:
    final:
      red plane: [red, red]
      green plane: [green]
      blue plane: [blue]
      storage area: []
      center: [green, blue]
      left: []
      right: []
      top: []
      bottom: []
    moves: 4
- id: GA27
  class: two zones
  text: Move the cubes from the left and bottom zones to the red plate.
  scene: *zones
  expect:
    final: {red plane: [red, red], left: [], bottom: []}
    unchanged: [right, top, center]
    moves: 2
- id: GA28
  class: stack order
  text: Stack red, green and blue on the blue plane, in that order.
  scene: *zones
  expect:
    final: {blue plane: [red, green, blue], red plane: [], green plane: [], storage area: []}
    moves: 3
- id: GA29
  class: leave alone
  text: Please sort the greens and the blues, but leave the reds where they are.
  scene: *zones
  expect:
    final:
      red plane: []
      green plane: [green, green]
      blue plane: [blue, blue]
      storage area: []
      left: [red]
      bottom: [red]
    moves: 4
- id: GA30
  class: digits
  text: Move 1 blue cube onto the red plate and 1 green cube onto the storage area.
  scene: *zones
  expect:
    final: {red plane: [blue], storage area: [green]}
    unchanged: [left, bottom]
    moves: 2
- id: GA31
  class: on a cube
  text: Put the red cube from the bottom zone on top of the blue cube in the top zone.
  scene: *zones
  note: The blue cube in the top zone, not the one in the center, gets the red cube.
  expect:
    final: {top: [blue, red], bottom: []}
    unchanged: [left, right, center]
    moves: 1

# ---- few cubes of a colour: center [red], left [green, green, green], bottom [blue, blue]
- id: GA32
  class: number words
  text: Put three green cubes on the green plate.
  scene: &few
    seed: 2
    cubes:
      center: [red]
      left: [green, green, green]
      bottom: [blue, blue]
  expect:
    final: {green plane: [green, green, green], left: []}
    unchanged: [center, bottom]
    moves: 3
- id: GA33
  class: N stacks of M
  text: "Build two stacks of two: greens on the red plate and blues on the blue plate."
  scene: *few
  expect:
    final: {red plane: [green, green], blue plane: [blue, blue], left: [green], bottom: []}
    unchanged: [center]
    moves: 4
- id: GA34
  class: reference
  text: Put the only red cube in storage, then the blues on top of it.
  scene: *few
  expect:
    final: {storage area: [red, blue, blue], center: [], bottom: []}
    unchanged: [left]
    moves: 3
    order:
      - first: [{color: red, to: storage area}]
- id: GA35
  class: keep N
  text: Sort all cubes by colour, but keep one green cube where it is.
  scene: *few
  expect:
    final:
      red plane: [red]
      green plane: [green, green]
      blue plane: [blue, blue]
      storage area: []
      left: [green]
      center: []
      bottom: []
    moves: 5
- id: GA36
  class: blocks
  text: Move a green block to the red plane and put the red block on the green plane.
  scene: *few
  expect:
    final: {red plane: [green], green plane: [red], center: [], left: [green, green]}
    unchanged: [bottom]
    moves: 2

# ---- must be refused
- id: GA37
  class: ambiguous
  text: Put the green cube on the blue plane.
  scene: *few
  note: Three green cubes; "the green cube" does not say which.
  expect: {refused: true, reason_contains: [green, ambiguous, which]}
- id: GA38
  class: manner
  text: Move the red cube to the red plane very quickly.
  scene: *few
  expect: {refused: true, reason_contains: [quickly, very]}
- id: GA39
  class: too many
  text: Put four red cubes on the red plate.
  expect: {refused: true, reason_contains: [red, four, "4"]}
- id: GA40
  class: outside the registry
  text: Throw the blue cube off the table.
  expect: {refused: true, reason_contains: [throw]}
