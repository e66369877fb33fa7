"""Many ``langrobot run`` commands on one embedded-Redis data folder (docs/redis.md
"Bounded data").

Each run is a fresh process (``python -m langrobot run --json``), as a user would
type it, on the same ``--redis-dir``, so the embedded server is started (loading
the folder's data) and stopped again by every run. Reported as it goes, every
``--every`` runs: failures (exit code not 0, or a record that is not
``succeeded``), servers left running after a run, the folder's size and its
append-only file, the time to start the embedded server on the folder (measured
here, before each run, with ``Connection.open()``) and the wall time of a run.

    python benchmarks/redis_runs_benchmark.py [--runs 1000] [--every 50] [--dir DIR] [--json OUT]
    python benchmarks/redis_runs_benchmark.py --plot OUT.png --from-json OUT

``--plot`` draws the folder's and the append-only file's size, and each run's wall time,
against the number of runs (from the rows of ``--json``, or of ``--from-json`` without
running anything).
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from langrobot.bus.connection import BusConfig, Connection, EmbeddedServer


def folder_bytes(path: Path) -> int:
    return sum(p.stat().st_size for p in path.rglob("*") if p.is_file())


def aof_bytes(path: Path) -> int:
    return sum(p.stat().st_size for p in path.glob("appendonly*") if p.is_file())


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--runs", type=int, default=1000)
    p.add_argument("--every", type=int, default=50, help="report every N runs")
    p.add_argument("--dir", help="the data folder (default: a new temporary one)")
    p.add_argument("--instruction", default="Pick up green cube and place it on red plane")
    p.add_argument("--json", metavar="FILE", help="also write every run's figures as JSON")
    p.add_argument("--plot", metavar="PNG", help="draw sizes and run times against runs")
    p.add_argument("--from-json", metavar="FILE", help="plot the rows of an earlier --json")
    args = p.parse_args(argv)
    if args.from_json:
        if not args.plot:
            p.error("--from-json needs --plot")
        plot(json.loads(Path(args.from_json).read_text()), Path(args.plot))
        return 0
    folder = Path(args.dir or tempfile.mkdtemp(prefix="lr-runs-")).absolute()
    env = dict(os.environ)
    env.pop("LANGROBOT_REDIS_URL", None)
    env.pop("LANGROBOT_REDIS_KEEP", None)
    env["LANGROBOT_REDIS_DIR"] = str(folder)
    env.setdefault("MUJOCO_GL", "egl")
    server = EmbeddedServer(str(folder))
    rows: list[dict] = []
    failures = left_running = 0
    print(f"{args.runs} runs of `langrobot run --json {args.instruction!r}` on {folder}")
    print(
        "| runs | failures | left running | folder (MB) | AOF (MB) | Redis start (ms) | run (s) |"
    )
    print("|---|---|---|---|---|---|---|", flush=True)
    window: list[dict] = []
    for i in range(1, args.runs + 1):
        t0 = time.perf_counter()
        probe = Connection(BusConfig(redis_dir=str(folder)), role="bench-probe").open()
        start_ms = (time.perf_counter() - t0) * 1000
        probe.close()  # the last one out: stops the server again
        t1 = time.perf_counter()
        done = subprocess.run(
            [sys.executable, "-m", "langrobot", "run", "--json", args.instruction],
            env=env,
            capture_output=True,
            text=True,
            timeout=600,
        )
        run_s = time.perf_counter() - t1
        try:
            status = json.loads(done.stdout)["status"]
        except (ValueError, KeyError, TypeError):
            status = None
        failed = done.returncode != 0 or status != "succeeded"
        failures += failed
        running = server.is_running()
        left_running += running
        if running:
            server.shutdown()
        row = {
            "run": i,
            "exit": done.returncode,
            "status": status,
            "failed": failed,
            "left_running": running,
            "error": done.stderr.strip().splitlines()[-1]
            if failed and done.stderr.strip()
            else None,
            "redis_start_ms": round(start_ms, 1),
            "run_s": round(run_s, 3),
            "folder_bytes": folder_bytes(folder),
            "aof_bytes": aof_bytes(folder),
        }
        rows.append(row)
        window.append(row)
        if failed:
            print(f"  run {i} failed (exit {done.returncode}): {row['error']}", flush=True)
        if i % args.every == 0 or i == args.runs:
            print(
                f"| {i} | {failures} | {left_running} | {row['folder_bytes'] / 1e6:.2f} | "
                f"{row['aof_bytes'] / 1e6:.2f} | "
                f"{statistics.median(r['redis_start_ms'] for r in window):.0f} | "
                f"{statistics.median(r['run_s'] for r in window):.2f} |",
                flush=True,
            )
            window = []
        if args.json:
            Path(args.json).write_text(json.dumps(rows, indent=1))
    if args.plot:
        plot(rows, Path(args.plot))
    return 1 if failures or left_running else 0


def plot(rows: list[dict], out: Path) -> None:
    """Folder and AOF size (MB, left) and run wall time (s, right) against runs."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    runs = [r["run"] for r in rows]
    fig, size_ax = plt.subplots(figsize=(8, 4), dpi=100)
    size_ax.plot(runs, [r["folder_bytes"] / 1e6 for r in rows], label="data folder")
    size_ax.plot(runs, [r["aof_bytes"] / 1e6 for r in rows], label="append-only file")
    size_ax.set_xlabel("runs on one data folder")
    size_ax.set_ylabel("size (MB)")
    size_ax.set_ylim(bottom=0)
    time_ax = size_ax.twinx()
    time_ax.plot(runs, [r["run_s"] for r in rows], ",", color="grey", label="run wall time")
    time_ax.set_ylabel("run wall time (s)")
    time_ax.set_ylim(bottom=0)
    failed = [r["run"] for r in rows if r["failed"]]
    for run in failed:
        size_ax.axvline(run, color="red", linewidth=0.8)
    lines = size_ax.get_legend_handles_labels()
    more = time_ax.get_legend_handles_labels()
    size_ax.legend(lines[0] + more[0], lines[1] + more[1], loc="upper left")
    size_ax.set_title(f"{len(rows)} `langrobot run` commands, {len(failed)} failed")
    fig.tight_layout()
    fig.savefig(out)
    plt.close(fig)


if __name__ == "__main__":
    sys.exit(main())
