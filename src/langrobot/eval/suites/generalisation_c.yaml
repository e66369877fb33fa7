# Generalisation set C: 60 instructions for the honest measure of issue 21, written and
# committed BEFORE any grammar change of that issue, from what a person at the cell would
# say (requests, wishes, colour concepts such as warm/cool/primary, matching and
# mismatched colours, modifiers before, after and between the parts they constrain,
# typos, references to earlier instructions), not from the planner's rules. 50 expect a
# plan, 10 a refusal; 31 are on scenes other than the default. Expectations follow from
# the text on the task's scene (docs/suites.md), never from a planner's output. The figure
# measured at the commit that added this file (docs/offline-planner.md) is the "before";
# nothing may be written for these sentences before the "after" is measured.
#
# Colour concepts as read here: warm = red; cool = green and blue; primary = red and blue
# (yellow has no cube in this cell); secondary = green.

# ---- the default scene: center [red-1, red-2, green-1, blue-1], right [green-2, blue-2]
- id: GC01
  class: request
  text: I want the red cubes on the red plate.
  expect:
    final: {red plane: [red, red], center: [green, blue]}
    unchanged: [right]
    moves: 2
- id: GC02
  class: request
  text: I'd like all the blue cubes in the storage area.
  expect:
    final: {storage area: [blue, blue], center: [red, red, green], right: [green]}
    moves: 2
- id: GC03
  class: request
  text: Would you mind sorting the cubes by colour?
  expect:
    final: &sorted
      red plane: [red, red]
      green plane: [green, green]
      blue plane: [blue, blue]
      storage area: []
      surface: []
    moves: 6
- id: GC04
  class: colour concept
  text: Put the warm-coloured cubes on the storage area.
  expect:
    final: {storage area: [red, red], center: [green, blue]}
    unchanged: [right]
    moves: 2
- id: GC05
  class: colour concept
  text: Move the cool colours to the left zone.
  expect:
    final: {left: [green, blue, green, blue], center: [red, red], right: []}
    moves: 4
- id: GC06
  class: colour concept
  text: Stack the primary-coloured cubes on the storage area.
  note: Primary colours here are red and blue (no yellow cube).
  expect:
    final: {surface: [green, green], red plane: [], green plane: [], blue plane: []}
    moves: 4
    order:
      - count: {to: storage area, color: [red, blue]}
        equals: 4
- id: GC07
  class: colour concept
  text: Put the secondary colour cubes on the red plate.
  note: Green is the only secondary colour among the cubes.
  expect:
    final: {red plane: [green, green], center: [red, red, blue], right: [blue]}
    moves: 2
- id: GC08
  class: modifier position
  text: "Blue ones first, please: sort all the cubes by colour."
  expect:
    final: *sorted
    moves: 6
    order:
      - first: [{color: blue}, {color: blue}]
        any_order: true
- id: GC09
  class: modifier position
  text: Sort the cubes by colour with the greens last.
  expect:
    final: *sorted
    moves: 6
    order:
      - last: [{color: green}, {color: green}]
        any_order: true
- id: GC10
  class: modifier position
  text: Put all the cubes in the storage area with the red ones at the bottom.
  expect:
    final: {surface: [], red plane: [], green plane: [], blue plane: []}
    moves: 6
    order:
      - count: {to: storage area}
        equals: 6
      - first: [{color: red}, {color: red}]
        any_order: true
- id: GC11
  class: modifier position
  text: Build a stack on the blue plate from the two red cubes and the green cube from the right, the green one on top.
  expect:
    final: {blue plane: [red, red, green], center: [green, blue], right: [blue]}
    moves: 3
    order:
      - count: {color: green, from: right}
        equals: 1
- id: GC12
  class: modifier position
  text: Sort the cubes by colour, but leave the blue ones where they are.
  expect:
    final:
      red plane: [red, red]
      green plane: [green, green]
      blue plane: []
      storage area: []
      center: [blue]
      right: [blue]
    moves: 4
- id: GC13
  class: modifier position
  text: Put the green cubes on the green plate, the one on the right first.
  expect:
    final: {green plane: [green, green], center: [red, red, blue], right: [blue]}
    moves: 2
    order:
      - first: [{color: green, from: right}]
