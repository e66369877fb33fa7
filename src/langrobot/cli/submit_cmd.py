"""``langrobot submit "INSTRUCTION"``: queue an instruction in Redis, wait, print the run record."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from langrobot.bus.connection import add_arguments, from_args
from langrobot.cli.main import ExitCode
from langrobot.errors import BusError

STATUS_CODES = {
    "succeeded": ExitCode.OK,
    "failed": ExitCode.FAILED,
    "rejected": ExitCode.REJECTED,
}


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "submit",
        help="queue an instruction for the planner and executor services; print the record",
    )
    p.add_argument("instruction", nargs="?", help='what the robot should do, e.g. "sort all cubes"')
    p.add_argument(
        "--plan",
        metavar="FILE",
        help="queue this plan JSON for the executor instead of an instruction ('-' = stdin)",
    )
    p.add_argument("--json", action="store_true", help="print the run record as JSON")
    p.add_argument(
        "--timeout",
        type=float,
        default=600.0,
        metavar="S",
        help="give up waiting after S seconds (default 600; the job stays queued)",
    )
    p.add_argument("--no-wait", action="store_true", help="print the job id and return")
    p.add_argument(
        "--follow", action="store_true", help="print the execution events to stderr as they happen"
    )
    add_arguments(p)
    p.set_defaults(handler=run)


def exit_code(record: dict) -> int:
    return int(STATUS_CODES.get(str(record.get("status")), ExitCode.FAILED))


def format_record(record: dict) -> str:
    lines = [f"{record.get('status')}: {record.get('message') or ''}".rstrip()]
    execution = record.get("execution") or {}
    if execution.get("failure_reason"):
        where = execution.get("failed_behaviour")
        lines.append(
            f"  failure: {execution['failure_reason']}" + (f" (in {where})" if where else "")
        )
    if execution.get("holding"):
        lines.append(f"  holding: {execution['holding']} (left in the gripper)")
    if record.get("moves") is None and record.get("status") != "rejected":
        lines.append("  moves: unknown (the cell's state was not observed)")
    for mv in record.get("moves") or []:
        lines.append(
            f"  moved {mv.get('cube')} ({mv.get('color')}): {mv.get('from')} -> {mv.get('to')}"
        )
    bus = record.get("bus") or {}
    parts = [f"job {bus.get('id')}"]
    if execution.get("bt_steps") is not None:
        parts.append(f"{execution['bt_steps']} BT steps")
    if execution.get("wall_seconds") is not None:
        parts.append(f"{execution['wall_seconds']:.2f} s")
    lines.append("  " + ", ".join(parts))
    return "\n".join(lines)


def format_event(event: dict) -> str:
    kind = event.get("type")
    if kind in ("step_started", "step_ended"):
        status = f" {event['status']}" if event.get("status") else ""
        return f"  {kind} {event.get('step', '')} {event.get('behaviour', '')}{status}"
    if kind == "move":
        return f"  move {event.get('cube')}: {event.get('from')} -> {event.get('to')}"
    detail = {k: v for k, v in event.items() if k not in ("type", "nodes", "blackboard")}
    return f"  {kind} {json.dumps(detail)}" if detail else f"  {kind}"


def run(args: argparse.Namespace) -> int:
    from langrobot.bus import client

    if bool(args.instruction) == bool(args.plan):
        print("langrobot submit: error: give an INSTRUCTION or --plan FILE", file=sys.stderr)
        return ExitCode.USAGE
    raw = None
    if args.plan:
        try:
            raw = sys.stdin.read() if args.plan == "-" else Path(args.plan).read_text()
        except OSError as exc:
            print(f"langrobot submit: error: cannot read {args.plan}: {exc}", file=sys.stderr)
            return ExitCode.USAGE
    try:
        conn = from_args(args, role="submit")
    except BusError as exc:
        print(f"langrobot submit: error: {exc}", file=sys.stderr)
        return ExitCode.UNAVAILABLE
    try:
        position = client.events_position(conn) if args.follow else "0-0"
        job_id = (
            client.submit_plan(conn, raw)
            if raw is not None
            else client.submit(conn, args.instruction)
        )
        if args.no_wait:
            print(json.dumps({"id": job_id}) if args.json else job_id)
            return ExitCode.OK
        st = client.status(conn)
        if not st.get("executor"):
            print(
                f"langrobot submit: no executor is running for prefix {conn.prefix!r}; "
                "waiting (start one with `langrobot executor`)",
                file=sys.stderr,
            )
        if raw is None and not st.get("planners"):
            print(
                f"langrobot submit: no planner is running for prefix {conn.prefix!r}; "
                "waiting (start one with `langrobot planner`)",
                file=sys.stderr,
            )
        if args.follow:
            for event in client.follow(conn, job_id, after=position, timeout=args.timeout):
                print(format_event(event), file=sys.stderr, flush=True)
        record = client.wait_record(conn, job_id, args.timeout)
    except BusError as exc:
        print(f"langrobot submit: error: {exc}", file=sys.stderr)
        return ExitCode.UNAVAILABLE
    finally:
        conn.close()
    print(json.dumps(record, indent=2) if args.json else format_record(record))
    return exit_code(record)
