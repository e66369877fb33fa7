"""What the LLM planner itself costs, without the model: a loopback server that answers at once.

For each of the thesis's 88 tasks, a chat-completions server on loopback
(``tests/llm_server.py``) answers with the task's hand-written program
(``tests/planning/test_compiler_thesis.py``), and :class:`LLMPlanner` plans the task's
text through the real ``openai`` SDK: prompt, request, JSON, compile, validate. Then
the same again from the response cache (no request). Prints, per path, the median
and the 95th percentile per instruction, and the prompt size. A real model's latency
comes on top of the first figure; the difference between the two is the HTTP round
trip through the SDK.

    python benchmarks/llm_benchmark.py [--repeat 3]
"""

from __future__ import annotations

import argparse
import importlib.util
import platform
import statistics
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))

from langrobot.eval.suite import load_suite  # noqa: E402
from langrobot.planning.llm import LLMConfig, LLMPlanner  # noqa: E402
from llm_server import ChatServer, answer_json  # noqa: E402


def thesis_programs() -> dict[str, dict]:
    path = ROOT / "tests" / "planning" / "test_compiler_thesis.py"
    spec = importlib.util.spec_from_file_location("thesis_programs", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return {task: program for task, (program, _check) in module.TASKS.items()}


def percentile(values: list[float], q: float) -> float:
    ordered = sorted(values)
    pos = (len(ordered) - 1) * q
    lo = int(pos)
    hi = min(lo + 1, len(ordered) - 1)
    return ordered[lo] + (ordered[hi] - ordered[lo]) * (pos - lo)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3, help="runs per task (the median is kept)")
    args = parser.parse_args(argv)
    programs = thesis_programs()
    texts = {t.id: t.text for t in load_suite("thesis").tasks if t.id in programs}
    by_text = {texts[task]: program for task, program in programs.items() if task in texts}

    def reply(req):
        return answer_json(by_text[req.messages[-1]["content"]])

    rows: dict[str, list[float]] = {"loopback server": [], "response cache": []}
    chars: list[int] = []
    refused = 0
    with ChatServer(then=reply) as server, tempfile.TemporaryDirectory() as cache:
        config = LLMConfig(model="bench", base_url=server.base_url, cache_dir=cache)
        for label in rows:
            planner = LLMPlanner(config)
            for text in by_text:
                times = []
                for _ in range(args.repeat if label == "response cache" else 1):
                    result = planner.plan(text)
                    times.append(result.planning["seconds"])
                refused += int(result.refused)
                chars.append(result.planning["prompt_chars"])
                rows[label].append(statistics.median(times))
        requests = len(server.chat_requests)
    print(
        f"{len(by_text)} thesis tasks, {platform.processor() or platform.machine()}, "
        f"python {platform.python_version()}; {requests} requests; {refused} refused"
    )
    print()
    print("| path | median (ms) | p95 (ms) |")
    print("|---|---|---|")
    for label, values in rows.items():
        print(
            f"| {label} | {statistics.median(values) * 1000:.1f} | "
            f"{percentile(values, 0.95) * 1000:.1f} |"
        )
    print()
    print(
        f"prompt: {min(chars)} to {max(chars)} characters (median {statistics.median(chars):.0f})"
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
