"""``langrobot planner``: the planning service (instructions stream -> plans stream)."""

from __future__ import annotations

import argparse

from langrobot.bus.connection import add_arguments, from_args
from langrobot.bus.process import (
    add_pipeline_arguments,
    pipeline_module,
    scene_of,
    serve_until_signal,
)
from langrobot.cli.common import ExitCode, Output, add_parser, add_scene_arguments
from langrobot.cli.planner_args import add_planner_arguments, describe_planner, planner_from_args
from langrobot.errors import BusError, LangrobotError
from langrobot.pipeline import planner_kind
from langrobot.runtime import InstructionPlanner


def register(sub: argparse._SubParsersAction) -> None:
    p = add_parser(
        sub, "planner", help="serve: plan the instructions queued in Redis and publish the plans"
    )
    add_scene_arguments(p)
    add_pipeline_arguments(p)
    p.add_argument("--name", default="planner", help="consumer name (default: planner)")
    p.add_argument(
        "--plan-ahead",
        action="store_true",
        help="plan queued instructions at once instead of waiting for the executor to "
        "finish the previous plan (the planner then sees an older scene map)",
    )
    add_planner_arguments(p)
    add_arguments(p)
    p.set_defaults(handler=run)


def run(args: argparse.Namespace) -> int:
    out = Output("planner")
    from langrobot.bus.planner_service import PlannerService

    try:
        conn = from_args(args, role="planner")
    except BusError as exc:
        out.error(str(exc))
        return ExitCode.UNAVAILABLE
    module = pipeline_module(args)
    scene = scene_of(args, module)
    try:
        planner = planner_from_args(args, scene, module)
    except LangrobotError as exc:
        conn.close()
        out.error(str(exc))
        return ExitCode.USAGE
    chosen: dict[str, InstructionPlanner] = {}

    def select(name: str) -> InstructionPlanner:
        """The planner a job asks for (``submit --planner``), built once."""
        if name not in chosen:
            chosen[name] = planner_from_args(args, scene, module, kind=planner_kind(name))
        return chosen[name]

    service = PlannerService(
        conn, planner, name=args.name, plan_ahead=args.plan_ahead, select=select
    )
    print(
        f"planner {args.name}: serving {conn.display_url}, prefix {conn.prefix!r}, "
        f"planner {describe_planner(planner)}",
        flush=True,
    )
    try:
        serve_until_signal(service)
    finally:
        conn.close()
    return ExitCode.OK
