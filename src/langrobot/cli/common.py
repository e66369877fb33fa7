"""What every ``langrobot`` subcommand shares: exit codes, scene arguments, output.

- :class:`ExitCode`: the one exit-code map; ``--help`` and the README list it.
- :func:`add_scene_arguments` / :func:`scene_from_args`: ``--scene FILE`` and ``--seed N``.
- :func:`add_common_arguments`: ``-v`` (also after the subcommand) and nothing else.
- :class:`Output`: where text goes. With ``--json`` stdout holds only the JSON
  document and progress goes to stderr.
- :func:`format_record` / :func:`format_event`: the one text form of a run record
  and of an execution event.
- :func:`exit_code`: a run record's status as an exit code.
"""

from __future__ import annotations

import argparse
import json
import sys
from enum import IntEnum
from typing import Any, TextIO

from langrobot.runtime import JSON, Pace, parse_speed
from langrobot.world.scene import SceneSpec


class ExitCode(IntEnum):
    """Exit status of every ``langrobot`` subcommand; each member carries its meaning."""

    meaning: str

    def __new__(cls, value: int, meaning: str) -> ExitCode:
        member = int.__new__(cls, value)
        member._value_ = value
        member.meaning = meaning
        return member

    OK = 0, "succeeded (a run: the tree ended in SUCCESS and the cell is as predicted)"
    FAILED = 1, "execution ran and failed (FAILURE, timeout, stopped)"
    USAGE = 2, "bad usage or bad input (unknown option, unreadable or invalid file)"
    REJECTED = 3, "the planner refused or the validator rejected the plan: nothing moved"
    UNAVAILABLE = 4, "a service the command needs (Redis, the LLM server) could not be reached"
    CELL = (
        5,
        (
            "the cell could not run: a simulation, rendering (see MUJOCO_GL) or perception "
            "error at run time"
        ),
    )
    BUSY = 6, "the cell is busy: another executor owns it (stop it, or use another --prefix)"
    NEEDS_ANSWER = (
        7,
        "the planner asked a question; nothing moved: answer it (`langrobot answer JOB N`)",
    )


def exit_codes_help() -> str:
    """The exit-code table as ``--help`` prints it (an argparse epilog)."""
    lines = ["exit codes:"]
    lines += [f"  {code.value}  {code.meaning}" for code in ExitCode]
    return "\n".join(lines)


STATUS_EXIT: dict[str, ExitCode] = {
    "succeeded": ExitCode.OK,
    "failed": ExitCode.FAILED,
    "rejected": ExitCode.REJECTED,
}
"""A run record's ``status`` -> exit code."""


def exit_code(record: JSON) -> int:
    """The exit code for a run record (an unknown status counts as a failure)."""
    return int(STATUS_EXIT.get(str(record.get("status")), ExitCode.FAILED))


