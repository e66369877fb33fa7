"""The LLM planner in the services: through the Redis streams onto the real MuJoCo cell,
with the move history in the next request; ``submit --planner`` travelling with the job;
the command line."""

from __future__ import annotations

import json
import uuid

import pytest
from llm_helpers import KEY, config_for

from langrobot.bus import client, connect
from langrobot.bus.inprocess import InProcessBus
from langrobot.bus.planner_service import PlannerService
from langrobot.cli.common import ExitCode
from langrobot.cli.main import main
from langrobot.planning.llm import LLMPlanner
from langrobot.planning.rules import RulesPlanner
from llm_server import answer_json
from record_schema import assert_valid_record

GREEN_TO_RED = {
    "steps": [{"op": "move", "cubes": {"colors": ["green"], "from": ["right"]}, "to": "red plane"}]
}
GREEN_BACK = {
    "steps": [
        {"op": "move", "cubes": {"colors": ["green"], "from": ["red plane"]}, "to": "green plane"}
    ]
}


@pytest.fixture
def conn(tmp_path, monkeypatch):
    """A private embedded Redis (never the user's, never the machine's), own prefix."""
    monkeypatch.delenv("LANGROBOT_REDIS_URL", raising=False)
    monkeypatch.setenv("LANGROBOT_REDIS_DIR", str(tmp_path / "redis"))
    with connect(prefix=f"llmtest-{uuid.uuid4().hex[:8]}:", redis_dir=str(tmp_path / "redis")) as c:
        yield c


def test_two_instructions_on_the_executor_service_carry_the_history(server, conn, make_executor):
    server.script = [answer_json(GREEN_TO_RED), answer_json(GREEN_BACK)]
    planner = LLMPlanner(config_for(server))
    with InProcessBus(conn, planner, make_executor()) as bus:
        first = bus.run("put the right green cube on the red plane", timeout=120)
        second = bus.run("now put it on its own plane instead", timeout=120)
    assert first["status"] == "succeeded", first["message"]
    assert [(m["cube"], m["from"], m["to"]) for m in first["moves"]] == [
        ("green-2", "right", "red plane")
    ]
    assert "green-2 (green) right -> red plane" not in server.chat_requests[0].system
    assert "green-2 (green) right -> red plane" in server.chat_requests[1].system  # history
    assert "red plane (plate, bottom -> top): green-2 (green)" in server.chat_requests[1].system
    assert second["status"] == "succeeded", second["message"]
    assert second["final"]["green plane"] == ["green"]
    assert second["planner"]["name"] == "llm" and second["planner"]["host"]
    assert second["planning"]["mode"] == "program"
    assert second["planning"]["log"][0]["answer"] == json.dumps(GREEN_BACK)
    assert KEY not in json.dumps([first, second])


def test_nothing_executes_after_a_planning_failure(server, conn, make_executor):
    server.then = answer_json({"steps": [{"op": "fly", "to": "moon"}]})
    planner = LLMPlanner(config_for(server))
    with InProcessBus(conn, planner, make_executor()) as bus:
        record = bus.run("fly to the moon", timeout=120)
    assert record["status"] == "rejected"
    assert record["moves"] == [] and record["execution"]["bt_steps"] == 0
    assert record["planning"]["attempts"] == 3
    assert all(a["errors"] for a in record["planning"]["log"])


def test_the_planner_choice_of_submit_travels_with_the_job(server, conn):
    server.script = [answer_json(GREEN_TO_RED)]
    built: list[str] = []

    def select(name):
        built.append(name)
        return LLMPlanner(config_for(server))

    service = PlannerService(conn, RulesPlanner(), select=select, block_ms=50, plan_ahead=True)
    plain = client.submit(conn, "Pick up green cube and place it on red plane")
    chosen = client.submit(conn, "zorblax wibble the cube onto the quuxplate", planner="llm")
    service.run_once(50)
    service.run_once(50)
    plans = {job: json.loads(conn.client.get(conn.keys.plan(job))) for job in (plain, chosen)}
    assert plans[plain]["planner"]["name"] == "rules"
    assert plans[chosen]["planner"]["name"] == "llm" and built == ["llm"]
    assert len(server.chat_requests) == 1
    assert conn.client.hget(conn.keys.job(chosen), "planner") == "llm"


def test_a_job_asking_for_a_planner_the_service_lacks_is_refused(conn):
    service = PlannerService(conn, RulesPlanner(), block_ms=50)
    job = client.submit(conn, "sort all cubes", planner="llm")
    service.run_once(50)
    published = json.loads(conn.client.get(conn.keys.plan(job)))
    assert "warning" in published["plan"]
    assert "--planner llm" in published["plan"]["warning"]


# --- the command line ------------------------------------------------------------------------


@pytest.fixture
def llm_env(server, monkeypatch, tmp_path):
    monkeypatch.setenv("LANGROBOT_LLM_BASE_URL", server.base_url)
    monkeypatch.setenv("LANGROBOT_LLM_MODEL", "test-model")
    monkeypatch.setenv("LANGROBOT_LLM_API_KEY", KEY)
    monkeypatch.setenv("LANGROBOT_LLM_CONFIG", str(tmp_path / "no-config.toml"))
    monkeypatch.delenv("LANGROBOT_PLANNER", raising=False)
    return server


