"""``langrobot submit "INSTRUCTION"``: queue an instruction in Redis, wait, print the run record.

When the planner asks a question (docs/asking.md), the job waits for an answer: on a
terminal ``submit`` asks for the choice, otherwise it prints the question and exits 7
(``needs_answer``); ``langrobot answer JOB N`` (or the dashboard) answers it later.
"""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

from langrobot.bus.connection import Connection, add_arguments, from_args
from langrobot.cli.answering import answered_lines, question_lines, terminal_prompt
from langrobot.cli.common import (
    ExitCode,
    Output,
    add_parser,
    add_wait_arguments,
    exit_code,
    format_event,
)
from langrobot.cli.planner_args import add_planner_arguments
from langrobot.errors import BusError, LangrobotError
from langrobot.files import FileTooLargeError, read_limited
from langrobot.pipeline import PLANNER_ENV, planner_kind
from langrobot.plans.limits import (
    DEFAULT_LIMITS,
    InputLimitError,
    check_instruction,
    decode_utf8,
)
from langrobot.runtime import JSON, Question

NEEDS_ANSWER = "needs_answer"
"""The status ``submit`` prints for a job held on the planner's question."""


def register(sub: argparse._SubParsersAction) -> None:
    p = add_parser(
        sub,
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
    add_wait_arguments(
        p,
        600.0,
        "give up waiting after S seconds; the job stays queued",
        "print the job id and return",
    )
    p.add_argument(
        "--follow", action="store_true", help="print the execution events to stderr as they happen"
    )
    add_planner_arguments(p, llm_options=False)
    add_arguments(p)
    p.set_defaults(handler=run)


def _env_planner() -> str | None:
    return os.environ.get(PLANNER_ENV) or None


def run(args: argparse.Namespace) -> int:
    from langrobot.bus import client

    out = Output("submit", json_mode=args.json)
    if bool(args.instruction) == bool(args.plan):
        out.error("give an INSTRUCTION or --plan FILE")
        return ExitCode.USAGE
    raw = None
    try:
        if args.plan:
            what = (
                "the plan on standard input" if args.plan == "-" else f"the plan file {args.plan}"
            )
            try:
                source = sys.stdin.buffer if args.plan == "-" else Path(args.plan)
                data = read_limited(source, DEFAULT_LIMITS.max_bytes, what)
            except OSError as exc:
                out.error(f"cannot read {args.plan}: {exc.strerror or exc}")
                return ExitCode.USAGE
            except FileTooLargeError as exc:
                out.error(str(exc))
                return ExitCode.USAGE
            raw = decode_utf8(data, what)  # parsed and checked by the executor, in turn
        else:
            check_instruction(args.instruction)
    except InputLimitError as exc:  # nothing was queued
        out.error(str(exc))
        return ExitCode.USAGE
    try:
        # --planner or $LANGROBOT_PLANNER travel with the job; without either the
        # planner service plans it with its own default
        planner = planner_kind(args.planner).value if (args.planner or _env_planner()) else None
    except LangrobotError as exc:
        out.error(str(exc))
        return ExitCode.USAGE
    try:
        conn = from_args(args, role="submit")
    except BusError as exc:
        out.error(str(exc))
        return ExitCode.UNAVAILABLE
    try:
        position = client.events_position(conn) if args.follow else "0-0"
        job_id = (
            client.submit_plan(conn, raw)
            if raw is not None
            else client.submit(conn, args.instruction, planner=planner, ask=True)
        )
        if args.no_wait:
            out.result({"id": job_id}) if args.json else print(job_id)
            return ExitCode.OK
        st = client.status(conn)
        if not st.get("executor"):
            out.warn(
                f"no executor is running for prefix {conn.prefix!r}; "
                "waiting (start one with `langrobot executor`)"
            )
        if not st.get("planners"):
            out.warn(
                f"no planner is running for prefix {conn.prefix!r}; "
                "waiting (start one with `langrobot planner`"
                + ("; a queued plan waits its turn in the same queue)" if raw else ")")
            )
        if args.follow:
            for event in client.follow(conn, job_id, after=position, timeout=args.timeout):
                print(format_event(event), file=sys.stderr, flush=True)
        record = client.wait_outcome(conn, job_id, args.timeout)
        if record.get("status") == NEEDS_ANSWER:
            record = ask_on_terminal(conn, record, args.timeout)
    except BusError as exc:
        out.error(str(exc))
        return ExitCode.UNAVAILABLE
    finally:
        conn.close()
    return show_outcome(out, record)


def ask_on_terminal(conn: Connection, pending: JSON, timeout: float) -> JSON:
    """A job that waits for an answer: ask on the terminal (stdin a terminal), answer
    it and wait for its record; else (or no answer given) ``pending`` as it is."""
    from langrobot.bus import client, questions

    n = terminal_prompt(Question.from_dict(pending["question"]))
    if n is None:
        return pending
    try:
        questions.answer(conn, pending["id"], n, client="submit")
    except questions.AnswerRefused as exc:  # answered meanwhile, by someone else
        print(f"langrobot submit: {exc}", file=sys.stderr, flush=True)
        if questions.answered(conn, pending["id"]) is None:
            return pending
    return client.wait_record(conn, pending["id"], timeout)


def show_outcome(out: Output, record: JSON) -> int:
    """Print a run record, or a job's question with how to answer it; the exit code."""
    if record.get("status") != NEEDS_ANSWER:
        for line in answered_lines(record.get("planning")):
            out.say(line)
        out.record(record)
        return exit_code(record)
    if out.json_mode:
        out.result(record)
    else:
        warning = (record.get("plan") or {}).get("warning") or ""
        print(f"status: {NEEDS_ANSWER}: {warning}".rstrip(), flush=True)
        how = (
            f"(answer with `langrobot answer {record['id']} N`, or type an instruction "
            f'instead: `langrobot answer {record["id"]} "..."`)'
        )
        for line in question_lines({"question": record["question"]}, how, option=None):
            print(line, flush=True)
        print(f"job {record['id']}; nothing moved", flush=True)
    return ExitCode.NEEDS_ANSWER
