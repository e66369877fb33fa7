"""``langrobot execute PLAN.json``: run a hand-written skill plan on the simulated cell.

Without ``--json`` it shows each step as it starts and ends, the recoveries, the
final tree with every node's status, and the outcome. With ``--json`` it prints
the run record only (progress goes to stderr). Exit status: OK (succeeded), FAILED, REJECTED (refused or
invalid plan: nothing moved), USAGE (unreadable file, not JSON, bad scene).
"""

from __future__ import annotations

import argparse
from pathlib import Path

from langrobot.cli.common import (
    ExitCode,
    Output,
    add_parser,
    add_scene_arguments,
    exit_code,
    scene_from_args,
)
from langrobot.files import FileTooLargeError, read_limited
from langrobot.plans.limits import DEFAULT_LIMITS
from langrobot.plans.validator import parse_plan
from langrobot.runtime import ExecutionHooks


def register(sub: argparse._SubParsersAction) -> None:
    p = add_parser(
        sub, "execute", help="run a skill plan (JSON file) on the simulated cell and report the run"
    )
    p.add_argument(
        "plan", metavar="PLAN.json", help='plan file: {"children": [...]} or {"warning": ...}'
    )
    add_scene_arguments(p)
    p.add_argument(
        "--json", action="store_true", help="print the run record (JSON) only; progress to stderr"
    )
    p.add_argument("--viewer", action="store_true", help="open the MuJoCo viewer while running")
    p.add_argument("--no-recovery", action="store_true", help="fail at once instead of recovering")
    p.add_argument(
        "--noise-mm", type=float, default=0.0, metavar="MM", help="perception noise (std dev, mm)"
    )
    p.add_argument("--scene-map", metavar="FILE", help="write the scene map JSON to FILE")
    p.add_argument("--history", metavar="FILE", help="write the move history JSON to FILE")
    p.set_defaults(handler=run)


def run(args: argparse.Namespace) -> int:
    out = Output("execute", json_mode=args.json)
    path = Path(args.plan)
    try:
        # decoded under the plan limits (UTF-8 checked); at most one byte over the size
        text = read_limited(path, DEFAULT_LIMITS.max_bytes, f"the plan file {str(path)!r}")
    except OSError as exc:
        out.error(f"cannot read {str(path)!r}: {exc.strerror}")
        return ExitCode.USAGE
    except FileTooLargeError as exc:
        out.error(str(exc))
        return ExitCode.USAGE
    try:
        plan = parse_plan(text)
    except ValueError as exc:
        out.error(f"{path}: {exc}")
        return ExitCode.USAGE
    scene = scene_from_args(args)

    from langrobot.pipeline import default_executor

    executor = default_executor(
        scene,
        viewer=args.viewer,
        recovery=not args.no_recovery,
        noise_mm=args.noise_mm,
        scene_map_path=args.scene_map,
        history_path=args.history,
    )
    children = plan.get("children")
    total = len(children) if isinstance(children, list) else 0
    try:
        record = executor.execute(
            plan, instruction=None, hooks=ExecutionHooks(on_event=lambda e: out.event(e, total))
        )
    finally:
        executor.cell.close()
    out.record(record, executor.last_tree_text if executor.last_tree is not None else None)
    return exit_code(record)
