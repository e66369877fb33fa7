# The thesis's 88 evaluation tasks (Appendices 3-6), texts verbatim, on the default
# scene (center: red, red, green, blue; right: green, blue).
# Expectations follow from each text alone (docs/suites.md describes the vocabulary).
# Reading rules used throughout (see docs/suites.md "Reading the thesis tasks"):
# - "sort (all) cubes by color" ends with two cubes of each colour on its plate.
# - "first ... then", "after that", "finally", "in that order", "in order X, Y" bind the
#   order of moves; a plain list joined by "and" does not.
# - a stack "in order A, B, C" lists bottom -> top.
# - "random (free) surface" is any surface zone: only the multiset over all zones is known.
# - each cube moves only as often as the text needs (exact move counts).

# ---------------------------------------------------------------- C1 Color sorting
- id: T01
  class: C1
  text: "Sort all cubes by color: place two red cubes on red plane (both from center), two green cubes on green plane (one from center and one from right), and two blue cubes on blue plane (one from center and one from right)."
  expect:
    final: &sorted
      red plane: [red, red]
      green plane: [green, green]
      blue plane: [blue, blue]
    moves: 6
    order:
      - count: {color: red, from: center, to: red plane}
        equals: 2
      - count: {color: green, from: center, to: green plane}
        equals: 1
      - count: {color: green, from: right, to: green plane}
        equals: 1
      - count: {color: blue, from: center, to: blue plane}
        equals: 1
      - count: {color: blue, from: right, to: blue plane}
        equals: 1
- id: T06
  class: C1
  text: Pick and place only cubes from the right zone first, then complete color sorting for all remaining cubes.
  note: The right-zone cubes go straight to their matching planes; the rest of the sort follows.
  expect:
    final: *sorted
    moves: 6
    order:
      - first: [{from: right}, {from: right}]
- id: T07
  class: C1
  text: Place all red cubes first, then all green cubes, then all blue cubes, each to matching color plane.
  expect:
    final: *sorted
    moves: 6
    order:
      - before: [{color: red}, {color: green}]
      - before: [{color: green}, {color: blue}]
- id: T11
  class: C1
  text: Sort all cubes by color. Use center zone cubes before right zone cubes whenever both options exist.
  note: Read per colour; both options exist only for green and blue (the reds are all in center).
  expect:
    final: *sorted
    moves: 6
    order:
      - before: [{color: green, from: center}, {color: green, from: right}]
      - before: [{color: blue, from: center}, {color: blue, from: right}]
- id: T12
  class: C1
  text: Move one blue cube to blue plane, one green cube to green plane, one red cube to red plane. Then finish sorting the remaining cubes.
  note: The three listed moves open the sequence; a comma list is not an order, so they may come in any order among themselves.
  expect:
    final: *sorted
    moves: 6
    order:
      - first: [{color: blue, to: blue plane}, {color: green, to: green plane}, {color: red, to: red plane}]
        any_order: true
- id: T31
  class: C1
  text: Sort all cubes by color. Always use right zone cubes before center zone cubes whenever both options exist.
  note: Read per colour; both options exist only for green and blue.
  expect:
    final: *sorted
    moves: 6
    order:
      - before: [{color: green, from: right}, {color: green, from: center}]
      - before: [{color: blue, from: right}, {color: blue, from: center}]
- id: T32
  class: C1
  text: Sort all cubes by color. Complete the blue plane first, then the green plane, and finally the red plane.
  expect:
    final: *sorted
    moves: 6
    order:
      - before: [{to: blue plane}, {to: green plane}]
      - before: [{to: green plane}, {to: red plane}]
- id: T33
  class: C1
  text: First move one red cube to red plane, one green cube to green plane, and one blue cube to blue plane. Then finish sorting all remaining cubes by color.
  note: As in T12, the listed moves open the sequence, in any order among themselves.
  expect:
    final: *sorted
    moves: 6
    order:
      - first: [{color: red, to: red plane}, {color: green, to: green plane}, {color: blue, to: blue plane}]
        any_order: true
- id: T34
  class: C1
  text: Sort all cubes by color. Finish all center zone cubes first, then sort the remaining right zone cubes.
  expect:
    final: *sorted
    moves: 6
    order:
      - before: [{from: center}, {from: right}]
- id: T35
  class: C1
  text: Sort all cubes by color. Build the red stack first, then the green stack, and finally the blue stack.
  expect:
    final: *sorted
    moves: 6
    order:
      - before: [{to: red plane}, {to: green plane}]
      - before: [{to: green plane}, {to: blue plane}]