def add_parser(
    sub: argparse._SubParsersAction, name: str, *, help: str, description: str | None = None
) -> argparse.ArgumentParser:
    """A subcommand parser with the shared options (``-v``) and the exit codes in its help."""
    p = sub.add_parser(
        name,
        help=help,
        description=description or help,
        epilog=exit_codes_help(),
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    add_common_arguments(p)
    return p


def add_wait_arguments(
    p: argparse.ArgumentParser, default_s: float, timeout_help: str, no_wait_help: str
) -> None:
    """``--timeout S`` (waiting at most ``default_s`` unless told) and ``--no-wait``, for
    the commands that hand a job to the cell and wait for what comes back."""
    p.add_argument(
        "--timeout",
        type=float,
        default=default_s,
        metavar="S",
        help=f"{timeout_help} (default {default_s:g})",
    )
    p.add_argument("--no-wait", action="store_true", help=no_wait_help)


def add_common_arguments(p: argparse.ArgumentParser) -> None:
    """``-v``/``--verbose`` on a subcommand (counted together with the one before it)."""
    p.add_argument(
        "-v",
        "--verbose",
        dest="sub_verbose",
        action="count",
        default=0,
        help="more log output (-vv for debug)",
    )


def verbosity(args: argparse.Namespace) -> int:
    """How many ``-v`` were given, before and after the subcommand."""
    return int(getattr(args, "verbose", 0) or 0) + int(getattr(args, "sub_verbose", 0) or 0)


def add_scene_arguments(p: argparse.ArgumentParser) -> None:
    """``--scene FILE`` and ``--seed N``."""
    p.add_argument(
        "--scene", metavar="FILE", help="scene file (YAML or JSON); default: the thesis's scene"
    )
    p.add_argument("--seed", type=int, help="override the scene's seed")


def speed_argument(text: str) -> Pace:
    """``--speed``'s value as a :class:`~langrobot.runtime.Pace` (a usage error otherwise)."""
    try:
        return parse_speed(text)
    except ValueError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None


def add_speed_argument(p: argparse.ArgumentParser) -> None:
    """``--speed X``: the pace the cell's runs start at (a dashboard can change it); None
    when not given (an executor then starts as fast as possible)."""
    p.add_argument(
        "--speed",
        type=speed_argument,
        default=None,
        metavar="X",
        help=(
            "how fast runs go against the wall clock: 1 (real time), 2, 10, or max "
            "(as fast as possible, the default); the results are the same at every speed"
        ),
    )


def scene_from_args(args: argparse.Namespace) -> SceneSpec:
    """The scene ``--scene``/``--seed`` ask for (a bad file raises ``SceneError``: exit 2)."""
    from langrobot.pipeline import resolve_scene

    return resolve_scene(getattr(args, "scene", None), getattr(args, "seed", None))


class Output:
    """Where a subcommand writes: the result on stdout, progress on stdout or stderr.

    With ``json_mode`` stdout holds only the JSON document (:meth:`result`); every
    progress line (:meth:`say`) goes to stderr, so ``langrobot run --json ... > r.json``
    gives a file that parses.
    """

    def __init__(self, command: str, *, json_mode: bool = False) -> None:
        self.command = command
        self.json_mode = json_mode

    @property
    def progress(self) -> TextIO:
        return sys.stderr if self.json_mode else sys.stdout

    def say(self, text: str = "") -> None:
        """One progress line."""
        print(text, file=self.progress, flush=True)

    def error(self, message: str) -> None:
        """``langrobot COMMAND: error: MESSAGE`` on stderr."""
        print(f"langrobot {self.command}: error: {message}", file=sys.stderr, flush=True)

    def warn(self, message: str) -> None:
        """``langrobot COMMAND: MESSAGE`` on stderr."""
        print(f"langrobot {self.command}: {message}", file=sys.stderr, flush=True)

    def result(self, data: Any) -> None:
        """The command's JSON document on stdout."""
        print(json.dumps(data, indent=2), flush=True)

    def event(self, event: JSON, total: int | None = None) -> None:
        """An execution event as a progress line (steps, recoveries, moves; others skipped)."""
        line = format_progress(event, total)
        if line is not None:
            self.say(line)

    def record(self, record: JSON, tree_text: str | None = None) -> None:
        """A run record: the JSON document with ``--json``, else its text form."""
        if self.json_mode:
            self.result(record)
        else:
            print(format_record(record, tree_text), flush=True)


def format_progress(event: JSON, total: int | None = None) -> str | None:
    """One execution event as a progress line, or None for events not shown."""
    kind = event.get("type")
    of = f"/{total}" if total else ""
    if kind == "step_started":
        params = event.get("params") or {}
        args = ", ".join(f"{k}={v}" for k, v in params.items())
        return f"[{event['step']}{of}] {event['behaviour']}({args}) ..."
    if kind == "step_ended":
        line = f"[{event['step']}{of}] {event['behaviour']}: {event['status']}"
        line += f" at t={event['sim_time']:.1f} s"
        if event.get("message"):
            line += f" ({event['reason']}: {event['message']})"
        return line
    if kind == "recovery":
        return f"    recovery {event['kind']} in step {event['step']}"
    if kind == "move":
        return f"    moved {event['cube']}: {event['from']} -> {event['to']}"
    return None


def format_event(event: JSON) -> str:
    """Any event (as the bus streams it) as one line, every event type shown."""
    kind = event.get("type")
    if kind in ("step_started", "step_ended"):
        status = f" {event['status']}" if event.get("status") else ""
        return f"  {kind} {event.get('step', '')} {event.get('behaviour', '')}{status}"
    if kind == "move":
        return f"  move {event.get('cube')}: {event.get('from')} -> {event.get('to')}"
    detail = {k: v for k, v in event.items() if k not in ("type", "nodes", "blackboard")}
    return f"  {kind} {json.dumps(detail)}" if detail else f"  {kind}"


def corrections_lines(planning: JSON | None) -> list[str]:
    """ "read 'cubse' as 'cubes'", one line per misspelt word the planner corrected, then
    one "note: ..." line per note on how the plan was found (planned as a goal, what a
    stated order costs)."""
    fixes = (planning or {}).get("corrections") or []
    notes = (planning or {}).get("notes") or []
    return [f"read {c['word']!r} as {c['read_as']!r}" for c in fixes] + [
        f"note: {n}" for n in notes
    ]


def format_record(record: JSON, tree_text: str | None = None) -> str:
    """The text form of a run record: tree, status, failure, figures, moves, final."""
    lines: list[str] = []
    status = record.get("status")
    if tree_text and status != "rejected":
        lines += ["", tree_text]
    lines += corrections_lines(record.get("planning"))
    lines.append(f"status: {status}: {record.get('message') or ''}".rstrip())
    if status == "rejected":
        lines.append("nothing moved")
    execution = record.get("execution") or {}
    if execution.get("failure_reason") and status != "rejected":
        where = execution.get("failed_behaviour")
        step = execution.get("failed_step")
        at = f" in step {step} {where}" if step and where else (f" in {where}" if where else "")
        lines.append(f"failure: {execution['failure_reason']}{at}")
    if execution.get("holding"):
        lines.append(f"holding: {execution['holding']} (left on the suction cup)")
    figures = []
    if status != "rejected":
        if execution.get("bt_steps") is not None:
            figures.append(f"bt_steps {execution['bt_steps']}")
        if execution.get("sim_seconds") is not None:
            figures.append(f"simulated {execution['sim_seconds']:.1f} s")
        if execution.get("wall_seconds") is not None:
            figures.append(f"wall {execution['wall_seconds']:.1f} s")
        if execution.get("recoveries"):
            figures.append(f"recoveries {len(execution['recoveries'])}")
    planning = record.get("planning") or {}
    if planning.get("seconds"):
        figures.append(f"planning {planning['seconds'] * 1000:.1f} ms")
    bus = record.get("bus") or {}
    if bus.get("id"):
        figures.append(f"job {bus['id']}")
    if figures:
        lines.append(", ".join(figures))
    moves = record.get("moves")
    if moves is None and status != "rejected":
        lines.append("moves: unknown (the cell's state was not observed)")
    for i, move in enumerate(moves or [], start=1):
        lines.append(
            f"  move {i}: {move.get('cube')} ({move.get('color')}): "
            f"{move.get('from')} -> {move.get('to')}"
        )
    final = record.get("final")
    if final and status != "rejected":
        lines.append("final:")
        for loc, colors in final.items():
            lines.append(f"  {loc:13s} {', '.join(colors) if colors else '-'}")
    return "\n".join(lines)
