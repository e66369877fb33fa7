"""``langrobot stop``: halt the running plan at its next tick; print what it left."""

from __future__ import annotations

import argparse

from langrobot.bus.connection import add_arguments, from_args
from langrobot.cli.common import ExitCode, Output, add_parser, add_wait_arguments
from langrobot.errors import BusError


def register(sub: argparse._SubParsersAction) -> None:
    p = add_parser(
        sub,
        "stop",
        help="halt the plan the executor is running at its next tick (a held cube stays held)",
    )
    p.add_argument(
        "--json", action="store_true", help="print the stopped plan's run record as JSON"
    )
    add_wait_arguments(p, 60.0, "wait at most S seconds", "do not wait for the executor to stop")
    add_arguments(p)
    p.set_defaults(handler=run)


def run(args: argparse.Namespace) -> int:
    from langrobot.bus import client

    out = Output("stop", json_mode=args.json)
    try:
        conn = from_args(args, role="stop")
    except BusError as exc:
        out.error(str(exc))
        return ExitCode.UNAVAILABLE
    try:
        job_id = client.request_stop(conn)
        if job_id is None:
            out.result({"stopped": None}) if args.json else print("nothing is running")
            return ExitCode.OK
        if args.no_wait:
            out.result({"stopping": job_id}) if args.json else print(f"stopping {job_id}")
            return ExitCode.OK
        record = client.wait_record(conn, job_id, args.timeout)
    except BusError as exc:
        out.error(str(exc))
        return ExitCode.UNAVAILABLE
    finally:
        conn.close()
    out.say(f"stopped job {job_id}")
    out.record(record)
    return ExitCode.OK
