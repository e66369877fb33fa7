"""``langrobot executor``: the execution service; owns one cell (plans stream -> run records)."""

from __future__ import annotations

import argparse

from langrobot.bus.connection import add_arguments, from_args
from langrobot.bus.keys import JSON_COMMANDS
from langrobot.bus.process import (
    add_pipeline_arguments,
    pipeline_module,
    scene_of,
    serve_until_signal,
)
from langrobot.cli.common import (
    ExitCode,
    Output,
    add_parser,
    add_scene_arguments,
    add_speed_argument,
)
from langrobot.errors import BusError


def register(sub: argparse._SubParsersAction) -> None:
    p = add_parser(
        sub, "executor", help="serve: execute the plans queued in Redis on one cell, in order"
    )
    add_scene_arguments(p)
    add_speed_argument(p)
    add_pipeline_arguments(p)
    p.add_argument("--name", default="executor", help="consumer name (default: executor)")
    p.add_argument("--viewer", action="store_true", help="open the MuJoCo viewer")
    p.add_argument(
        "--json-channel",
        metavar="CHANNEL",
        help=f"pub/sub channel for plan JSON (default: the thesis's {JSON_COMMANDS!r} for the "
        f"default prefix, else PREFIX{JSON_COMMANDS})",
    )
    p.add_argument(
        "--no-json-commands", action="store_true", help="do not listen on the pub/sub channel"
    )
    p.add_argument(
        "--frame-hz",
        type=float,
        default=12.0,
        metavar="HZ",
        help="camera frames per second for dashboards, while one watches (0: none; default 12)",
    )
    add_arguments(p)
    p.set_defaults(handler=run)


def run(args: argparse.Namespace) -> int:
    out = Output("executor")
    from langrobot.bus.executor_service import CellBusyError, ExecutorService

    try:
        conn = from_args(args, role="executor")
    except BusError as exc:
        out.error(str(exc))
        return ExitCode.UNAVAILABLE
    views = None
    try:
        module = pipeline_module(args)
        executor = module.default_executor(scene_of(args, module), viewer=args.viewer)
        served, views = _with_frames(conn, executor, args.frame_hz)
        service = ExecutorService(
            conn,
            served,
            name=args.name,
            json_channel=None
            if args.no_json_commands
            else (args.json_channel or conn.keys.json_channel),
            pace=args.speed,
        )
        service.start()
        channel = service.json_channel or "(none)"
        print(
            f"executor {args.name}: serving {conn.display_url}, prefix {conn.prefix!r}, "
            f"plan channel {channel}",
            flush=True,
        )
        serve_until_signal(service)
    except CellBusyError as exc:
        out.error(str(exc))
        return ExitCode.BUSY
    except BusError as exc:
        out.error(str(exc))
        return ExitCode.UNAVAILABLE
    finally:
        if views is not None:
            views.close()
        conn.close()
    return ExitCode.OK


def _with_frames(conn, executor, frame_hz: float):
    """The executor with a camera frame feed for dashboards (docs/dashboard.md), when its
    cell can be drawn; ``(executor to serve, views or None)``."""
    if frame_hz <= 0:
        return executor, None
    from langrobot.bus.frames import FrameFeed, WatchedExecutor
    from langrobot.pipeline import cell_views

    try:
        views = cell_views(executor)
    except (TypeError, AttributeError):  # another backend, or a --pipeline without a cell
        return executor, None
    feed = FrameFeed(conn, views, max_hz=frame_hz)
    feed.publish()  # a first picture for dashboards that open before any run
    return WatchedExecutor(executor, feed), views
