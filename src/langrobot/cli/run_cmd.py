"""``langrobot run "INSTRUCTION"``: plan, validate and execute, through the Redis streams.

The planner and the executor run as threads of this process, but the instruction,
the plan, the events and the run record travel through the same Redis streams the
separate services use (embedded Redis unless ``--redis-url`` says otherwise).
With ``--json`` stdout holds only the run record; progress goes to stderr.
"""

from __future__ import annotations

import argparse
import re
from typing import TYPE_CHECKING

from langrobot.bus.options import add_arguments
from langrobot.cli.answering import (
    AnsweringPlanner,
    add_answer_arguments,
    answered_lines,
    question_lines,
    terminal_prompt,
)
from langrobot.cli.background import Background
from langrobot.cli.common import (
    ExitCode,
    Output,
    add_parser,
    add_scene_arguments,
    add_speed_argument,
    exit_code,
    scene_from_args,
)
from langrobot.cli.planner_args import (
    add_planner_arguments,
    planner_choice,
    planner_exit_code,
)
from langrobot.errors import BusError
from langrobot.pipeline import default_executor
from langrobot.plans.limits import InputLimitError, check_instruction
from langrobot.runtime import ExecutionHooks

if TYPE_CHECKING:
    from langrobot.bus.connection import Connection


def register(sub: argparse._SubParsersAction) -> None:
    p = add_parser(sub, "run", help="plan, check and execute an instruction on the simulated cell")
    p.add_argument("instruction", help='what the robot should do, e.g. "sort all cubes by colour"')
    add_scene_arguments(p)
    p.add_argument(
        "--json", action="store_true", help="print the run record (JSON) only; progress to stderr"
    )
    p.add_argument("--viewer", action="store_true", help="open the MuJoCo viewer while running")
    p.add_argument(
        "--noise-mm", type=float, default=0.0, metavar="MM", help="perception noise (std dev, mm)"
    )
    p.add_argument(
        "--timeout", type=float, default=1800.0, metavar="S", help="give up after S seconds"
    )
    p.add_argument(
        "--record",
        metavar="FILE",
        help="record a perspective view of the run to FILE.mp4 or FILE.gif",
    )
    p.add_argument(
        "--record-fps",
        type=float,
        default=10.0,
        metavar="N",
        help="recording frames per simulated second (default 10)",
    )
    p.add_argument(
        "--size",
        type=recording_size,
        default=(640, 480),
        metavar="WxH",
        help="the recording's picture size in pixels (default 640x480; at most 640 wide and high)",
    )
    add_speed_argument(p)
    add_planner_arguments(p)
    add_answer_arguments(p)
    add_arguments(p)
    p.set_defaults(handler=run)


def recording_size(text: str) -> tuple[int, int]:
    """``WxH`` (e.g. ``640x480``): each 16 to 640 pixels and even (H.264 needs even sizes)."""
    match = re.fullmatch(r"\s*(\d{1,4})\s*[xX]\s*(\d{1,4})\s*", text)
    if not match:
        raise argparse.ArgumentTypeError(f"a size is WIDTHxHEIGHT like 640x480, got {text[:40]!r}")
    w, h = int(match[1]), int(match[2])
    if not (16 <= w <= 640 and 16 <= h <= 640) or w % 2 or h % 2:
        raise argparse.ArgumentTypeError(
            f"width and height must be even numbers from 16 to 640, got {w}x{h}"
        )
    return w, h


def _open_bus(args: argparse.Namespace) -> Connection:
    from langrobot.bus.connection import from_args

    return from_args(args, role="run")


def run(args: argparse.Namespace) -> int:
    out = Output("run", json_mode=args.json)
    try:
        check_instruction(args.instruction)  # first: nothing else reads a bad instruction
    except InputLimitError as exc:
        out.error(str(exc))
        return ExitCode.USAGE
    if args.record:
        from langrobot.web.recording import RecordingError, recording_format

        try:
            recording_format(args.record)
        except RecordingError as exc:
            out.error(str(exc))
            return ExitCode.USAGE
    scene = scene_from_args(args)
    choice = planner_choice(args)
    # the first lines come before anything slow (the grammar, the cell, the SDK)
    out.say(f"planner: {choice.describe()}")
    out.say(f"instruction: {args.instruction}")
    # the bus opens (the embedded Redis starts) while the planner and the cell are built
    opening = Background(lambda: _open_bus(args), name="run-bus")
    try:
        planner = AnsweringPlanner(
            choice.build(scene, progress=True),
            scene,
            choose=args.choose,
            prompt=terminal_prompt if args.ask else None,
        )
        executor = default_executor(scene, viewer=args.viewer, noise_mm=args.noise_mm)
    except BaseException:
        opening.discard(lambda conn: conn.close())
        raise
    try:
        conn = opening.result()
    except BusError as exc:
        executor.cell.close()
        out.error(str(exc))
        return ExitCode.UNAVAILABLE
    except BaseException:
        executor.cell.close()
        raise
    from langrobot.bus.executor_service import CellBusyError
    from langrobot.bus.frames import FrameFeed, WatchedExecutor
    from langrobot.bus.inprocess import run_instruction
    from langrobot.pipeline import cell_views

    # a dashboard on the same Redis gets camera frames while it watches (nothing is
    # rendered otherwise); --record renders the recording's frames
    views = cell_views(executor)
    runner = WatchedExecutor(executor, FrameFeed(conn, views))
    record_views = None
    if args.record:
        from langrobot.web.recording import RecordingExecutor

        width, height = args.size
        record_views = cell_views(executor, width=width, height=height, recording=True)
        runner = RecordingExecutor(runner, record_views, path=args.record, fps=args.record_fps)
    out.say(f"redis: {conn.display_url} (prefix {conn.prefix!r})")
    hooks = ExecutionHooks(on_event=out.event)
    try:
        with conn:
            record = run_instruction(
                conn,
                planner,
                runner,
                args.instruction,
                timeout=args.timeout,
                hooks=hooks,
                pace=args.speed,
            )
    except CellBusyError as exc:
        out.error(str(exc))
        return ExitCode.BUSY
    except BusError as exc:
        out.error(str(exc))
        return ExitCode.UNAVAILABLE
    finally:
        views.close()
        if record_views is not None:
            record_views.close()
        executor.cell.close()
    for line in answered_lines(record.get("planning")):
        out.say(line)
    out.record(record, executor.last_tree_text or None)
    for line in question_lines(record.get("planning")):
        out.say(line)
    if record.get("recording") and not args.json:
        rec = record["recording"]
        out.say(f"recording: {rec['file']} ({rec['frames']} frames at {rec['fps']:g} fps)")
    return planner_exit_code(record) or exit_code(record)
