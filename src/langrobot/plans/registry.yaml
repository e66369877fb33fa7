# The skill registry: the contract between planning and execution.
# Every name of a skill, parameter or allowed value in langrobot comes from this file:
# the LLM prompt, the plan JSON Schema, the validator and the tree builder are derived from it.
# Based on the thesis's Appendix 2, corrected to agree with Appendix 1 and Table 1:
#   TargetedSearch.zone also allows "storage"; PlaceCube.target_loc also allows "sort_planes".
# langrobot's additions beyond the thesis (every thesis plan stays valid):
#   TargetedSearch.zone also takes the four plate names (the top of that plate);
#   PlaceCube.target_loc also takes the five zone names (a free spot in that zone, seeded like random).
version: 1
skills:
  - name: ScanSearchArea
    class: langrobot.skills.scan_search_area.ScanSearchArea
    description: Scan the work area with the overhead camera and rebuild the scene map (plates and cubes by colour).
    params:
      colors:
        type: list[string]|string|null
        required: false
        allowed_values: [red, green, blue]
        description: Restrict the scan to these cube colours (default all).
    blackboard:
      reads: []
      writes: [scene_map, plane_pos, color_pos_dict, current_color_pos, stack_target_color, stack_pick_required]
    time_limit_s: 5.0

  - name: StackingInit
    class: langrobot.skills.stacking_init.StackingInit
    description: Start a colour sequence for stacking (does not move the robot).
    params:
      stack_color_order:
        type: list[string]|string
        required: true
        allowed_values: [red, green, blue]
        description: Colours to place, bottom to top.
      target_loc:
        type: string|null
        required: false
        allowed_values: [red plane, green plane, blue plane, storage area]
        description: Where the sequence's cubes go when a PlaceCube has no target_loc.
    blackboard:
      reads: []
      writes: [color_order, in_sequence, stack_index, stack_target_loc, current_color_pos, picked_up, current_color_source, stack_pick_required, stack_target_color]
    time_limit_s: 1.0

  - name: StackingAdvance
    class: langrobot.skills.stacking_advance.StackingAdvance
    description: Advance the stacking sequence to its next colour.
    params: {}
    blackboard:
      reads: [color_order, in_sequence, stack_index]
      writes: [stack_index]
    time_limit_s: 1.0

  - name: TargetedSearch
    class: langrobot.skills.targeted_search.TargetedSearch
    description: Select the next cube to pick from the scene map, by colour and zone; only an exposed (top) cube is ever selected.
    params:
      target_color:
        type: string|null
        required: false
        allowed_values: [red, green, blue]
        description: Colour of the cube; omitted means the active stacking sequence's colour, else any colour.
      zone:
        type: string|null
        required: false
        allowed_values: [left, right, top, bottom, center, any, stack, storage, red plane, green plane, blue plane, storage area]
        description: "Surface zone; any = every surface zone; stack = top of the red, green or blue plate stacks; storage = top of the storage stack; a plate name = the top of that plate's stack. Omitted means any."
    blackboard:
      reads: [scene_map, color_order, in_sequence, stack_index, color_pos_dict]
      writes: [current_color_pos, current_color_source]
    time_limit_s: 1.0

  - name: PickUpCube
    class: langrobot.skills.pick_up_cube.PickUpCube
    description: Pick the targeted cube with the vacuum cup (sensor-guided descent, suction, lift, confirm by the proximity sensor).
    params: {}
    blackboard:
      reads: [current_color_pos, current_color_source, picked_up]
      writes: [picked_up, pickup_history, scene_map, color_pos_dict]
    time_limit_s: 30.0

  - name: PlaceCube
    class: langrobot.skills.place_cube.PlaceCube
    description: Place the held cube at the target location.
    params:
      target_loc:
        type: string|null
        required: false
        allowed_values: [red plane, green plane, blue plane, storage area, red cube, green cube, blue cube, random, sort_planes, left, right, top, bottom, center]
        description: "Destination: a plate, on top of an exposed cube of a colour, a random free surface spot, sort_planes (the plate of the held cube's colour), or a zone name (a free spot in that zone, seeded like random). Omitted means the active StackingInit target_loc."
    blackboard:
      reads: [plane_pos, in_sequence, color_order, stack_target_loc, current_color_pos, picked_up, color_pos_dict, pickup_history]
      writes: [picked_up, scene_map, color_pos_dict, stack_history]
    time_limit_s: 30.0