- id: GC14
  class: modifier position
  text: Take the two blue cubes to storage, beginning with the one on the right.
  expect:
    final: {storage area: [blue, blue], center: [red, red, green], right: [green]}
    moves: 2
    order:
      - first: [{color: blue, from: right}]
- id: GC15
  class: matching
  text: Put each cube onto the plate that matches its colour, reds first.
  expect:
    final: *sorted
    moves: 6
    order:
      - first: [{color: red}, {color: red}]
        any_order: true
- id: GC16
  class: mismatched
  text: Put each green cube on a plate of a different colour.
  note: Any plate but the green one (the storage area is a yellow plate).
  expect:
    final: {green plane: [], center: [red, red, blue], right: [blue]}
    moves: 2
    order:
      - count: {color: green, to: [red plane, blue plane, storage area]}
        equals: 2
- id: GC17
  class: typo
  text: Put the gren cube from the right zone on the bleu plate.
  expect:
    final: {blue plane: [green], right: [blue]}
    unchanged: [center]
    moves: 1
- id: GC18
  class: typo
  text: Sotr the cubes by colur.
  expect:
    final: *sorted
    moves: 6
- id: GC19
  class: typo
  text: Move the red cbues to the storage area.
  expect:
    final: {storage area: [red, red], center: [green, blue]}
    unchanged: [right]
    moves: 2
- id: GC20
  class: modifier position
  text: Put all the cubes onto the plates with matching colours, one colour at a time.
  expect:
    final: *sorted
    moves: 6
    order:
      - consecutive: {color: red}
      - consecutive: {color: green}
      - consecutive: {color: blue}
- id: GC21
  class: exception
  text: I want every cube on the plate of its colour except one red cube.
  expect:
    final:
      red plane: [red]
      green plane: [green, green]
      blue plane: [blue, blue]
      storage area: []
      surface: [red]
    moves: 5

# ---- mismatched plates: red plane [green], green plane [blue], blue plane [red],
#      center [red, green, blue]
- id: GC22
  class: matching
  text: Every cube that sits on the wrong plate should go to its matching plate.
  scene: &mismatched
    seed: 31
    cubes:
      center: [red, green, blue]
      red plane: [green]
      green plane: [blue]
      blue plane: [red]
  note: The three plate cubes form a cycle, so one of them must step aside first.
  expect:
    final: {red plane: [red], green plane: [green], blue plane: [blue], storage area: []}
    unchanged: [center, left, right, top, bottom]
    moves: 4
- id: GC23
  class: matching
  text: Put the cube on the red plate onto the plate of its own colour.
  scene: *mismatched
  expect:
    final: {green plane: [blue, green], red plane: []}
    unchanged: [blue plane, center]
    moves: 1
- id: GC24
  class: swap
  text: Swap the cubes on the green and blue plates.
  scene: *mismatched
  expect:
    final: {green plane: [red], blue plane: [blue], storage area: [], surface: [red, green, blue]}
    unchanged: [red plane]
    moves: 3
- id: GC25
  class: matching
  text: Put each cube from the centre on top of the plate of its colour.
  scene: *mismatched
  expect:
    final: {red plane: [green, red], green plane: [blue, green], blue plane: [red, blue], center: []}
    moves: 3
- id: GC26
  class: modifier position
  text: Don't touch the coloured plates, and stack the centre cubes in storage with blue at the bottom.
  scene: *mismatched
  expect:
    final: {center: []}
    unchanged: [red plane, green plane, blue plane]
    moves: 3
    order:
      - count: {to: storage area}
        equals: 3
      - first: [{color: blue, to: storage area}]
- id: GC27
  class: clearing
  text: Clear the blue plate.
  scene: *mismatched
  expect:
    final: {blue plane: []}
    moves: 1
    order:
      - count: {color: red, from: blue plane}
        equals: 1
- id: GC28
  class: zone target
  text: Put the blue cube from the green plate next to the blue cube in the centre.
  scene: *mismatched
  expect:
    final: {center: [red, green, blue, blue], green plane: []}
    unchanged: [red plane, blue plane]
    moves: 1

# ---- cubes in four zones: left [red-1, green-1], right [blue-1], top [blue-2, green-2],
#      bottom [red-2]
- id: GC29
  class: zone target
  text: Gather all the red cubes in the bottom zone.
  scene: &four
    seed: 32
    cubes:
      left: [red, green]
      right: [blue]
      top: [blue, green]
      bottom: [red]
  expect:
    final: {bottom: [red, red], left: [green]}
    unchanged: [right, top]
    moves: 1
