"""``langrobot plan "INSTRUCTION"``: show the task program, the skill plan, the verdict and the prediction.

Nothing moves: the plan is only dry-run on the world model.
"""

from __future__ import annotations

import argparse
import json
import sys

from langrobot.cli.common import (
    ExitCode,
    Output,
    add_parser,
    add_scene_arguments,
    corrections_lines,
    scene_from_args,
)
from langrobot.pipeline import default_planner
from langrobot.world.state import WorldState


def register(sub: argparse._SubParsersAction) -> None:
    p = add_parser(sub, "plan", help="plan an instruction and check it, without moving anything")
    p.add_argument("instruction", help='what the robot should do, e.g. "sort all cubes by colour"')
    add_scene_arguments(p)
    p.add_argument("--json", action="store_true", help="print one JSON object instead of text")
    p.add_argument(
        "--tree",
        metavar="FILE",
        help="draw the plan's Behaviour Tree to FILE.svg, FILE.png (need Graphviz) or FILE.dot",
    )
    p.set_defaults(handler=run)


def run(args: argparse.Namespace) -> int:
    if args.tree:
        from langrobot.bt.picture import picture_format

        picture_format(args.tree)  # a bad file name is a usage error before planning
    scene = scene_from_args(args)
    planner = default_planner(scene)
    result = planner.plan(args.instruction, WorldState.from_scene(scene).to_dict())
    validation = result.validation or {}
    code = ExitCode.REJECTED if result.refused or not validation.get("ok", False) else ExitCode.OK
    if args.tree:
        _draw(args.tree, result.plan)
    if args.json:
        out = {
            "instruction": args.instruction,
            "scene": scene.to_dict(),
            "planner": result.planner,
            "planning": result.planning,
            "program": result.program,
            "plan": result.plan,
            "validation": validation,
        }
        Output("plan", json_mode=True).result(out)
        return code
    name = result.planner.get("name")
    print(
        f"planner: {name} (offline, no LLM)"
        if name == "rules"
        else f"planner: {name} {result.planner.get('model') or ''}"
    )
    for line in corrections_lines(result.planning):
        print(line)
    if result.refused:
        print(f"refused: {result.plan['warning']}")
        return code
    if result.program is not None:
        print("task program:")
        print(json.dumps(result.program, indent=2))
    print("skill plan:")
    for i, step in enumerate(result.plan["children"], start=1):
        params = ", ".join(f"{k}={v!r}" for k, v in step.items() if k != "behaviour")
        print(f"  {i:3d}. {step['behaviour']}({params})")
    if validation.get("ok"):
        print("validation: ok")
    else:
        for err in validation.get("errors", []):
            where = f"step {err['step']} {err['behaviour']}: " if err.get("step") else ""
            print(f"validation: {where}{err['message']}")
    if "predicted_final" in validation:
        print("predicted final state:")
        for loc, colors in validation["predicted_final"].items():
            print(f"  {loc:13s} {', '.join(colors) if colors else '-'}")
        print(f"predicted moves: {len(validation.get('predicted_moves', []))}")
    print(f"planning time: {result.planning.get('seconds', 0.0) * 1000:.1f} ms")
    return code


def _draw(path: str, plan: dict) -> None:
    """Write the tree picture; what was written (and any install hint) goes to stderr."""
    from langrobot.bt.picture import write_tree

    if "warning" in plan:
        print("tree: none drawn (the instruction was refused)", file=sys.stderr)
        return
    written, hint = write_tree(plan, path)
    print(f"tree: {written}", file=sys.stderr)
    if hint:
        print(f"note: {hint}", file=sys.stderr)
