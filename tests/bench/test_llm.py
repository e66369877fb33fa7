"""``langrobot bench --planner llm``: the real LLM planner (openai SDK over HTTP) against a
loopback chat-completions server, in a worker process, on the real cell."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest
import yaml
from bench_support import subprocess_env

from llm_server import ChatServer, Request, answer_json

KEY = "sk-test-bench-0123456789SECRET"


def _move(color: str, plate: str) -> dict:
    return {"steps": [{"op": "move", "cubes": {"colors": [color], "from": ["right"]}, "to": plate}]}


def _model(request: Request):
    """Answers the instruction it is sent; the green one always goes to the red plane."""
    asked = request.messages[-1]["content"]
    if "blue" in asked:
        return answer_json(_move("blue", "blue plane"), prompt_tokens=300, completion_tokens=40)
    return answer_json(_move("green", "red plane"), prompt_tokens=300, completion_tokens=40)


TASKS = [
    {
        "id": "blue",
        "class": "L",
        "text": "put the right blue cube on the blue plane",
        "expect": {"final": {"blue plane": ["blue"]}, "moves": 1},
    },
    {
        "id": "green",
        "class": "L",
        "text": "put the right green cube on the green plane",
        "expect": {"final": {"green plane": ["green"]}, "moves": 1},
    },
]


@pytest.mark.parametrize("bus_config", ["embedded"], indirect=True)
def test_bench_with_the_llm_planner(conn, tmp_path):
    suite = tmp_path / "llm.yaml"
    suite.write_text(yaml.safe_dump(TASKS))
    out = tmp_path / "out"
    with ChatServer(then=_model) as server:
        env = subprocess_env()
        env.update(
            LANGROBOT_LLM_BASE_URL=server.base_url,
            LANGROBOT_LLM_MODEL="test-model",
            LANGROBOT_LLM_API_KEY=KEY,
            LANGROBOT_LLM_CONFIG=str(tmp_path / "no-config.toml"),
        )
        cmd = [
            sys.executable, "-m", "langrobot", "bench", "--suite", str(suite), "--planner",
            "llm", "--out", str(out), "--redis-url", conn.url, "--prefix", conn.prefix,
            "--no-progress",
        ]  # fmt: skip
        proc = subprocess.run(cmd, env=env, capture_output=True, text=True, timeout=300)
        asked = [r.messages[-1]["content"] for r in server.chat_requests]
    assert proc.returncode == 1, proc.stderr  # one run is wrong
    assert sorted(asked) == sorted(t["text"] for t in TASKS)
    summary = json.loads((out / "summary.json").read_text())
    runs = {r["key"]: r for r in summary["runs"]}
    assert runs["blue"]["outcome"] == "correct"
    assert runs["green"]["outcome"] == "wrong"  # the model moved it to the red plane
    assert runs["green"]["failures"] == [
        "final green plane (bottom -> top): expected [green], got []"
    ]
    assert summary["planner"] == "llm"
    assert summary["classes"]["L"]["tokens_mean"] == 340
    assert summary["classes"]["L"]["attempts_mean"] == 1
    record = json.loads((out / "blue.json").read_text())
    assert record["planner"]["name"] == "llm" and record["planner"]["model"] == "test-model"
    for path in out.iterdir():
        if path.suffix in (".json", ".md"):
            assert KEY not in path.read_text()
    assert KEY not in proc.stdout + proc.stderr