- id: GC30
  class: modifier position
  text: Put the cubes from the top zone on the storage area, green on the bottom.
  scene: *four
  expect:
    final: {storage area: [green, blue], top: []}
    unchanged: [left, right, bottom]
    moves: 2
- id: GC31
  class: colour concept
  text: I'd like the cool-coloured cubes stacked on the blue plate, blues first.
  scene: *four
  expect:
    final: {blue plane: [blue, blue, green, green], surface: [red, red]}
    moves: 4
- id: GC32
  class: zone target
  text: Move the cube in the right zone over to the left zone.
  scene: *four
  expect:
    final: {left: [red, green, blue], right: []}
    unchanged: [top, bottom]
    moves: 1
- id: GC33
  class: colour concept
  text: Put the warm cubes on the green plate.
  scene: *four
  expect:
    final: {green plane: [red, red], left: [green], bottom: []}
    unchanged: [right, top]
    moves: 2
- id: GC34
  class: exception
  text: Everything except the blues goes to the storage area.
  scene: *four
  expect:
    final: {surface: [blue, blue]}
    moves: 4
    order:
      - count: {to: storage area}
        equals: 4
      - count: {color: blue}
        equals: 0
- id: GC35
  class: modifier position
  text: Sort the cubes, starting with the ones in the left zone.
  scene: *four
  expect:
    final: *sorted
    moves: 6
    order:
      - first: [{from: left}, {from: left}]
        any_order: true
- id: GC36
  class: typo
  text: Put the bleu cube from the rigth zone in the midle.
  scene: *four
  expect:
    final: {center: [blue], right: []}
    unchanged: [left, top, bottom]
    moves: 1

# ---- a storage stack: storage area [green-1, red-1, blue-1] (bottom -> top),
#      center [red-2], right [green-2, blue-2]
- id: GC37
  class: unstack
  text: Unpack the storage area onto the matching plates.
  scene: &stored
    seed: 33
    cubes:
      storage area: [green, red, blue]
      center: [red]
      right: [green, blue]
  expect:
    final: {red plane: [red], green plane: [green], blue plane: [blue], storage area: []}
    unchanged: [center, right]
    moves: 3
    order:
      - first: [{color: blue}, {color: red}, {color: green}]
- id: GC38
  class: unstack
  text: Take the top cube off the storage stack and put it on the blue plate.
  scene: *stored
  expect:
    final: {blue plane: [blue], storage area: [green, red]}
    unchanged: [center, right]
    moves: 1
- id: GC39
  class: whole stack
  text: Move the storage stack to the red plate, keeping the cubes in the same order.
  scene: *stored
  note: The bottom cube must land first, so the two above it step aside and come back.
  expect:
    final: {red plane: [green, red, blue], storage area: []}
    unchanged: [center, right]
    moves: 5
- id: GC40
  class: reverse
  text: Flip the storage stack over onto the green plate.
  scene: *stored
  note: Read as moving the stack cube by cube, which turns its order around.
  expect:
    final: {green plane: [blue, red, green], storage area: []}
    unchanged: [center, right]
    moves: 3
- id: GC41
  class: unstack
  text: Take the cubes off the storage area one by one and put them in the left zone.
  scene: *stored
  expect:
    final: {left: [green, red, blue], storage area: []}
    unchanged: [center, right]
    moves: 3
- id: GC42
  class: exception
  text: Sort everything except what's in storage.
  scene: *stored
  expect:
    final: {red plane: [red], green plane: [green], blue plane: [blue], center: [], right: []}
    unchanged: [storage area]
    moves: 3

# ---- after an instruction that put both blue cubes in storage:
#      storage area [blue-1, blue-2], center [red-1, red-2, green-1], right [green-2]
- id: GC43
  class: history
  text: Return them to where they came from.
  scene: &blues_stored
    seed: 34
    cubes:
      storage area: [blue, blue]
      center: [red, red, green]
      right: [green]
  history: &blues_moved
    - {cube: blue-1, color: blue, from: center, to: storage area, job: j1}
    - {cube: blue-2, color: blue, from: right, to: storage area, job: j1}
  expect:
    final: {storage area: [], center: [red, red, green, blue], right: [green, blue]}
    moves: 2
    order:
      - first: [{cube: blue-2, to: right}]