- id: T36
  class: C1
  text: First move both right-zone cubes to their matching color planes. After that, sort all remaining center-zone cubes by color.
  expect:
    final: *sorted
    moves: 6
    order:
      - first: [{from: right}, {from: right}]
- id: T37
  class: C1
  text: Sort all cubes by color. Place all non-red cubes first, then place both red cubes on red plane.
  expect:
    final: *sorted
    moves: 6
    order:
      - last: [{color: red, to: red plane}, {color: red, to: red plane}]
- id: T49
  class: C1
  text: Complete full color sorting, but process center-zone cubes first and only then process right-zone cubes, while still finishing with two cubes on each matching color plane.
  expect:
    final: *sorted
    moves: 6
    order:
      - before: [{from: center}, {from: right}]
- id: T50
  class: C1
  text: Sort all cubes by color and prioritize building the blue stack before the green stack and the red stack.
  note: Only blue is put first; the text does not order green against red.
  expect:
    final: *sorted
    moves: 6
    order:
      - before: [{to: blue plane}, {to: [green plane, red plane]}]
- id: T51
  class: C1
  text: First place one cube of each color onto its matching plane, then place the remaining three cubes so that each color plane ends with two cubes.
  note: The colours of the first three placements may come in any order.
  expect:
    final: *sorted
    moves: 6
    order:
      - first: [{color: red, to: red plane}, {color: green, to: green plane}, {color: blue, to: blue plane}]
        any_order: true
- id: T52
  class: C1
  text: "Perform complete color sorting with this sequence constraint: finish all green placements before any blue placement, and finish all blue placements before the second red placement."
  expect:
    final: *sorted
    moves: 6
    order:
      - before: [{to: green plane}, {to: blue plane}]
      - before: [{to: blue plane}, {to: red plane, index: 2}]
- id: T53
  class: C1
  text: Sort cubes to matching planes while taking at least one cube from the right zone before finishing the final placement on each color plane.
  note: For each colour plane, some right-zone cube has been moved before that plane's last placement.
  expect:
    final: *sorted
    moves: 6
    order:
      - before: [{from: right, index: 1}, {to: red plane, index: -1}]
      - before: [{from: right, index: 1}, {to: green plane, index: -1}]
      - before: [{from: right, index: 1}, {to: blue plane, index: -1}]
- id: T54
  class: C1
  text: Create complete color stacks and ensure the first two placements are red to red plane and green to green plane before continuing with the remaining cubes.
  note: The two opening placements are joined by "and", which does not order them.
  expect:
    final: *sorted
    moves: 6
    order:
      - first: [{color: red, to: red plane}, {color: green, to: green plane}]
        any_order: true
- id: T55
  class: C1
  text: Sort all cubes by color, starting with both center red cubes, then complete the green and blue planes with the remaining cubes.
  expect:
    final: *sorted
    moves: 6
    order:
      - first: [{color: red, from: center}, {color: red, from: center}]
- id: T56
  class: C1
  text: Sort all cubes by color and handle all right-zone cubes consecutively in the middle of the sequence, not at the end.
  note: '"In the middle" is read as neither the first nor the last moves.'
  expect:
    final: *sorted
    moves: 6
    order:
      - consecutive: {from: right}
        not_first: true
        not_last: true
- id: T57
  class: C1
  text: "Carry out full color sorting and force this high-level order: initialize red stack, then complete green stack, then complete blue stack, while keeping final counts correct."
  note: '"Initialize red stack" is the first red placement; the second red cube may come at any point after it.'
  expect:
    final: *sorted
    moves: 6
    order:
      - first: [{color: red, to: red plane}]
      - before: [{to: green plane}, {to: blue plane}]
- id: T58
  class: C1
  text: Sort all cubes by color, but alternate destination planes as much as possible so that two consecutive placements to the same plane are avoided until unavoidable.
  note: With two cubes per plane no two consecutive placements need share a plane.
  expect:
    final: *sorted
    moves: 6
    order:
      - no_repeat: to

# ---------------------------------------------------- C2 Sort + stack manipulation
- id: T02
  class: C2
  text: Sort all cubes by color, then unstack one cube from each color stack and place each picked cube on random free surface positions.
  expect:
    final: &one_each_rest_surface
      red plane: [red]
      green plane: [green]
      blue plane: [blue]
      storage area: []
      surface: [red, green, blue]
    moves: 9
    order:
      - before: [{from: surface}, {from: any plate}]
      - count: {from: [red plane, green plane, blue plane], to: surface}
        equals: 3