def test_plan_show_prompt_prints_the_messages_and_sends_nothing(llm_env, capsys):
    code = main(["plan", "--planner", "llm", "--show-prompt", "stack the blue cube on red"])
    out = capsys.readouterr().out
    assert code == ExitCode.OK
    assert "--- system (" in out and "--- user (26 chars)" in out
    assert "stack the blue cube on red" in out
    assert "response_format: json_schema" in out
    assert "prompt size:" in out and "characters in 2 messages" in out
    assert llm_env.requests == []
    assert KEY not in out


def test_plan_with_the_llm_reports_tokens_and_host_never_the_key(llm_env, capsys):
    llm_env.script = [answer_json(GREEN_TO_RED, prompt_tokens=1234, completion_tokens=56)]
    code = main(["plan", "--planner", "llm", "--json", "put the right green cube on red"])
    out = json.loads(capsys.readouterr().out)
    assert code == ExitCode.OK
    assert out["planner"] == {
        "name": "llm",
        "model": "test-model",
        "host": f"127.0.0.1:{llm_env.port}",
    }
    assert out["planning"]["prompt_tokens"] == 1234 and out["planning"]["prompt_chars"] > 1000
    assert out["refusal_kind"] is None
    assert KEY not in json.dumps(out)


def test_plan_exits_4_when_the_llm_server_is_down(llm_env, monkeypatch, tmp_path, capsys):
    config = tmp_path / "llm.toml"
    config.write_text("[llm]\nretries = 1\nbackoff_s = 0.01\n")
    monkeypatch.setenv("LANGROBOT_LLM_CONFIG", str(config))
    monkeypatch.setenv("LANGROBOT_LLM_BASE_URL", "http://127.0.0.1:9/v1")
    code = main(["plan", "--planner", "llm", "sort all cubes"])
    out = capsys.readouterr().out
    assert code == ExitCode.UNAVAILABLE
    assert "could not be reached" in out
    assert main(["plan", "--planner", "llm", "--json", "sort all cubes"]) == ExitCode.UNAVAILABLE
    assert json.loads(capsys.readouterr().out)["refusal_kind"] == "unavailable"


def test_run_with_llm_planner_from_the_environment(llm_env, monkeypatch, tmp_path, capsys):
    monkeypatch.delenv("LANGROBOT_REDIS_URL", raising=False)
    monkeypatch.setenv("LANGROBOT_REDIS_DIR", str(tmp_path / "redis"))
    monkeypatch.setenv("LANGROBOT_PLANNER", "llm")
    llm_env.script = [answer_json(GREEN_TO_RED)]
    code = main(["run", "--json", "put the right green cube on the red plane"])
    record = assert_valid_record(json.loads(capsys.readouterr().out))
    assert code == ExitCode.OK, record["message"]
    assert record["planner"]["name"] == "llm"
    assert record["final"]["red plane"] == ["green"]


def test_llm_without_a_model_is_a_clear_usage_error(monkeypatch, tmp_path, capsys):
    for var in ("LANGROBOT_LLM_MODEL", "LANGROBOT_LLM_BASE_URL", "LANGROBOT_PLANNER"):
        monkeypatch.delenv(var, raising=False)
    monkeypatch.setenv("LANGROBOT_LLM_CONFIG", str(tmp_path / "none.toml"))
    code = main(["plan", "--planner", "llm", "sort all cubes"])
    err = capsys.readouterr().err
    assert code == ExitCode.USAGE
    assert "no LLM model is configured: set LANGROBOT_LLM_MODEL" in err


def test_submit_puts_the_planner_on_the_job(monkeypatch, tmp_path, capsys):
    monkeypatch.delenv("LANGROBOT_REDIS_URL", raising=False)
    monkeypatch.setenv("LANGROBOT_REDIS_DIR", str(tmp_path / "redis"))
    monkeypatch.setenv("LANGROBOT_PLANNER", "auto")
    prefix = f"llmsubmit-{uuid.uuid4().hex[:8]}:"
    assert main(["submit", "--prefix", prefix, "--no-wait", "sort all cubes"]) == ExitCode.OK
    from_env = capsys.readouterr().out.strip()
    args = ["submit", "--prefix", prefix, "--no-wait", "--planner", "llm", "sort all cubes"]
    assert main(args) == ExitCode.OK
    explicit = capsys.readouterr().out.strip()
    with connect(prefix=prefix, redis_dir=str(tmp_path / "redis")) as c:
        assert c.client.hget(c.keys.job(from_env), "planner") == "auto"
        assert c.client.hget(c.keys.job(explicit), "planner") == "llm"
        entries = [f for _, f in c.client.xrange(c.keys.instructions)]
    assert [e.get("planner") for e in entries] == ["auto", "llm"]


def test_the_dashboard_offers_llm_planners_only_when_a_model_is_configured(llm_env, monkeypatch):
    from langrobot.cli.planner_args import llm_planner_factories
    from langrobot.planning.llm import AutoPlanner

    offered = llm_planner_factories(None)
    assert sorted(offered) == ["auto", "llm"]
    assert isinstance(offered["auto"](), AutoPlanner)
    monkeypatch.delenv("LANGROBOT_LLM_MODEL")
    assert llm_planner_factories(None) == {}
