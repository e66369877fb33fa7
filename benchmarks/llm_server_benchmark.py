"""The LLM planner on the thesis's tasks against a real OpenAI-compatible server.

Reads the server from the LLM configuration (``LANGROBOT_LLM_BASE_URL``,
``LANGROBOT_LLM_MODEL``, ... as docs/llm.md lists) and plans the thesis's tasks in
order, one planner session, until ``--minutes`` have passed. Prints one line per task
(outcome, answer tokens, seconds) and a summary. With ``--record`` the server's answers
go into the test recording (``tests/data/llm/smollm2-135m``, a response cache) and the
outcomes into ``tests/data/llm/smollm2-135m-outcomes.json``, which the replay test in
``tests/llm/test_llm_recorded.py`` plans again with no server. docs/llm.md gives the recipe.

    python benchmarks/llm_server_benchmark.py [--minutes 40] [--record]
"""

from __future__ import annotations

import argparse
import collections
import json
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests" / "llm"))

from live_tasks import OUTCOMES, RECORDING, plan_tasks, thesis_tasks  # noqa: E402

from langrobot.planning.llm import load_config  # noqa: E402


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--minutes", type=float, default=40.0, help="start no task after this")
    parser.add_argument("--record", action="store_true", help="keep answers as test data")
    parser.add_argument("--tasks", nargs="*", help="task ids (default: all, in order)")
    args = parser.parse_args(argv)
    config = load_config()
    if args.record:
        config = config.with_(cache_dir=str(RECORDING))
    print(
        f"server: {config.describe()}; timeout {config.timeout_s:g} s, "
        f"deadline {config.deadline_s:g} s, {config.attempts} attempts",
        flush=True,
    )

    def show(row: dict) -> None:
        print(
            f"{row['task']}: {row['outcome']}, {row['completion_tokens']} tokens, "
            f"{row['seconds']:.1f} s, output {row['output']}",
            flush=True,
        )

    rows = plan_tasks(config, thesis_tasks(args.tasks), budget_s=args.minutes * 60, on_outcome=show)
    counts = collections.Counter(r["outcome"] for r in rows)
    seconds = sum(r["seconds"] for r in rows)
    tokens = sum(r["completion_tokens"] or 0 for r in rows)
    print(f"{len(rows)} tasks in {seconds:.0f} s: {dict(counts)}; {tokens} answer tokens")
    if args.record:
        recorded = {
            "config": {
                "model": config.model,
                "timeout_s": config.timeout_s,
                "deadline_s": config.deadline_s,
                "attempts": config.attempts,
                "mode": config.mode.value,
            },
            "tasks": rows,
        }
        OUTCOMES.write_text(json.dumps(recorded, indent=1) + "\n")
        print(f"recorded: {OUTCOMES} and {RECORDING}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