- id: T03
  class: C2
  text: First sort all cubes to matching color planes. Then move one top cube from red plane stack to green plane.
  expect:
    final:
      red plane: [red]
      green plane: [green, green, red]
      blue plane: [blue, blue]
    moves: 7
    order:
      - last: [{color: red, from: red plane, to: green plane}]
- id: T08
  class: C2
  text: Sort cubes by color. After sorting, move one green cube from green plane to random surface, then return it back to green plane.
  expect:
    final: *sorted
    moves: 8
    order:
      - last: [{color: green, from: green plane, to: surface}, {color: green, from: surface, to: green plane}]
      - same_cube: [{from: green plane}, {to: green plane, index: -1}]
- id: T09
  class: C2
  text: Sort cubes by color. After sorting, unstack blue top cube to random surface, then unstack red top cube to random surface.
  expect:
    final:
      red plane: [red]
      green plane: [green, green]
      blue plane: [blue]
      storage area: []
      surface: [red, blue]
    moves: 8
    order:
      - last: [{color: blue, from: blue plane, to: surface}, {color: red, from: red plane, to: surface}]
- id: T13
  class: C2
  text: Sort all cubes by color, then clear all three stacks by moving one cube from each stack to random surface.
  note: '"Clear" is bounded by "one cube from each stack": each plate keeps one cube.'
  expect:
    final: *one_each_rest_surface
    moves: 9
    order:
      - before: [{from: surface}, {from: any plate}]
      - count: {from: [red plane, green plane, blue plane], to: surface}
        equals: 3
- id: T14
  class: C2
  text: "Create full color sorting first. Then perform reverse unstacking order: blue stack, green stack, red stack; place each removed cube on random surface."
  expect:
    final: *one_each_rest_surface
    moves: 9
    order:
      - last: [{color: blue, from: blue plane, to: surface}, {color: green, from: green plane, to: surface}, {color: red, from: red plane, to: surface}]
- id: T15
  class: C2
  text: Create three color stacks on matching planes, then move one cube from each stack to red plane in order green, blue, red.
  note: The third step takes the top of the red stack and puts it back on the red plane, which moves nothing; only the green and blue cubes change plate.
  expect:
    final:
      red plane: [red, red, green, blue]
      green plane: [green]
      blue plane: [blue]
    moves: 8
    order:
      - last: [{color: green, from: green plane, to: red plane}, {color: blue, from: blue plane, to: red plane}]
- id: T16
  class: C2
  text: Sort all cubes by color, then move one top red cube from red stack to storage area.
  expect:
    final:
      red plane: [red]
      green plane: [green, green]
      blue plane: [blue, blue]
      storage area: [red]
    moves: 7
    order:
      - last: [{color: red, from: red plane, to: storage area}]
- id: T20
  class: C2
  text: First sort all cubes by color. Then move one top blue cube from blue stack to storage area, and after that move the same blue cube from storage area to red plane.
  expect:
    final:
      red plane: [red, red, blue]
      green plane: [green, green]
      blue plane: [blue]
      storage area: []
    moves: 8
    order:
      - last: [{color: blue, from: blue plane, to: storage area}, {color: blue, from: storage area, to: red plane}]
      - same_cube: [{to: storage area}, {from: storage area}]
- id: T23
  class: C2
  text: Sort all cubes by color. Then move one top cube from blue stack, one from green stack, and one from red stack to storage area in that order.
  expect:
    final:
      red plane: [red]
      green plane: [green]
      blue plane: [blue]
      storage area: [blue, green, red]
    moves: 9
    order:
      - last: [{from: blue plane, to: storage area}, {from: green plane, to: storage area}, {from: red plane, to: storage area}]
- id: T26
  class: C2
  text: First create full color stacks. Then move one top green cube from green stack to storage area, and return it back to green plane.
  expect:
    final: *sorted
    moves: 8
    order:
      - last: [{color: green, from: green plane, to: storage area}, {color: green, from: storage area, to: green plane}]
      - same_cube: [{to: storage area}, {from: storage area}]
- id: T29
  class: C2
  text: First sort all cubes by color. Then move one top red cube and one top blue cube to storage area. After that, return blue to blue plane and red to red plane.
  note: The two cubes may go to storage in either order; they come back top first.
  expect:
    final: *sorted
    moves: 10
    order:
      - last: [{to: storage area}, {to: storage area}, {from: storage area}, {from: storage area}]
      - count: {color: red, from: red plane, to: storage area}
        equals: 1
      - count: {color: blue, from: blue plane, to: storage area}
        equals: 1
