"""``langrobot answer JOB N``: answer the question a submitted job waits on, then wait
for its run record (docs/asking.md, docs/redis.md "Questions").

``N`` is a choice's number; any other text is an instruction typed instead of a choice,
planned like any instruction. The first answer wins: a job already answered, a job that
asked nothing and a number that is not a choice are refused (exit 2) with the reason;
a refused number lists the valid choices.
"""

from __future__ import annotations

import argparse

from langrobot.bus.connection import add_arguments, from_args
from langrobot.cli.common import ExitCode, Output, add_parser, add_wait_arguments
from langrobot.cli.submit_cmd import show_outcome
from langrobot.errors import BusError


def register(sub: argparse._SubParsersAction) -> None:
    p = add_parser(
        sub,
        "answer",
        help="answer the question a submitted job waits on (a choice's number, or an "
        "instruction); print the record",
    )
    p.add_argument("job", help="the job id `langrobot submit` printed")
    p.add_argument("reply", help="a choice's number, or an instruction typed instead")
    p.add_argument("--json", action="store_true", help="print the run record as JSON")
    add_wait_arguments(
        p, 600.0, "give up waiting for the record after S seconds", "answer and return"
    )
    add_arguments(p)
    p.set_defaults(handler=run)


def run(args: argparse.Namespace) -> int:
    from langrobot.bus import client, questions

    out = Output("answer", json_mode=args.json)
    text = args.reply.strip()
    reply: int | str = int(text) if text.isdigit() else text
    try:
        conn = from_args(args, role="answer")
    except BusError as exc:
        out.error(str(exc))
        return ExitCode.UNAVAILABLE
    try:
        try:
            questions.answer(conn, args.job, reply, client="answer")
        except questions.AnswerRefused as exc:
            out.error(str(exc))
            return ExitCode.USAGE
        if args.no_wait:
            return ExitCode.OK
        record = client.wait_outcome(conn, args.job, args.timeout)
    except BusError as exc:
        out.error(str(exc))
        return ExitCode.UNAVAILABLE
    finally:
        conn.close()
    return show_outcome(out, record)
