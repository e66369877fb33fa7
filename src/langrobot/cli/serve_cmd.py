"""``langrobot serve``: the web dashboard (FastAPI + uvicorn), talking to the cell through Redis.

Without a running ``langrobot executor`` for the prefix, it runs one in this
process (on the scene given by ``--scene`` / ``--seed``); ``--no-executor`` only
watches. See docs/dashboard.md.
"""

from __future__ import annotations

import argparse
import contextlib
import os
import signal
import sys
from pathlib import Path

from langrobot.bus import client
from langrobot.bus.connection import add_arguments, from_args
from langrobot.cli.common import (
    ExitCode,
    add_parser,
    add_scene_arguments,
    add_speed_argument,
    scene_from_args,
)
from langrobot.errors import BusError

ENV_TOKEN = "LANGROBOT_DASHBOARD_TOKEN"


def register(sub: argparse._SubParsersAction) -> None:
    p = add_parser(sub, "serve", help="the web dashboard: instruct, preview, execute and watch")
    p.add_argument("--host", default="127.0.0.1", help="address to bind (default 127.0.0.1)")
    p.add_argument("--port", type=int, default=8765, help="port (default 8765)")
    p.add_argument(
        "--token",
        default=os.environ.get(ENV_TOKEN),
        help=f"require this token (default ${ENV_TOKEN}; a fresh one on a non-loopback address)",
    )
    add_scene_arguments(p)
    add_speed_argument(p)
    p.add_argument(
        "--no-executor",
        action="store_true",
        help="never run an executor in this process (only watch and queue)",
    )
    p.add_argument(
        "--record-dir",
        metavar="DIR",
        help="record every run of the in-process executor into DIR, and serve recordings from DIR",
    )
    p.add_argument(
        "--record-format", choices=("mp4", "gif"), default="mp4", help="recording format"
    )
    p.add_argument(
        "--frame-hz",
        type=float,
        default=12.0,
        metavar="HZ",
        help="camera frames per second while someone watches (default 12)",
    )
    add_arguments(p)
    p.set_defaults(handler=run)


def run(args: argparse.Namespace) -> int:
    import uvicorn

    from langrobot.pipeline import cell_views, default_executor, default_planner
    from langrobot.web.app import Settings, create_app
    from langrobot.web.server import (
        CellParts,
        InProcessExecutor,
        InProcessPlanner,
        check_listen,
        executor_running,
        is_loopback,
        resolve_token,
    )

    if not 0 <= args.port <= 65535:
        print(f"langrobot serve: error: port {args.port} is not in 0..65535", file=sys.stderr)
        return ExitCode.USAGE
    if args.frame_hz <= 0:
        print("langrobot serve: error: --frame-hz must be positive", file=sys.stderr)
        return ExitCode.USAGE
    problem = check_listen(args.host, args.port)
    if problem:
        print(f"langrobot serve: error: {problem} (another dashboard? try --port)", file=sys.stderr)
        return ExitCode.USAGE
    scene = scene_from_args(args)
    record_dir = Path(args.record_dir).resolve() if args.record_dir else None
    if record_dir is not None:
        record_dir.mkdir(parents=True, exist_ok=True)
    try:
        conn = from_args(args, role="dashboard")
    except BusError as exc:
        print(f"langrobot serve: error: {exc}", file=sys.stderr)
        return ExitCode.UNAVAILABLE
    token = resolve_token(args.host, args.token)
    inproc = None
    planner = None
    try:
        alive = client.status(conn)["planners"]
        if alive:
            print(f"planner service: {', '.join(alive)}", flush=True)
        else:
            planner = InProcessPlanner(conn, lambda: default_planner(scene))
            planner.start()
            print(
                "planner service: in this process (no `langrobot planner` was running)",
                flush=True,
            )
        running = executor_running(conn)
        if running is None and not args.no_executor:

            def make() -> CellParts:
                executor = default_executor(scene)
                views = cell_views(executor)
                if args.record_dir is None:
                    return CellParts(executor, views, executor.cell.close)
                # the recordings' own size and camera (the whole arm and the table)
                rec = cell_views(executor, width=640, height=480, recording=True)

                def close() -> None:
                    rec.close()
                    executor.cell.close()

                return CellParts(executor, views, close, record_views=rec)

            inproc = InProcessExecutor(
                conn,
                make,
                frame_hz=args.frame_hz,
                record_dir=record_dir,
                record_format=args.record_format,
                pace=args.speed,
            )
            inproc.start()
            print("executor: in this process (no `langrobot executor` was running)", flush=True)
        elif running is not None:
            if args.speed is not None:  # that executor's cell goes at this pace from now on
                client.set_pace(conn, args.speed)
            print(
                f"executor: {running.get('name')} (pid {running.get('pid')} on {running.get('host')})",
                flush=True,
            )
        else:
            print("executor: none (--no-executor): plans wait in the queue", flush=True)
        from langrobot.cli.planner_args import llm_planner_factories

        planners = {"rules": lambda: default_planner(scene), **llm_planner_factories(scene)}
        settings = Settings(
            planners=planners,
            token=token,
            loopback=is_loopback(args.host),
            recording_dirs=(record_dir,) if record_dir is not None else (),
            in_process_executor=inproc is not None,
            scene=scene,
        )
        app = create_app(conn, settings)
        host = f"[{args.host}]" if ":" in args.host else args.host
        url = f"http://{host}:{args.port}/" + (f"?token={token}" if token else "")
        print(f"redis: {conn.display_url} (prefix {conn.prefix!r})", flush=True)
        print(f"dashboard: {url}", flush=True)
        with _signals_exit():
            uvicorn.run(app, host=args.host, port=args.port, log_level="warning")
    except BusError as exc:
        print(f"langrobot serve: error: {exc}", file=sys.stderr)
        return ExitCode.UNAVAILABLE
    finally:
        if inproc is not None:
            inproc.stop()
        if planner is not None:
            planner.stop()
        conn.close()
    return ExitCode.OK


@contextlib.contextmanager
def _signals_exit():
    """uvicorn shuts down on SIGINT/SIGTERM and then raises the signal again; with these
    handlers that ends in SystemExit(0) here, so the ``finally`` above still halts the
    in-process executor (its record is stored) and closes the bus (the embedded Redis
    stops when the dashboard was its last user)."""

    def handler(_signum: int, _frame: object) -> None:
        raise SystemExit(0)

    previous = {sig: signal.signal(sig, handler) for sig in (signal.SIGINT, signal.SIGTERM)}
    try:
        yield
    finally:
        for sig, old in previous.items():
            signal.signal(sig, old)