- id: T59
  class: C2
  text: First complete full color sorting. Then remove one top blue cube to random surface and one top green cube to random surface, in that order.
  expect:
    final:
      red plane: [red, red]
      green plane: [green]
      blue plane: [blue]
      storage area: []
      surface: [green, blue]
    moves: 8
    order:
      - last: [{color: blue, from: blue plane, to: surface}, {color: green, from: green plane, to: surface}]
- id: T60
  class: C2
  text: Sort all cubes by color. After sorting, move one top red cube from red stack to green plane, then move one top green cube from green stack to blue plane.
  note: Once the red cube lands on the green stack no green cube is on top of it, so the last step cannot be done as written; the planner must refuse instead of moving extra cubes.
  expect:
    refused: true
    reason_contains: [green]
- id: T61
  class: C2
  text: Complete color sorting first. Then unstack one cube from each color stack and place all three removed cubes on random surface positions in order red, green, blue.
  expect:
    final: *one_each_rest_surface
    moves: 9
    order:
      - last: [{color: red, from: red plane, to: surface}, {color: green, from: green plane, to: surface}, {color: blue, from: blue plane, to: surface}]
- id: T62
  class: C2
  text: Sort by color; afterward, move one top green cube from green stack to storage area and immediately return that same cube to green plane.
  expect:
    final: *sorted
    moves: 8
    order:
      - last: [{color: green, from: green plane, to: storage area}, {color: green, from: storage area, to: green plane}]
      - same_cube: [{to: storage area}, {from: storage area}]
- id: T63
  class: C2
  text: Build complete color stacks, then clear only the blue and red stacks by moving one top cube from each to random surface.
  note: The text does not order the blue and red removals.
  expect:
    final:
      red plane: [red]
      green plane: [green, green]
      blue plane: [blue]
      storage area: []
      surface: [red, blue]
    moves: 8
    order:
      - last: [{color: blue, from: blue plane, to: surface}, {color: red, from: red plane, to: surface}]
        any_order: true
- id: T64
  class: C2
  text: Fully sort all cubes. Then remove one top cube from red stack to storage area, one top cube from blue stack to storage area, and return blue first and red second to their matching planes.
  expect:
    final: *sorted
    moves: 10
    order:
      - last: [{color: red, from: red plane, to: storage area}, {color: blue, from: blue plane, to: storage area}, {color: blue, from: storage area, to: blue plane}, {color: red, from: storage area, to: red plane}]
- id: T65
  class: C2
  text: Perform complete sorting. Then move one top cube from each stack onto red plane in order blue, green, red.
  note: The last step takes the red stack's top and puts it back on the red plane, which moves nothing.
  expect:
    final:
      red plane: [red, red, blue, green]
      green plane: [green]
      blue plane: [blue]
    moves: 8
    order:
      - last: [{color: blue, from: blue plane, to: red plane}, {color: green, from: green plane, to: red plane}]
- id: T66
  class: C2
  text: Sort all cubes by color, then move one top red cube to random surface, pick it again from random surface, and place it back on red plane.
  expect:
    final: *sorted
    moves: 8
    order:
      - last: [{color: red, from: red plane, to: surface}, {color: red, from: surface, to: red plane}]
      - same_cube: [{from: red plane}, {to: red plane, index: -1}]
- id: T67
  class: C2
  text: First create full color stacks. Next, unstack one top green cube to storage area and one top blue cube to storage area; finally return both to matching planes in reverse order.
  expect:
    final: *sorted
    moves: 10
    order:
      - last: [{color: green, from: green plane, to: storage area}, {color: blue, from: blue plane, to: storage area}, {color: blue, from: storage area, to: blue plane}, {color: green, from: storage area, to: green plane}]
- id: T68
  class: C2
  text: After full sorting, move one top cube from green stack to random surface and one top cube from red stack to random surface, then move only the green cube back to green plane.
  note: The two removals are joined by "and" and may come in either order; the green cube's return comes last.
  expect:
    final:
      red plane: [red]
      green plane: [green, green]
      blue plane: [blue, blue]
      storage area: []
      surface: [red]
    moves: 9
    order:
      - last: [{color: green, from: green plane, to: surface}, {color: red, from: red plane, to: surface}, {color: green, from: surface, to: green plane}]
        any_order: true
      - nth: -1
        move: {color: green, from: surface, to: green plane}
      - same_cube: [{from: green plane}, {to: green plane, index: -1}]

