"""``langrobot stop``: halt the running plan at its next tick; print what it left."""

from __future__ import annotations

import argparse
import json
import sys

from langrobot.bus.connection import add_arguments, from_args
from langrobot.cli.main import ExitCode
from langrobot.errors import BusError


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "stop",
        help="halt the plan the executor is running at its next tick (a held cube stays held)",
    )
    p.add_argument(
        "--json", action="store_true", help="print the stopped plan's run record as JSON"
    )
    p.add_argument(
        "--timeout",
        type=float,
        default=60.0,
        metavar="S",
        help="wait at most S seconds (default 60)",
    )
    p.add_argument("--no-wait", action="store_true", help="do not wait for the executor to stop")
    add_arguments(p)
    p.set_defaults(handler=run)


def run(args: argparse.Namespace) -> int:
    from langrobot.bus import client
    from langrobot.cli.submit_cmd import format_record

    try:
        conn = from_args(args, role="stop")
    except BusError as exc:
        print(f"langrobot stop: error: {exc}", file=sys.stderr)
        return ExitCode.UNAVAILABLE
    try:
        job_id = client.request_stop(conn)
        if job_id is None:
            print(json.dumps({"stopped": None}) if args.json else "nothing is running")
            return ExitCode.OK
        if args.no_wait:
            print(json.dumps({"stopping": job_id}) if args.json else f"stopping {job_id}")
            return ExitCode.OK
        record = client.wait_record(conn, job_id, args.timeout)
    except BusError as exc:
        print(f"langrobot stop: error: {exc}", file=sys.stderr)
        return ExitCode.UNAVAILABLE
    finally:
        conn.close()
    if args.json:
        print(json.dumps(record, indent=2))
    else:
        print(f"stopped job {job_id}")
        print(format_record(record))
    return ExitCode.OK
