"""``langrobot worker``: join bench runs, on this machine or another, with a cell of its own.

The worker takes bench jobs from the Redis stream ``P bench:jobs`` through the
consumer group ``bench-workers`` until SIGTERM or Ctrl-C (it finishes the job at
hand first). Point it at the Redis the bench uses: ``--redis-url`` (the bench's
embedded server is reachable only from its own machine, through its socket).
"""

from __future__ import annotations

import argparse
import logging
import sys

from langrobot.bus.connection import add_arguments, from_args
from langrobot.cli.common import ExitCode, add_parser
from langrobot.errors import BusError

log = logging.getLogger(__name__)


def register(sub: argparse._SubParsersAction) -> None:
    p = add_parser(
        sub,
        "worker",
        help="run bench jobs from Redis on a cell of its own (joins `langrobot bench`)",
    )
    p.add_argument("--name", help="consumer name (default: <host>-<pid>)")
    g = p.add_argument_group("LLM (for jobs of --planner llm or auto; docs/llm.md)")
    g.add_argument("--llm-config", metavar="FILE", help="LLM config file (TOML)")
    g.add_argument("--llm-cache", metavar="DIR", help="answer repeated LLM requests from DIR")
    g.add_argument("--llm-mode", choices=["program", "skills"], help="what the model writes")
    add_arguments(p)
    p.set_defaults(handler=run)


def run(args: argparse.Namespace) -> int:
    from langrobot.bus.process import serve_until_signal
    from langrobot.eval.bench.queue import BenchWorker
    from langrobot.eval.bench.runner import CellRunner, LLMOptions

    try:
        conn = from_args(args, role="bench-worker")
    except BusError as exc:
        print(f"langrobot worker: error: {exc}", file=sys.stderr)
        return ExitCode.UNAVAILABLE
    llm = LLMOptions(args.llm_config, args.llm_cache, args.llm_mode)
    with conn, CellRunner(llm=llm) as runner:
        worker = BenchWorker(conn, runner, name=args.name)
        print(f"worker {worker.name}: waiting for bench jobs on {conn.display_url}",
              file=sys.stderr, flush=True)  # fmt: skip
        serve_until_signal(worker)
        print(f"worker {worker.name}: stopped after {worker.handled} jobs", file=sys.stderr)
    return ExitCode.OK