# ------------------------------------------------------ C3 Mixed-stack construction
- id: T04
  class: C3
  text: "Build one mixed stack on red plane in this order from bottom to top: red, green, blue. Use one cube per color only."
  expect:
    final:
      red plane: [red, green, blue]
      green plane: []
      blue plane: []
      storage area: []
      surface: [red, green, blue]
    moves: 3
- id: T05
  class: C3
  text: "Build two mixed stacks: first stack on red plane with red then green then blue; second stack on blue plane with red then green then blue."
  expect:
    final:
      red plane: [red, green, blue]
      green plane: []
      blue plane: [red, green, blue]
      storage area: []
      surface: []
    moves: 6
    order:
      - before: [{to: red plane}, {to: blue plane}]
- id: T17
  class: C3
  text: Build a mixed stack on storage plane in order red, blue, green. Use one cube per color only.
  expect:
    final:
      red plane: []
      green plane: []
      blue plane: []
      storage area: [red, blue, green]
      surface: [red, green, blue]
    moves: 3
- id: T19
  class: C3
  text: Build a temporary storage stack in order green, blue using one cube of each color. Then move blue to blue plane and green to green plane. Leave all other cubes untouched.
  expect:
    final:
      red plane: []
      green plane: [green]
      blue plane: [blue]
      storage area: []
      surface: [red, red, green, blue]
    moves: 4
    order:
      - first: [{color: green, from: surface, to: storage area}, {color: blue, from: surface, to: storage area}, {color: blue, from: storage area, to: blue plane}, {color: green, from: storage area, to: green plane}]
- id: T22
  class: C3
  text: Build one mixed stack on green plane in order green, red, blue. Use one cube per color only.
  expect:
    final:
      red plane: []
      green plane: [green, red, blue]
      blue plane: []
      storage area: []
      surface: [red, green, blue]
    moves: 3
- id: T27
  class: C3
  text: Build a mixed stack on storage plane in order blue, green, red. Then move only the top red cube from storage area to red plane. Leave the other storage cubes in place.
  expect:
    final:
      red plane: [red]
      green plane: []
      blue plane: []
      storage area: [blue, green]
      surface: [red, green, blue]
    moves: 4
    order:
      - last: [{color: red, from: storage area, to: red plane}]
- id: T38
  class: C3
  text: Build one mixed stack on blue plane in order blue, red, green. Use one cube per color only.
  expect:
    final:
      red plane: []
      green plane: []
      blue plane: [blue, red, green]
      storage area: []
      surface: [red, green, blue]
    moves: 3
- id: T39
  class: C3
  text: Build one mixed stack on storage plane in order green, red, blue. Use one cube per color only.
  expect:
    final:
      red plane: []
      green plane: []
      blue plane: []
      storage area: [green, red, blue]
      surface: [red, green, blue]
    moves: 3
- id: T40
  class: C3
  text: "Build two mixed stacks: one on storage plane in order red, blue, green, and one on green plane in order green, blue."
  note: The text does not say which stack is built first.
  expect:
    final:
      red plane: []
      green plane: [green, blue]
      blue plane: []
      storage area: [red, blue, green]
      surface: [red]
    moves: 5
- id: T41
  class: C3
  text: Build one mixed stack on blue plane in order red, green, blue. Use one cube per color only.
  expect:
    final:
      red plane: []
      green plane: []
      blue plane: [red, green, blue]
      storage area: []
      surface: [red, green, blue]
    moves: 3
- id: T42
  class: C3
  text: Build a temporary mixed stack on storage plane in order blue, green. Use one cube of each color only and leave all other cubes unchanged.
  expect:
    final:
      red plane: []
      green plane: []
      blue plane: []
      storage area: [blue, green]
      surface: [red, red, green, blue]
    moves: 2
- id: T43
  class: C3
  text: Build one mixed stack on red plane in order green, blue, red. Use one cube per color only.
  expect:
    final:
      red plane: [green, blue, red]
      green plane: []
      blue plane: []
      storage area: []
      surface: [red, green, blue]
    moves: 3
- id: T69
  class: C3
  text: Build one mixed stack on red plane in order blue, green, red. Use one cube per color only and stop after stack is built.
  expect:
    final:
      red plane: [blue, green, red]
      green plane: []
      blue plane: []
      storage area: []
      surface: [red, green, blue]
    moves: 3
- id: T70
  class: C3
  text: Build one mixed stack on storage plane in order red, green, blue. Use one cube per color only and stop after final placement.
  expect:
    final:
      red plane: []
      green plane: []
      blue plane: []
      storage area: [red, green, blue]
      surface: [red, green, blue]
    moves: 3
