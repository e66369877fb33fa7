"""``langrobot run "INSTRUCTION"``: plan, validate and execute, through the Redis streams.

The planner and the executor run as threads of this process, but the instruction,
the plan, the events and the run record travel through the same Redis streams the
separate services use (embedded Redis unless ``--redis-url`` says otherwise).
"""

from __future__ import annotations

import argparse
import json
import sys

from langrobot.bus.connection import add_arguments, from_args
from langrobot.cli.execute_cmd import print_progress
from langrobot.cli.main import ExitCode
from langrobot.cli.plan_cmd import add_scene_args
from langrobot.cli.submit_cmd import exit_code
from langrobot.errors import BusError
from langrobot.pipeline import default_executor, default_planner, resolve_scene
from langrobot.runtime import ExecutionHooks


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("run", help="plan, check and execute an instruction on the simulated cell")
    p.add_argument("instruction", help='what the robot should do, e.g. "sort all cubes by colour"')
    add_scene_args(p)
    p.add_argument("--json", action="store_true", help="print the run record (JSON) only")
    p.add_argument("--viewer", action="store_true", help="open the MuJoCo viewer while running")
    p.add_argument(
        "--noise-mm", type=float, default=0.0, metavar="MM", help="perception noise (std dev, mm)"
    )
    p.add_argument(
        "--timeout", type=float, default=1800.0, metavar="S", help="give up after S seconds"
    )
    add_arguments(p)
    p.set_defaults(handler=run)


def _say(args: argparse.Namespace, text: str) -> None:
    if not args.json:
        print(text, flush=True)


def run(args: argparse.Namespace) -> int:
    scene = resolve_scene(args.scene, args.seed)
    planner = default_planner(scene)
    _say(args, "planner: rules (offline; no LLM configured)")
    try:
        conn = from_args(args, role="run")
    except BusError as exc:
        print(f"langrobot run: error: {exc}", file=sys.stderr)
        return ExitCode.UNAVAILABLE
    from langrobot.bus.inprocess import run_instruction

    executor = default_executor(scene, viewer=args.viewer, noise_mm=args.noise_mm)
    _say(args, f"redis: {conn.display_url} (prefix {conn.prefix!r})")
    hooks = (
        ExecutionHooks()
        if args.json
        else ExecutionHooks(on_event=lambda e: print_progress(e, None))
    )
    try:
        with conn:
            _say(args, f"instruction: {args.instruction}")
            record = run_instruction(
                conn, planner, executor, args.instruction, timeout=args.timeout, hooks=hooks
            )
    except BusError as exc:
        print(f"langrobot run: error: {exc}", file=sys.stderr)
        return ExitCode.UNAVAILABLE
    if args.json:
        print(json.dumps(record, indent=2))
        return exit_code(record)
    _print_outcome(record, getattr(executor, "last_tree_text", None))
    return exit_code(record)


def _print_outcome(record: dict, tree_text: str | None) -> None:
    status = record.get("status")
    if status == "rejected":
        print(f"rejected: {record.get('message')}")
        print("nothing moved")
        return
    if tree_text:
        print()
        print(tree_text)
    ex = record.get("execution") or {}
    print(f"status: {status}: {record.get('message')}")
    if ex.get("failure_reason"):
        print(f"failure: {ex['failure_reason']} in {ex.get('failed_behaviour')}")
    print(
        f"bt_steps {ex.get('bt_steps')}, simulated {ex.get('sim_seconds', 0):.1f} s, "
        f"wall {ex.get('wall_seconds', 0):.1f} s, planning {record.get('planning', {}).get('seconds', 0) * 1000:.1f} ms"
    )
    for i, move in enumerate(record.get("moves") or [], start=1):
        print(f"  move {i}: {move['cube']} ({move['color']}) {move['from']} -> {move['to']}")
    print("final:")
    for loc, colors in (record.get("final") or {}).items():
        print(f"  {loc:13s} {', '.join(colors) if colors else '-'}")
