# Goal tasks for benchmarks/goal_benchmark.py: a starting scene and a goal (the task
# program's goal form, docs/goals.md). "reachable: false" marks goals that must be refused.
# Colours: r = red, g = green, b = blue (expanded by the benchmark).
tasks:
  # --- stacks on empty and occupied plates ---------------------------------------------
  - id: stack-empty
    scene: {center: [r, g, b]}
    goal: [{kind: stack, at: blue plane, cubes: [r, g, b]}]
  - id: stack-occupied-br
    scene: {center: [r, g, b], blue plane: [b, r]}
    goal: [{kind: stack, at: blue plane, cubes: [r, g, b]}]
  - id: stack-from-plates
    scene: {red plane: [b], green plane: [r, g], left: [g]}
    goal: [{kind: stack, at: storage area, cubes: [g, r, b]}]
  - id: stack-buried-blue
    scene: {storage area: [b, r, g], center: [r]}
    goal: [{kind: stack, at: red plane, cubes: [b, r]}]
  - id: stack-keep-prefix
    scene: {green plane: [r, b, r], center: [g, g]}
    goal: [{kind: stack, at: green plane, cubes: [r, g, g]}]
  - id: stack-reverse-rgbr
    scene: {storage area: [r, g, b, r]}
    goal: [{kind: stack, at: storage area, cubes: [r, b, g, r]}]
  - id: stack-move-whole-keep-order
    scene: {storage area: [g, r, g], center: [b]}
    goal: [{kind: stack, at: green plane, cubes: [g, r, g]}]
  - id: stack-ids-keep-order
    scene: {storage area: [g, r, g], center: [b]}
    goal: [{kind: stack, at: green plane, cubes: [green-1, red-1, green-2]}]
  - id: stack-4-mixed
    scene: {red plane: [g, b], blue plane: [r, g], left: [r, b]}
    goal: [{kind: stack, at: red plane, cubes: [r, g, b, g]}]
  - id: stack-5
    scene: {center: [r, g, b], left: [r, g], storage area: [b]}
    goal: [{kind: stack, at: storage area, cubes: [r, g, b, r, g]}]
  - id: stack-6-occupied
    scene: {storage area: [g, g, b], center: [r, r, b]}
    goal: [{kind: stack, at: storage area, cubes: [r, g, b, r, g, b]}]
  - id: stack-6-from-stacks
    scene: {red plane: [b, g, r], green plane: [r, b, g]}
    goal: [{kind: stack, at: blue plane, cubes: [r, r, g, g, b, b]}]
  - id: two-stacks
    scene: {center: [r, g, b], left: [r, g, b]}
    goal: [{kind: stack, at: red plane, cubes: [r, g]}, {kind: stack, at: blue plane, cubes: [b, g, r]}]
  - id: swap-stacks
    scene: {red plane: [g, b], storage area: [b, r]}
    goal: [{kind: stack, at: red plane, cubes: [b, r]}, {kind: stack, at: storage area, cubes: [g, b]}]
  # --- sorting, deadlocks --------------------------------------------------------------
  - id: sort-surface
    scene: {center: [r, g], left: [b], right: [g, r]}
    goal: [{kind: sorted}]
  - id: sort-deadlock-3
    scene: {red plane: [g, b], green plane: [b, r], blue plane: [r, g]}
    goal: [{kind: sorted}]
  - id: sort-deadlock-2
    scene: {red plane: [g], green plane: [r]}
    goal: [{kind: sorted}]
  - id: sort-covered-blue
    scene: {green plane: [b, r], center: [b]}
    goal: [{kind: sorted, colors: [blue]}]
  - id: sort-storage-6
    scene: {storage area: [r, g, b, r, g, b]}
    goal: [{kind: sorted}]
  - id: sort-nine
    scene: {storage area: [r, g, b, r, g, b], center: [r, g, b]}
    goal: [{kind: sorted}]
  - id: sort-nine-mixed
    scene: {red plane: [g, r], green plane: [b, g, r], blue plane: [r, b], left: [g, b]}
    goal: [{kind: sorted}]
  - id: sort-nine-deadlock
    scene: {red plane: [g, b, r], green plane: [b, r, g], blue plane: [r, g, b]}
    goal: [{kind: sorted}]
  - id: mismatched
    scene: {center: [r, g, b], blue plane: [b, r]}
    goal: [{kind: sorted, mismatched: true}]
  - id: sort-reds-keep-green
    scene: {red plane: [g, b], center: [r, r]}
    goal: [{kind: sorted, colors: [red]}, {kind: keep, places: [green plane]}]
  # --- contents, only, counts, zones --------------------------------------------------
  - id: only-red-on-red
    scene: {red plane: [r, g, r], center: [b]}
    goal: [{kind: only, at: red plane, colors: [red]}]
  - id: only-red-at-least-one
    scene: {red plane: [g, b], center: [r]}
    goal: [{kind: only, at: red plane, colors: [red], at_least_one: true}]
  - id: contents-any-order
    scene: {green plane: [b, r], center: [g, g]}
    goal: [{kind: contents, at: green plane, cubes: [g, g, r]}]
  - id: count-two-each
    scene: {center: [r, r, g, g, b, b]}
    goal: [{kind: count, at: red plane, count: 2}, {kind: count, at: green plane, count: 2}, {kind: count, at: blue plane, count: 2}]
  - id: count-colour
    scene: {red plane: [r, g, r, r], left: [b]}
    goal: [{kind: count, at: red plane, color: red, count: 1}]
  - id: clear-plate
    scene: {blue plane: [r, g, b], center: [g]}
    goal: [{kind: contents, at: blue plane, cubes: []}]
  - id: clear-then-reds
    scene: {red plane: [r, g], center: [r, b]}
    goal: [{kind: contents, at: red plane, cubes: [r, r]}]
  - id: zone-contents
    scene: {left: [b], blue plane: [r, r]}
    goal: [{kind: contents, at: left, cubes: [r, r]}]
  - id: zone-and-plate
    scene: {storage area: [g, r, b], right: [r]}
    goal: [{kind: contents, at: right, cubes: [g]}, {kind: stack, at: red plane, cubes: [r, r]}]
  - id: keep-cube
    scene: {storage area: [b, r], center: [g, r]}
    goal: [{kind: stack, at: red plane, cubes: [r]}, {kind: keep, cubes: [red-1]}]
  - id: restore-layout
    scene: {red plane: [b, g], center: [r], storage area: [g]}
    goal: [{kind: stack, at: red plane, cubes: [red-1]}, {kind: stack, at: storage area, cubes: [green-2, green-1, blue-1]}]
  - id: nine-two-towers
    scene: {center: [r, g, b], left: [r, g, b], right: [r, g, b]}
    goal: [{kind: stack, at: red plane, cubes: [r, g, b, r]}, {kind: stack, at: blue plane, cubes: [b, g, r, b]}]
  - id: nine-buried
    scene: {storage area: [b, b, g, r, r, g], center: [r, g, b]}
    goal: [{kind: stack, at: green plane, cubes: [b, r, g]}]
  - id: nine-rebuild-6
    scene: {storage area: [r, g, b, r, g, b], center: [r, g, b]}
    goal: [{kind: stack, at: storage area, cubes: [b, g, r, b, g, r]}]
  - id: nine-only-and-count
    scene: {red plane: [b, r, g], green plane: [r, g, b], blue plane: [g, b, r]}
    goal: [{kind: only, at: red plane, colors: [red]}, {kind: count, at: green plane, color: green, count: 3}]
  - id: six-held
    scene: {center: [r, g, b], red plane: [b, g]}
    held: green
    goal: [{kind: sorted}]
  - id: stack-held
    scene: {center: [r, b], blue plane: [g]}
    held: red
    goal: [{kind: stack, at: blue plane, cubes: [r, g, b]}]
  - id: five-stack-tops
    scene: {red plane: [r, g], green plane: [g, b], blue plane: [b, r]}
    goal: [{kind: stack, at: storage area, cubes: [g, b, r]}]
  # --- the offline parser's goal clauses: clear, swap, hold only, restore ----------------
  # (each goal as the parser writes it for the sentence; docs/goals.md, "Goals in English")
  - id: say-clear-buried
    scene: {red plane: [b, r], storage area: [g, r, b], center: [g], left: [r]}
    goal: [{kind: contents, at: red plane, cubes: []}]
  - id: say-clear-two-plates
    scene: {red plane: [g], green plane: [r, b], blue plane: [b], right: [r, g]}
    goal: [{kind: contents, at: red plane, cubes: []}, {kind: contents, at: green plane, cubes: []}]
  - id: say-clear-zone
    scene: {red plane: [g], green plane: [r, b], blue plane: [b], right: [r, g]}
    goal: [{kind: contents, at: right, cubes: []}]
  - id: say-swap-three-two
    scene: {red plane: [b, r], storage area: [g, r, b], center: [g], left: [r]}
    goal: [{kind: stack, at: red plane, cubes: [g, r, b]}, {kind: stack, at: storage area, cubes: [b, r]}]
  - id: say-swap-with-empty
    scene: {storage area: [r, b, g, r], green plane: [b, g], top: [b]}
    goal: [{kind: stack, at: red plane, cubes: [r, b, g, r]}, {kind: contents, at: storage area, cubes: []}]
  - id: say-swap-one-and-two
    scene: {red plane: [g], green plane: [r, b], blue plane: [b], right: [r, g]}
    goal: [{kind: stack, at: green plane, cubes: [g]}, {kind: stack, at: red plane, cubes: [r, b]}]
  - id: say-swap-zones
    scene: {left: [r, b], right: [g], red plane: [g]}
    goal: [{kind: contents, at: left, cubes: [g]}, {kind: contents, at: right, cubes: [r, b]}]
  - id: say-only-storage-red
    scene: {red plane: [b, r], storage area: [g, r, b], center: [g], left: [r]}
    goal: [{kind: only, at: storage area, colors: [red]}]
  - id: say-only-two-colours
    scene: {red plane: [g], green plane: [r, b], blue plane: [b], right: [r, g]}
    goal: [{kind: only, at: green plane, colors: [green, blue]}]
  - id: say-restore-after-sort
    scene: {red plane: [r, r, r], green plane: [g, g], blue plane: [b, b]}
    goal:
      - {kind: stack, at: red plane, cubes: [b, r]}
      - {kind: contents, at: green plane, cubes: []}
      - {kind: contents, at: blue plane, cubes: []}
      - {kind: stack, at: storage area, cubes: [g, r, b]}
      - {kind: contents, at: left, cubes: [r]}
      - {kind: contents, at: right, cubes: []}
      - {kind: contents, at: top, cubes: []}
      - {kind: contents, at: bottom, cubes: []}
      - {kind: contents, at: center, cubes: [g]}
  - id: say-restore-after-gathering
    scene: {storage area: [g, r, b, b, r, g]}
    goal:
      - {kind: stack, at: red plane, cubes: [g]}
      - {kind: stack, at: green plane, cubes: [r, b]}
      - {kind: stack, at: blue plane, cubes: [b]}
      - {kind: contents, at: storage area, cubes: []}
      - {kind: contents, at: left, cubes: []}
      - {kind: contents, at: right, cubes: [r, g]}
      - {kind: contents, at: top, cubes: []}
      - {kind: contents, at: bottom, cubes: []}
      - {kind: contents, at: center, cubes: []}
  # --- unreachable -----------------------------------------------------------------------
  - id: seven-on-a-plate
    reachable: false
    scene: {center: [r, r, r, r], left: [r, r, r]}
    goal: [{kind: stack, at: red plane, cubes: [r, r, r, r, r, r, r]}]
  - id: too-many-green
    reachable: false
    scene: {center: [r, g, b]}
    goal: [{kind: stack, at: red plane, cubes: [g, g]}]
  - id: contradictory-counts
    reachable: false
    scene: {center: [r, g, b]}
    goal: [{kind: count, at: red plane, color: red, count: 1}, {kind: contents, at: red plane, cubes: []}]
  - id: kept-must-move
    reachable: false
    scene: {red plane: [g, r]}
    goal: [{kind: sorted}, {kind: keep, cubes: [green-1]}]
