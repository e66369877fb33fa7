"""``langrobot execute PLAN.json``: run a hand-written skill plan on the simulated cell.

Without ``--json`` it shows each step as it starts and ends, the recoveries, the
final tree with every node's status, and the outcome. With ``--json`` it prints
the run record only. Exit status: OK (succeeded), FAILED, REJECTED (refused or
invalid plan: nothing moved), USAGE (unreadable file, not JSON, bad scene).
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

from langrobot.cli.main import ExitCode
from langrobot.plans.validator import parse_plan
from langrobot.runtime import ExecutionHooks
from langrobot.world.scene import DEFAULT_SCENE, load_scene


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "execute", help="run a skill plan (JSON file) on the simulated cell and report the run"
    )
    p.add_argument(
        "plan", metavar="PLAN.json", help='plan file: {"children": [...]} or {"warning": ...}'
    )
    p.add_argument(
        "--scene", metavar="FILE", help="scene file (YAML or JSON); default: the thesis's scene"
    )
    p.add_argument("--seed", type=int, help="override the scene's seed")
    p.add_argument("--json", action="store_true", help="print the run record (JSON) only")
    p.add_argument("--viewer", action="store_true", help="open the MuJoCo viewer while running")
    p.add_argument("--no-recovery", action="store_true", help="fail at once instead of recovering")
    p.add_argument(
        "--noise-mm", type=float, default=0.0, metavar="MM", help="perception noise (std dev, mm)"
    )
    p.add_argument("--scene-map", metavar="FILE", help="write the scene map JSON to FILE")
    p.add_argument("--history", metavar="FILE", help="write the move history JSON to FILE")
    p.set_defaults(handler=run)


def print_progress(event: dict[str, Any], total: int | None) -> None:
    """Print one execution event as a progress line (steps, recoveries, moves)."""
    kind = event.get("type")
    of = f"/{total}" if total else ""
    if kind == "step_started":
        params = event.get("params") or {}
        args = ", ".join(f"{k}={v}" for k, v in params.items())
        print(f"[{event['step']}{of}] {event['behaviour']}({args}) ...", flush=True)
    elif kind == "step_ended":
        line = f"[{event['step']}{of}] {event['behaviour']}: {event['status']}"
        line += f" at t={event['sim_time']:.1f} s"
        if event.get("message"):
            line += f" ({event['reason']}: {event['message']})"
        print(line, flush=True)
    elif kind == "recovery":
        print(f"    recovery {event['kind']} in step {event['step']}", flush=True)
    elif kind == "move":
        print(f"    moved {event['cube']}: {event['from']} -> {event['to']}", flush=True)


def run(args: argparse.Namespace) -> int:
    path = Path(args.plan)
    try:
        text = path.read_text()
    except OSError as exc:
        print(
            f"langrobot execute: error: cannot read {str(path)!r}: {exc.strerror}", file=sys.stderr
        )
        return ExitCode.USAGE
    try:
        plan = parse_plan(text)
    except ValueError as exc:
        print(f"langrobot execute: error: {path}: {exc}", file=sys.stderr)
        return ExitCode.USAGE
    scene = load_scene(args.scene) if args.scene else DEFAULT_SCENE
    if args.seed is not None:
        scene = scene.with_seed(args.seed)

    from langrobot.pipeline import default_executor

    executor = default_executor(
        scene,
        viewer=args.viewer,
        recovery=not args.no_recovery,
        noise_mm=args.noise_mm,
        scene_map_path=args.scene_map,
        history_path=args.history,
    )
    total = len(plan.get("children") or []) if isinstance(plan.get("children"), list) else 0
    hooks = (
        ExecutionHooks()
        if args.json
        else ExecutionHooks(on_event=lambda e: print_progress(e, total))
    )
    try:
        record = executor.execute(plan, instruction=None, hooks=hooks)
    finally:
        close = getattr(executor.cell, "close", None)
        if close is not None:
            close()
    if args.json:
        print(json.dumps(record, indent=2))
    else:
        if executor.last_tree is not None and executor.last_tree_text:
            print()
            print(executor.last_tree_text)
        ex = record["execution"]
        print(f"status: {record['status']}: {record['message']}")
        if record["status"] != "rejected":
            print(
                f"bt_steps {ex['bt_steps']}, simulated {ex['sim_seconds']:.1f} s, "
                f"wall {ex['wall_seconds']:.1f} s, recoveries {len(ex['recoveries'])}"
            )
            for move in record["moves"]:
                print(f"  {move['cube']} ({move['color']}): {move['from']} -> {move['to']}")
            final = ", ".join(f"{loc}: {cubes}" for loc, cubes in record["final"].items() if cubes)
            print(f"final: {final}")
    return {
        "succeeded": ExitCode.OK,
        "failed": ExitCode.FAILED,
        "rejected": ExitCode.REJECTED,
    }[record["status"]]