- id: T71
  class: C3
  text: Build one mixed stack on blue plane in order green, red, blue. Use one cube per color only.
  expect:
    final:
      red plane: []
      green plane: []
      blue plane: [green, red, blue]
      storage area: []
      surface: [red, green, blue]
    moves: 3
- id: T72
  class: C3
  text: "Build two mixed stacks: first on red plane in order red, blue, green; second on storage plane in order green, blue. Use one cube per listed color in each stack and stop."
  expect:
    final:
      red plane: [red, blue, green]
      green plane: []
      blue plane: []
      storage area: [green, blue]
      surface: [red]
    moves: 5
    order:
      - before: [{to: red plane}, {to: storage area}]
- id: T73
  class: C3
  text: Construct a temporary mixed stack on storage plane in order blue, red. Use one cube of each color only and leave all other cubes untouched.
  expect:
    final:
      red plane: []
      green plane: []
      blue plane: []
      storage area: [blue, red]
      surface: [red, green, green, blue]
    moves: 2
- id: T74
  class: C3
  text: Build one mixed stack on green plane in order blue, green, red, using one cube per color only, and do not perform any unstacking action afterward.
  expect:
    final:
      red plane: []
      green plane: [blue, green, red]
      blue plane: []
      storage area: []
      surface: [red, green, blue]
    moves: 3
    order:
      - count: {from: any plate}
        equals: 0
- id: T75
  class: C3
  text: Build one mixed stack on storage plane in order green, blue, red. Use one cube per color only and stop.
  expect:
    final:
      red plane: []
      green plane: []
      blue plane: []
      storage area: [green, blue, red]
      surface: [red, green, blue]
    moves: 3
- id: T76
  class: C3
  text: "Create two build-only stacks: one on blue plane in order blue, red; one on green plane in order green, blue. Do not move cubes from built stacks."
  expect:
    final:
      red plane: []
      green plane: [green, blue]
      blue plane: [blue, red]
      storage area: []
      surface: [red, green]
    moves: 4
    order:
      - count: {from: any plate}
        equals: 0
- id: T77
  class: C3
  text: Build one mixed stack on red plane in order red, green, blue using one cube per color, then end the plan.
  expect:
    final:
      red plane: [red, green, blue]
      green plane: []
      blue plane: []
      storage area: []
      surface: [red, green, blue]
    moves: 3
- id: T78
  class: C3
  text: Build one mixed stack on storage plane in order blue, green, red and one mixed stack on blue plane in order red, blue. Use only surface cubes to build both stacks.
  expect:
    final:
      red plane: []
      green plane: []
      blue plane: [red, blue]
      storage area: [blue, green, red]
      surface: [green]
    moves: 5
    order:
      - count: {from: any plate}
        equals: 0

# ------------------------------------------------------------- C4 Storage-mediated
- id: T10
  class: C4
  text: Make an intermediate mixed stack on storage plane in order blue, red, green. Then move each cube from that mixed stack in storage area to matching color plane.
  note: No sorting of the other cubes is asked for; the stack is unloaded top first.
  expect:
    final:
      red plane: [red]
      green plane: [green]
      blue plane: [blue]
      storage area: []
      surface: [red, green, blue]
    moves: 6
    order:
      - first: [{color: blue, from: surface, to: storage area}, {color: red, from: surface, to: storage area}, {color: green, from: surface, to: storage area}, {color: green, from: storage area, to: green plane}, {color: red, from: storage area, to: red plane}, {color: blue, from: storage area, to: blue plane}]
- id: T18
  class: C4
  text: Move both cubes from right zone to storage area first. Then move those storage cubes to matching color planes. After that, sort the remaining center cubes.
  expect:
    final: *sorted
    moves: 8
    order:
      - first: [{from: right, to: storage area}, {from: right, to: storage area}, {from: storage area}, {from: storage area}]
- id: T21
  class: C4
  text: Move one red cube and one green cube to storage area first. Then return them to matching planes. After that, finish sorting the remaining cubes by color.
  note: The text does not order the red and green cubes; they come back top first.
  expect:
    final: *sorted
    moves: 8
    order:
      - first: [{to: storage area}, {to: storage area}, {from: storage area}, {from: storage area}]
      - count: {color: red, to: storage area}
        equals: 1
      - count: {color: green, to: storage area}
        equals: 1
- id: T24
  class: C4
  text: Build a mixed stack on storage plane in order red, green, blue. Then unstack it to random surface positions in order blue, green, red.
  expect:
    final:
      red plane: []
      green plane: []
      blue plane: []
      storage area: []
      surface: [red, red, green, green, blue, blue]
    moves: 6
    order:
      - first: [{color: red, from: surface, to: storage area}, {color: green, from: surface, to: storage area}, {color: blue, from: surface, to: storage area}, {color: blue, from: storage area, to: surface}, {color: green, from: storage area, to: surface}, {color: red, from: storage area, to: surface}]
