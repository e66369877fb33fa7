"""How long a user waits: the first line and the end of ``langrobot run`` and ``langrobot
plan`` (docs/execution.md "What a command costs").

Starts each command ``--repeat`` times as a fresh process (``python -m langrobot ...``,
as a user types it, on an embedded Redis of its own) and reports per command the
median, min and max of the time to the first line on stdout and of the whole wall time.
One run of each is made first and not counted (it writes the bytecode and the grammar
cache, as a user's first run does; ``PYTHONDONTWRITEBYTECODE`` is removed from the
commands' environment, ``PYTHONPYCACHEPREFIX`` is kept).

    python benchmarks/cli_benchmark.py [--repeat 5] [--instruction TEXT] [--commands plan,run]
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time

MAIN_JOB = (
    "Sort all cubes by color. Complete the blue plane first, then the green plane, "
    "and finally the red plane."
)


def one_run(argv: list[str], env: dict[str, str]) -> tuple[float, float, int]:
    """(seconds to the first stdout line, seconds to the exit, exit code)."""
    t0 = time.perf_counter()
    proc = subprocess.Popen(argv, env=env, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL)
    assert proc.stdout is not None
    proc.stdout.readline()
    first = time.perf_counter() - t0
    proc.stdout.read()
    code = proc.wait()
    return first, time.perf_counter() - t0, code


def spread(values: list[float]) -> str:
    return f"{statistics.median(values):.2f} ({min(values):.2f} .. {max(values):.2f})"


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--instruction", default=MAIN_JOB)
    ap.add_argument("--commands", default="plan,run")
    args = ap.parse_args(argv)
    env = dict(os.environ)
    env.pop("LANGROBOT_REDIS_URL", None)
    # as a user's installation runs: with the bytecode written by the first run (an
    # environment that forbids it recompiles every module each run, most of a second)
    env.pop("PYTHONDONTWRITEBYTECODE", None)
    env.setdefault("MUJOCO_GL", "egl")
    print(f"load average before: {os.getloadavg()[0]:.1f}")
    print("| command | first line (s) | wall (s) | runs |")
    print("|---|---:|---:|---:|")
    with tempfile.TemporaryDirectory() as folder:
        env["LANGROBOT_REDIS_DIR"] = folder
        for command in args.commands.split(","):
            cmd = [sys.executable, "-m", "langrobot", command, args.instruction]
            one_run(cmd, env)  # not counted
            runs = [one_run(cmd, env) for _ in range(args.repeat)]
            bad = sum(code != 0 for _, _, code in runs)
            firsts, walls = [r[0] for r in runs], [r[1] for r in runs]
            note = f" ({bad} failed)" if bad else ""
            print(f"| `langrobot {command}` | {spread(firsts)} | {spread(walls)} | "
                  f"{len(runs)}{note} |")  # fmt: skip
    print(f"load average after: {os.getloadavg()[0]:.1f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