- id: GC44
  class: history
  text: Now stack the green cubes on top of them.
  scene: *blues_stored
  history: *blues_moved
  expect:
    final: {storage area: [blue, blue, green, green], center: [red, red], right: []}
    moves: 2
- id: GC45
  class: history
  text: Actually, put those on the blue plate instead.
  scene: *blues_stored
  history: *blues_moved
  expect:
    final: {blue plane: [blue, blue], storage area: []}
    unchanged: [center, right]
    moves: 2

# ---- after two instructions: red-2 center -> red plane, then green-2 right -> green plane;
#      center [red-1, green-1, blue-1], right [blue-2], red plane [red-2], green plane [green-2]
- id: GC46
  class: history
  text: Move the one you moved before to the blue plate.
  scene: &two_done
    seed: 35
    cubes:
      center: [red, green, blue]
      right: [blue]
      red plane: [red]
      green plane: [green]
  history: &two_moves
    - {cube: red-2, color: red, from: center, to: red plane, job: j1}
    - {cube: green-2, color: green, from: right, to: green plane, job: j2}
  expect:
    final: {blue plane: [green], green plane: []}
    unchanged: [red plane, center, right]
    moves: 1
- id: GC47
  class: history
  text: Now do the same with the other red cube.
  scene: *two_done
  history: *two_moves
  note: The last instruction put a red cube on the red plate; the other red one follows it.
  expect:
    final: {red plane: [red, red], center: [green, blue]}
    unchanged: [green plane, right]
    moves: 1

# ---- one cube of each colour: left [red-1], center [green-1], right [blue-1]
- id: GC48
  class: colour concept
  text: Build a tower on the storage area with the warm cube at the bottom and the cool ones on top.
  scene: &one_each
    seed: 36
    cubes:
      left: [red]
      center: [green]
      right: [blue]
  expect:
    final: {surface: []}
    moves: 3
    order:
      - count: {to: storage area}
        equals: 3
      - first: [{color: red, to: storage area}]
- id: GC49
  class: zone target
  text: Line the cubes up in the centre zone.
  scene: *one_each
  expect:
    final: {center: [red, green, blue], left: [], right: []}
    moves: 2
- id: GC50
  class: mismatched
  text: Put each cube on a plate that isn't its own colour.
  scene: *one_each
  expect:
    final: {surface: []}
    moves: 3
    order:
      - count: {color: red, to: [green plane, blue plane, storage area]}
        equals: 1
      - count: {color: green, to: [red plane, blue plane, storage area]}
        equals: 1
      - count: {color: blue, to: [red plane, green plane, storage area]}
        equals: 1

# ---- must be refused
- id: GC51
  class: too many
  text: Put both red cubes in storage.
  scene: *one_each
  expect: {refused: true, reason_contains: [both, two, red, "1", only]}
- id: GC52
  class: covered
  text: Take the bottom cube out of the storage stack without moving the others.
  scene: *stored
  expect: {refused: true, reason_contains: [bottom, cover, under, top, without, other]}
- id: GC53
  class: unknown colour
  text: Put the yellow cube on the red plate.
  expect: {refused: true, reason_contains: [yellow]}
- id: GC54
  class: too many
  text: Stack three red cubes on the storage area.
  expect: {refused: true, reason_contains: [three, "3", "2", only, red]}
- id: GC55
  class: outside the registry
  text: Paint the green cube blue.
  expect: {refused: true, reason_contains: [paint]}
- id: GC56
  class: unknown place
  text: Move the blue cube to the kitchen.
  expect: {refused: true, reason_contains: [kitchen]}
- id: GC57
  class: ambiguous
  text: Put the green cube on the blue plate.
  note: One green cube is in the centre and one in the right zone; the text does not say which.
  expect: {refused: true, reason_contains: [ambiguous, which, green]}
- id: GC58
  class: unsupported place
  text: Put the green cube from the right between the two red cubes.
  expect: {refused: true, reason_contains: [between]}
- id: GC59
  class: no antecedent
  text: Put them back where they came from.
  note: A fresh cell has no earlier instruction, so "them" names nothing.
  expect: {refused: true, reason_contains: [history, earlier, nothing, them, no]}
- id: GC60
  class: contradiction
  text: Sort the cubes by colour but don't move any of them.
  expect: {refused: true, reason_contains: [contradict, move, not, "don't"]}