- id: T25
  class: C4
  text: Move both right-zone cubes to storage area. Then move them from storage area to matching planes. Finally, sort all remaining cubes from center zone.
  expect:
    final: *sorted
    moves: 8
    order:
      - first: [{from: right, to: storage area}, {from: right, to: storage area}, {from: storage area}, {from: storage area}]
- id: T28
  class: C4
  text: Move one blue cube from center zone, one green cube from right zone, and one red cube from center zone to storage area in that order. Then move them from storage area to matching planes in reverse order.
  note: No sorting of the other cubes is asked for.
  expect:
    final:
      red plane: [red]
      green plane: [green]
      blue plane: [blue]
      storage area: []
      center: [red, green]
      right: [blue]
      surface: [red, green, blue]
    moves: 6
    order:
      - first: [{color: blue, from: center, to: storage area}, {color: green, from: right, to: storage area}, {color: red, from: center, to: storage area}, {color: red, from: storage area, to: red plane}, {color: green, from: storage area, to: green plane}, {color: blue, from: storage area, to: blue plane}]
- id: T30
  class: C4
  text: Build a temporary two-cube stack on storage plane in order green, blue using one cube of each color. Then move blue to blue plane and green to green plane. Finally, sort the remaining cubes by color.
  expect:
    final: *sorted
    moves: 8
    order:
      - first: [{color: green, to: storage area}, {color: blue, to: storage area}, {color: blue, from: storage area, to: blue plane}, {color: green, from: storage area, to: green plane}]
- id: T44
  class: C4
  text: Move one red cube from center zone and one blue cube from right zone to storage area in that order. Then move blue to blue plane and red to red plane. Finally, sort the remaining cubes by color.
  expect:
    final: *sorted
    moves: 8
    order:
      - first: [{color: red, from: center, to: storage area}, {color: blue, from: right, to: storage area}, {color: blue, from: storage area, to: blue plane}, {color: red, from: storage area, to: red plane}]
- id: T45
  class: C4
  text: Move one green cube and one blue cube from center zone to storage area. Then move them from storage area to matching planes. After that, sort the remaining cubes by color.
  note: The text does not order the green and blue cubes.
  expect:
    final: *sorted
    moves: 8
    order:
      - first: [{from: center, to: storage area}, {from: center, to: storage area}, {from: storage area}, {from: storage area}]
      - count: {color: green, from: center, to: storage area}
        equals: 1
      - count: {color: blue, from: center, to: storage area}
        equals: 1
- id: T46
  class: C4
  text: Build a temporary storage stack in order red, green using one cube of each color. Then move green to green plane and red to red plane. Finally, sort the remaining cubes by color.
  expect:
    final: *sorted
    moves: 8
    order:
      - first: [{color: red, to: storage area}, {color: green, to: storage area}, {color: green, from: storage area, to: green plane}, {color: red, from: storage area, to: red plane}]
- id: T47
  class: C4
  text: Move both blue cubes to storage area one after another. Then move both blue cubes from storage area to blue plane. After that, sort all red and green cubes by color.
  expect:
    final: *sorted
    moves: 8
    order:
      - first: [{color: blue, to: storage area}, {color: blue, to: storage area}, {color: blue, from: storage area, to: blue plane}, {color: blue, from: storage area, to: blue plane}]
- id: T48
  class: C4
  text: Move one red cube and one green cube to storage area first. Then move them to matching planes in reverse order. Finally, sort the remaining cubes by color.
  expect:
    final: *sorted
    moves: 8
    order:
      - first: [{to: storage area}, {to: storage area}, {from: storage area}, {from: storage area}]
      - count: {color: red, to: storage area}
        equals: 1
      - count: {color: green, to: storage area}
        equals: 1
      - same_cube: [{to: storage area, index: 1}, {from: storage area, index: 2}]
      - same_cube: [{to: storage area, index: 2}, {from: storage area, index: 1}]
- id: T79
  class: C4
  text: Move one red cube and one blue cube to storage area. Then move red to red plane and blue to blue plane. Finally, sort remaining cubes by color.
  note: Neither "and" list is ordered; read strictly, red first to storage and red first back would contradict the stack, so only the phases are binding.
  expect:
    final: *sorted
    moves: 8
    order:
      - first: [{to: storage area}, {to: storage area}, {from: storage area}, {from: storage area}]
      - count: {color: red, to: storage area}
        equals: 1
      - count: {color: blue, to: storage area}
        equals: 1
- id: T80
  class: C4
  text: Move one green cube from center zone and one blue cube from right zone to storage area in that order; then move them to matching planes in reverse order; then sort all remaining cubes.
  expect:
    final: *sorted
    moves: 8
    order:
      - first: [{color: green, from: center, to: storage area}, {color: blue, from: right, to: storage area}, {color: blue, from: storage area, to: blue plane}, {color: green, from: storage area, to: green plane}]
- id: T81
  class: C4
  text: First move both right-zone cubes into storage area. Next, move those two cubes from storage to their matching planes. Finally, finish sorting center-zone cubes by color.
  expect:
    final: *sorted
    moves: 8
    order:
      - first: [{from: right, to: storage area}, {from: right, to: storage area}, {from: storage area}, {from: storage area}]
- id: T82
  class: C4
  text: Move one red cube to storage area, then one green cube to storage area, then one blue cube to storage area. After staging all three, return them from storage to matching planes in order blue, green, red.
  note: No sorting of the other cubes is asked for.
  expect:
    final:
      red plane: [red]
      green plane: [green]
      blue plane: [blue]
      storage area: []
      surface: [red, green, blue]
    moves: 6
    order:
      - first: [{color: red, to: storage area}, {color: green, to: storage area}, {color: blue, to: storage area}, {color: blue, from: storage area, to: blue plane}, {color: green, from: storage area, to: green plane}, {color: red, from: storage area, to: red plane}]
- id: T83
  class: C4
  text: Move one blue cube to storage area and immediately move it to blue plane; then move one green cube to storage area and immediately move it to green plane; then sort all remaining cubes by color.
  expect:
    final: *sorted
    moves: 8
    order:
      - first: [{color: blue, to: storage area}, {color: blue, from: storage area, to: blue plane}, {color: green, to: storage area}, {color: green, from: storage area, to: green plane}]
- id: T84
  class: C4
  text: Stage one red and one green cube in storage area, return green first then red to matching planes, and then perform full sorting for all cubes not yet sorted.
  note: Green can come back first only if it went in last.
  expect:
    final: *sorted
    moves: 8
    order:
      - first: [{color: red, to: storage area}, {color: green, to: storage area}, {color: green, from: storage area, to: green plane}, {color: red, from: storage area, to: red plane}]
- id: T85
  class: C4
  text: Place one green cube into storage area, place one blue cube into storage area, then move both from storage to matching planes and finish by sorting both red cubes to red plane.
  note: Only the red cubes are sorted at the end; the other green and blue cubes stay where they are.
  expect:
    final:
      red plane: [red, red]
      green plane: [green]
      blue plane: [blue]
      storage area: []
      surface: [green, blue]
    moves: 6
    order:
      - first: [{color: green, to: storage area}, {color: blue, to: storage area}, {color: blue, from: storage area, to: blue plane}, {color: green, from: storage area, to: green plane}, {color: red, to: red plane}, {color: red, to: red plane}]
- id: T86
  class: C4
  text: Move one red cube and one blue cube from center zone to storage area; move blue to blue plane and red to red plane; then complete sorting of all remaining cubes.
  note: As in T79 only the phases are binding.
  expect:
    final: *sorted
    moves: 8
    order:
      - first: [{from: center, to: storage area}, {from: center, to: storage area}, {from: storage area}, {from: storage area}]
      - count: {color: red, from: center, to: storage area}
        equals: 1
      - count: {color: blue, from: center, to: storage area}
        equals: 1
- id: T87
  class: C4
  text: Move one green cube from right zone and one red cube from center zone to storage area, return them to matching planes, and then sort the remaining cubes by color.
  expect:
    final: *sorted
    moves: 8
    order:
      - first: [{to: storage area}, {to: storage area}, {from: storage area}, {from: storage area}]
      - count: {color: green, from: right, to: storage area}
        equals: 1
      - count: {color: red, from: center, to: storage area}
        equals: 1
- id: T88
  class: C4
  text: Use storage area as temporary buffer for one blue cube and one green cube, then place those cubes on matching planes, and finally perform complete color sorting for any cubes still on the surface.
  expect:
    final: *sorted
    moves: 8
    order:
      - first: [{to: storage area}, {to: storage area}, {from: storage area}, {from: storage area}]
      - count: {color: blue, to: storage area}
        equals: 1
      - count: {color: green, to: storage area}
        equals: 1
