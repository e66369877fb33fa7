"""The dashboard's HTTP API against a real Redis, the rules planner and a MuJoCo executor.

One cell serves the whole module (as one dashboard serves one cell): tests that
run plans see the moves of the tests before them, and each only asserts what its
own job did.
"""

from __future__ import annotations

import io
import json
import os
import subprocess
import sys
import time
import uuid

import imageio.v3 as iio
import pytest
from fastapi.testclient import TestClient
from PIL import Image
from web_support import delete_prefix, open_conn

from langrobot.bus import client as bus
from langrobot.bus.connection import BusConfig, Connection
from langrobot.pipeline import cell_views, default_executor, default_planner
from langrobot.web.app import MAX_INSTRUCTION_CHARS, TOKEN_COOKIE, Settings, create_app
from langrobot.web.server import CellParts, InProcessExecutor, InProcessPlanner
from langrobot.world.scene import DEFAULT_SCENE

GOOD = "Pick up green cube and place it on red plane"
TOKEN = "s3cret-token-for-tests"


EXTERNAL_URL = os.environ.get("LANGROBOT_TEST_REDIS_URL")


@pytest.fixture(scope="module", params=["embedded", "external"])
def cell_bus(request, web_redis_dir, tmp_path_factory):
    """(conn, record_dir): a prefix with an in-process executor recording every run, on the
    embedded Redis and, when ``LANGROBOT_TEST_REDIS_URL`` is set, on that server too."""
    prefix = f"lrweb:{uuid.uuid4().hex[:10]}:"
    if request.param == "external":
        if not EXTERNAL_URL:
            pytest.skip("LANGROBOT_TEST_REDIS_URL is not set")
        conn = Connection(BusConfig(url=EXTERNAL_URL, prefix=prefix), role="test").open()
    else:
        conn = open_conn(web_redis_dir, prefix)
    record_dir = tmp_path_factory.mktemp("recordings")

    def make() -> CellParts:
        ex = default_executor(None)
        return CellParts(ex, cell_views(ex), ex.cell.close)

    inproc = InProcessExecutor(conn, make, record_dir=record_dir, record_format="gif", frame_hz=8)
    inproc.start()
    planner = InProcessPlanner(conn, lambda: default_planner(None))
    planner.start()
    yield conn, record_dir
    planner.stop()
    inproc.stop()
    delete_prefix(conn)
    conn.close()


def make_client(conn, record_dir=None, token=None, loopback=True, scene=None) -> TestClient:
    settings = Settings(
        planners={"rules": lambda: default_planner(None)},
        token=token,
        loopback=loopback,
        recording_dirs=(record_dir,) if record_dir else (),
        scene=scene,
    )
    return TestClient(create_app(conn, settings), base_url="http://127.0.0.1:8765")


@pytest.fixture(scope="module")
def api(cell_bus) -> TestClient:
    conn, record_dir = cell_bus
    return make_client(conn, record_dir)


def gif_frames(data: bytes) -> tuple[int, int]:
    """(frames, total duration in ms) of a GIF."""
    with Image.open(io.BytesIO(data)) as im:
        total = 0
        for i in range(im.n_frames):
            im.seek(i)
            total += im.info["duration"]
        return im.n_frames, total


def preview(api: TestClient, **body):
    return api.post("/api/preview", json=body)


def run_job(api: TestClient, conn, instruction: str) -> tuple[str, dict]:
    r = preview(api, instruction=instruction)
    assert r.status_code == 200, r.text
    assert r.json()["executable"], r.json()
    r = api.post("/api/execute", json={"preview": r.json()["preview"]})
    assert r.status_code == 200, r.text
    job = r.json()["job"]
    return job, bus.wait_record(conn, job, timeout=120)


# --- reading ----------------------------------------------------------------------------


def test_page_and_static_files_are_served(api):
    page = api.get("/")
    assert page.status_code == 200
    assert 'id="instruction"' in page.text
    assert "innerHTML" not in api.get("/static/app.js").text
    assert api.get("/static/style.css").status_code == 200
    assert "script-src 'self'" in page.headers["content-security-policy"]


def test_info_lists_planners_views_and_limits(api):
    info = api.get("/api/info").json()
    assert info["planners"] == ["rules"]
    assert info["views"] == ["overhead", "perspective"]
    assert info["limits"]["instruction_chars"] == MAX_INSTRUCTION_CHARS


def test_preview_shows_program_plan_verdict_and_prediction_and_moves_nothing(api, cell_bus):
    conn, _ = cell_bus
    records_before = len(bus.records(conn))
    r = preview(api, instruction=GOOD, planner="rules")
    assert r.status_code == 200
    p = r.json()
    assert p["executable"] and not p["refused"]
    assert p["program"]["steps"][0]["op"] == "move"
    assert [s["behaviour"] for s in p["plan"]["children"]][-2:] == ["PickUpCube", "PlaceCube"]
    assert p["steps"][-1] == "4 PlaceCube(target_loc=red plane)"
    assert p["validation"]["ok"] is True
    assert p["validation"]["predicted_final"]["red plane"][-1] == "green"
    assert len(bus.records(conn)) == records_before  # nothing was queued
    assert bus.current(conn) is None


def test_preview_says_how_misspelt_words_were_read(api):
    p = preview(api, instruction="Pick up gren cube and plcae it on red plane").json()
    assert not p["refused"]
    assert p["readings"] == ["read 'gren' as 'green'", "read 'plcae' as 'place'"]
    assert preview(api, instruction=GOOD).json()["readings"] == []


def test_refusal_preview_cannot_be_executed(api):
    p = preview(api, instruction="make me a sandwich").json()
    assert p["refused"] and not p["executable"]
    r = api.post("/api/execute", json={"preview": p["preview"]})
    assert r.status_code == 422
    assert "nothing to execute" in r.json()["error"]


@pytest.mark.parametrize(
    ("body", "status", "words"),
    [
        ({"instruction": "x" * (MAX_INSTRUCTION_CHARS + 1)}, 422, "at most 2,000 are allowed"),
        ({"instruction": "   "}, 422, "empty"),
        ({"instruction": 42}, 422, "an instruction is text"),
        ({"instruction": "stack\x00it"}, 422, "control characters"),
        ({"instruction": GOOD, "planner": "gpt-9"}, 422, "the planners are: rules"),
        ({"plan": "{not json"}, 422, "malformed plan: the plan is not valid JSON"),
        ({"plan": [1, 2]}, 422, "malformed plan"),
        ({"plan": {"children": [{"behaviour": "Dance"}]}}, 422, "Dance"),
        ({"plan": {"children": []}}, 422, "malformed plan"),
    ],
)
def test_bad_previews_get_a_clear_error(api, body, status, words):
    r = preview(api, **body)
    assert r.status_code == status, r.text
    assert words in r.json()["error"]


def test_bad_request_bodies(api):
    deep = b'{"plan": ' + b"[" * 100 + b"]" * 100 + b"}"
    cases = [
        (b"not json", "application/json", 400, "not valid JSON"),
        (b"[1, 2]", "application/json", 400, "JSON object"),
        (deep, "application/json", 400, "at most 33 levels"),
        (
            b'{"instruction": 1' + b"0" * 50 + b"}",
            "application/json",
            400,
            "a number of 51 characters",
        ),
        (b"\xff\xfe", "application/json", 400, "UTF-8"),
        (b'{"instruction": "hi"}', "text/plain", 415, "JSON"),
        (b'{"instruction": "' + b"a" * 1_200_000 + b'"}', "application/json", 413, "limit"),
    ]
    for raw, ctype, status, words in cases:
        r = api.post("/api/preview", content=raw, headers={"Content-Type": ctype})
        assert r.status_code == status, (raw[:30], r.text)
        assert words in r.json()["error"]


def test_cross_origin_posts_and_foreign_hosts_are_refused(api):
    r = api.post(
        "/api/preview", json={"instruction": GOOD}, headers={"Origin": "http://evil.example"}
    )
    assert r.status_code == 403
    r = api.get("/api/info", headers={"Host": "evil.example:8765"})
    assert r.status_code == 403
    assert "loopback" in r.json()["error"]


def test_a_hand_written_plan_is_checked_and_an_impossible_one_is_not_executable(api):
    ok = preview(
        api,
        plan=json.dumps(
            {
                "children": [
                    {"behaviour": "TargetedSearch", "target_color": "blue", "zone": "right"},
                    {"behaviour": "PickUpCube"},
                    {"behaviour": "PlaceCube", "target_loc": "storage area"},
                ]
            }
        ),
    ).json()
    assert ok["planner"]["name"] == "manual" and ok["executable"]
    bad = preview(
        api,
        plan={
            "children": [
                {"behaviour": "TargetedSearch", "target_color": "blue", "zone": "top"},
                {"behaviour": "PickUpCube"},
                {"behaviour": "PlaceCube", "target_loc": "storage area"},
            ]
        },
    ).json()
    assert not bad["executable"]
    assert bad["validation"]["errors"][0]["step"] == 1
    r = api.post("/api/execute", json={"preview": bad["preview"]})
    assert r.status_code == 422


def test_execute_needs_a_known_preview(api):
    assert api.post("/api/execute", json={"preview": "nope"}).status_code == 422
    r = api.post("/api/execute", json={"preview": "1700000000000-0123456789"})
    assert r.status_code == 404
    assert "preview again" in r.json()["error"]


# --- running ----------------------------------------------------------------------------


def test_preview_then_execute_runs_exactly_the_previewed_plan(api, cell_bus):
    conn, _ = cell_bus
    api.get("/api/live?watch=1")  # a page is open: the executor sends pictures
    p = preview(api, instruction=GOOD).json()
    job = api.post("/api/execute", json={"preview": p["preview"]}).json()["job"]
    again = api.post("/api/execute", json={"preview": p["preview"]})
    assert again.status_code == 409  # one preview, one execution
    record = bus.wait_record(conn, job, timeout=120)
    assert record["status"] == "succeeded"
    assert record["plan"] == p["plan"]
    assert record["planner"]["name"] == "rules"
    assert record["moves"][0]["to"] == "red plane"

    assert api.get(f"/api/jobs/{job}").json()["status"] == "succeeded"
    full = api.get(f"/api/records/{job}").json()
    assert full["instruction"] == GOOD
    rows = api.get("/api/records?count=5").json()
    assert rows[0]["id"] == job and rows[0]["status"] == "succeeded" and rows[0]["recording"]
    moves = api.get("/api/moves?count=5").json()
    assert moves[-1]["id"] == job and moves[-1]["to"] == "red plane"
    live = api.get("/api/live").json()
    assert live["tree"]["id"] == job
    assert {n["status"] for n in live["tree"]["nodes"]} == {"SUCCESS"}
    assert [e["type"] for e in live["events"] if e["job"] == job][-1] == "plan_ended"
    scene = api.get("/api/scene").json()
    assert "green" in scene["final"]["red plane"]

    # the run's recording (GIF) is linked and decodes; frames as the sim clock passed
    gif = api.get(f"/api/records/{job}/recording")
    assert gif.status_code == 200 and gif.headers["content-type"] == "image/gif"
    frames, total_ms = gif_frames(gif.content)
    assert record["recording"]["frames"] > 10
    # identical consecutive frames are merged into one longer one: the duration keeps the count
    assert frames <= record["recording"]["frames"]
    assert total_ms == record["recording"]["frames"] * 100

    # a frame was published as the run ended, so the idle page shows the cell
    img = api.get("/api/camera/perspective")
    assert img.status_code == 200 and img.headers["content-type"] == "image/jpeg"
    assert iio.imread(img.content, extension=".jpg").shape == (240, 320, 3)
    assert iio.imread(api.get("/api/camera/overhead").content, extension=".jpg").shape[:2] == (
        240,
        240,
    )


def test_a_preview_taken_before_another_run_ended_is_refused(api, cell_bus):
    conn, _ = cell_bus
    stale = preview(api, instruction="Pick up blue cube and place it on green plane").json()
    run_job(api, conn, "Pick up red cube and place it on blue plane")
    r = api.post("/api/execute", json={"preview": stale["preview"]})
    assert r.status_code == 409
    assert "preview again" in r.json()["error"]


def test_stop_with_nothing_running_and_bad_job_ids(api):
    assert api.post("/api/stop", json={}).json() == {"job": None}
    assert api.post("/api/stop", json={"job": "../etc"}).status_code == 422
    assert api.get("/api/records/..%2Fx").status_code in (404, 422)
    assert api.get("/api/records/1700000000000-0123456789").status_code == 404
    assert api.get("/api/jobs/1700000000000-0123456789").status_code == 404
    assert api.get("/api/live?after=DROP").status_code == 422
    assert api.get("/api/records?count=100000").status_code == 422
    assert api.get("/api/moves?count=0").status_code == 422
    r = api.get("/api/camera/selfie")
    assert r.status_code == 404 and "the views are: overhead, perspective" in r.json()["error"]


def test_recordings_outside_the_served_directory_are_not_served(cell_bus, tmp_path):
    conn, _ = cell_bus
    other = make_client(conn, record_dir=tmp_path)  # serves another directory
    job = bus.records(conn, count=1)[0]
    rows = other.get("/api/records?count=1").json()
    assert rows
    r = other.get(f"/api/records/{rows[0]['id']}/recording")
    assert r.status_code == 404 and "--record-dir" in r.json()["error"]
    assert job  # the record itself is still readable
    assert other.get(f"/api/records/{rows[0]['id']}").status_code == 200


def test_a_dashboard_without_frames_says_so(web_redis_dir, fresh_prefix):
    conn = open_conn(web_redis_dir, fresh_prefix)
    try:
        api = make_client(conn)
        r = api.get("/api/camera/overhead")
        assert r.status_code == 404 and "no overhead frame yet" in r.json()["error"]
        assert api.get("/api/live?watch=1").json()["cameras"] == {}
        assert conn.client.exists(conn.keys.camera_watch)  # the executor would now render
    finally:
        delete_prefix(conn)
        conn.close()


# --- the token ----------------------------------------------------------------------------


def test_token_is_required_on_every_request(web_redis_dir, fresh_prefix):
    conn = open_conn(web_redis_dir, fresh_prefix)
    try:
        api = make_client(conn, token=TOKEN, loopback=False)
        for path in ("/", "/api/info", "/static/app.js", "/api/camera/overhead"):
            r = api.get(path, headers={"Host": "cell.example:8765"})
            assert r.status_code == 401, path
            assert "token" in r.json()["error"]
        wrong = api.get("/api/info", headers={"Authorization": "Bearer nope"})
        assert wrong.status_code == 401 and "wrong token" in wrong.json()["error"]
        post = api.post("/api/preview", json={"instruction": GOOD})
        assert post.status_code == 401
        ok = api.get("/api/info", headers={"Authorization": f"Bearer {TOKEN}"})
        assert ok.status_code == 200
        # the page's URL carries the token once; the browser keeps it as a cookie
        page = api.get(f"/?token={TOKEN}")
        assert page.status_code == 200
        assert "httponly" in page.headers["set-cookie"].lower()
        assert api.get("/api/info").status_code == 200
        api.cookies.clear()
        api.cookies.set(TOKEN_COOKIE, "an-old-token")
        assert api.get("/api/info").status_code == 401
        assert api.get(f"/?token={TOKEN}").status_code == 200  # the URL's token replaces it
        assert api.get("/api/info").status_code == 200
        api.cookies.clear()
        assert api.get(f"/?token={TOKEN}x").status_code == 401
    finally:
        delete_prefix(conn)
        conn.close()


def test_beside_a_separate_executor_process(web_redis_dir, fresh_prefix, tmp_path):
    """The dashboard only talks to Redis: a `langrobot executor` process runs its plans and
    publishes the camera frames."""
    env = dict(os.environ)
    env.pop("LANGROBOT_REDIS_URL", None)
    env.update(LANGROBOT_REDIS_DIR=str(web_redis_dir), LANGROBOT_REDIS_PREFIX=fresh_prefix)
    log = (tmp_path / "executor.log").open("w")
    proc = subprocess.Popen(
        [sys.executable, "-m", "langrobot", "executor", "--no-json-commands"],
        env=env,
        stdout=log,
        stderr=subprocess.STDOUT,
    )
    conn = open_conn(web_redis_dir, fresh_prefix)
    planner = InProcessPlanner(conn, lambda: default_planner(None))
    planner.start()
    try:
        api = make_client(conn)
        for _ in range(300):  # the executor takes the cell's lock when it is up
            if conn.client.exists(conn.keys.executor_lock) or proc.poll() is not None:
                break
            time.sleep(0.1)
        assert conn.client.exists(conn.keys.executor_lock), (tmp_path / "executor.log").read_text()
        first = api.get("/api/camera/overhead")
        assert first.status_code == 200  # a picture before any run
        api.get("/api/live?watch=1")
        job, record = run_job(api, conn, GOOD)
        assert record["status"] == "succeeded"
        assert record["bus"]["executor"] == "executor"
        seq = int(api.get("/api/camera/perspective").headers["x-frame-seq"])
        assert seq >= 2
    finally:
        planner.stop()
        proc.terminate()
        proc.wait(30)
        log.close()
        delete_prefix(conn)
        conn.close()


def test_a_token_is_made_for_any_address_but_loopback():
    from langrobot.web.server import is_loopback, resolve_token

    for host in ("127.0.0.1", "127.0.0.2", "localhost", "::1", "[::1]"):
        assert is_loopback(host) and resolve_token(host, None) is None
    for host in ("0.0.0.0", "192.168.1.20", "::", "cell.example"):
        assert not is_loopback(host)
        first, second = resolve_token(host, None), resolve_token(host, None)
        assert first and len(first) >= 24 and first != second
    assert resolve_token("0.0.0.0", "given") == "given"


def test_serve_refuses_a_port_in_use_before_starting_anything(capsys):
    import socket

    from langrobot.cli.main import main

    with socket.socket() as busy:
        busy.bind(("127.0.0.1", 0))
        busy.listen()
        port = busy.getsockname()[1]
        assert main(["serve", "--port", str(port)]) == 2
    err = capsys.readouterr().err
    assert f"cannot listen on 127.0.0.1:{port}" in err and "--port" in err


def test_the_planner_choice_reaches_an_llm_planner(web_redis_dir, fresh_prefix):
    """The LLM planner (against a real chat-completions server on loopback) is one choice;
    its answer is previewed like the offline planner's, and a server that fails gives a
    refusal with the reason, never an error page."""
    from langrobot.planning.llm import LLMConfig, LLMPlanner
    from llm_server import ChatServer, answer_json, error

    conn = open_conn(web_redis_dir, fresh_prefix)
    try:
        with ChatServer([answer_json({"steps": [{"op": "sort"}]})], then=error(500)) as server:
            config = LLMConfig(
                model="test-model",
                base_url=server.base_url,
                api_key="sk-test",
                timeout_s=2.0,
                retries=0,
            )
            settings = Settings(
                planners={
                    "rules": lambda: default_planner(None),
                    "llm": lambda: LLMPlanner(config),
                }
            )
            api = TestClient(create_app(conn, settings), base_url="http://127.0.0.1:8765")
            assert api.get("/api/info").json()["planners"] == ["rules", "llm"]
            p = preview(api, instruction="tidy up by colour", planner="llm").json()
            assert p["planner"]["name"] == "llm" and p["planner"]["model"] == "test-model"
            assert p["program"]["steps"] == [{"op": "sort"}]
            assert p["executable"] and len(p["steps"]) == 19
            failed = preview(api, instruction="tidy up by colour", planner="llm").json()
            assert failed["refused"] and not failed["executable"]
            assert "500" in failed["plan"]["warning"] or "server" in failed["plan"]["warning"]
            assert "sk-test" not in json.dumps(failed)
    finally:
        delete_prefix(conn)
        conn.close()


# --- hostile input (issue 19 D1, D5, D6, D7) ----------------------------------------------

SURROGATE_PLAN = '{"children": [{"behaviour": "Scan\\ud800SearchArea"}]}'
"""Valid ASCII JSON whose string escapes half a character (a lone surrogate)."""


def test_a_stored_record_with_a_lone_surrogate_does_not_break_the_records_views(
    web_redis_dir, fresh_prefix
):
    from langrobot.bus import messages as m

    conn = open_conn(web_redis_dir, fresh_prefix)
    try:
        api = make_client(conn)
        bad, good = m.new_id(), m.new_id()
        for job_id, warning in ((bad, "odd \ud800 text"), (good, "fine")):
            record = {"instruction": "x", "status": "rejected", "message": warning}
            text = m.dumps(record)  # ASCII: the surrogate travels as an escape
            conn.client.set(conn.keys.record(job_id), text)
            conn.client.xadd(
                conn.keys.records, {"id": job_id, "status": "rejected", "record": text}
            )
        listed = api.get("/api/records")
        assert listed.status_code == 200, listed.text
        assert [r["id"] for r in listed.json()] == [good]
        one = api.get(f"/api/records/{bad}")
        assert one.status_code == 422
        assert "lone surrogate" in one.json()["error"]
        assert api.get(f"/api/records/{good}").json()["message"] == "fine"
    finally:
        delete_prefix(conn)
        conn.close()


@pytest.mark.parametrize(
    ("body", "status"),
    [
        ('{"plan": ' + SURROGATE_PLAN + "}", 400),
        ('{"plan": {"warning": "no \\udc00"}}', 400),
        ('{"instruction": "sort \\ud800 all"}', 400),
        ('{"plan": ' + json.dumps(SURROGATE_PLAN) + "}", 422),
    ],
)
def test_a_preview_with_a_lone_surrogate_escape_is_refused(api, body, status):
    r = api.post("/api/preview", content=body, headers={"Content-Type": "application/json"})
    assert r.status_code == status, r.text
    assert "lone surrogate escape" in r.json()["error"]


def test_a_chunked_body_is_read_only_up_to_the_limit(web_redis_dir, fresh_prefix):
    """A body without Content-Length is refused once it passes the limit, not read whole."""
    import asyncio

    from langrobot.web.app import MAX_BODY_BYTES

    conn = open_conn(web_redis_dir, fresh_prefix)
    app = create_app(conn, Settings(planners={"rules": lambda: default_planner(None)}))
    chunk = b"a" * 65536
    offered = 4 * MAX_BODY_BYTES // len(chunk)
    sent = 0
    answer: dict = {}

    async def receive():
        nonlocal sent
        sent += 1
        return {"type": "http.request", "body": chunk, "more_body": sent < offered}

    async def send(message):
        if message["type"] == "http.response.start":
            answer["status"] = message["status"]
        elif message["type"] == "http.response.body":
            answer["body"] = answer.get("body", b"") + message.get("body", b"")

    scope = {
        "type": "http",
        "asgi": {"version": "3.0"},
        "http_version": "1.1",
        "method": "POST",
        "scheme": "http",
        "path": "/api/preview",
        "raw_path": b"/api/preview",
        "query_string": b"",
        "root_path": "",
        "headers": [
            (b"host", b"127.0.0.1:8765"),
            (b"content-type", b"application/json"),
            (b"transfer-encoding", b"chunked"),
        ],
        "client": ("127.0.0.1", 50000),
        "server": ("127.0.0.1", 8765),
    }
    try:
        asyncio.run(app(scope, receive, send))
    finally:
        delete_prefix(conn)
        conn.close()
    assert answer["status"] == 413
    assert b"over the limit" in answer["body"]
    assert sent <= MAX_BODY_BYTES // len(chunk) + 2  # not the 4 MiB offered


def test_any_loopback_address_is_usable_and_odd_host_headers_are_not(web_redis_dir, fresh_prefix):
    conn = open_conn(web_redis_dir, fresh_prefix)
    try:
        api = make_client(conn, token=TOKEN)  # langrobot serve --host 127.0.0.2 --token ...
        auth = {"Authorization": f"Bearer {TOKEN}"}
        for host in ("127.0.0.2:8765", "127.0.0.2", "localhost:8765", "[::1]:8765", "[::1]"):
            r = api.get("/api/info", headers={"Host": host, **auth})
            assert r.status_code == 200, (host, r.text)
        for host in ("localhost:evil.example", "[::1]evil.example", "evil.example", "10.0.0.1"):
            r = api.get("/api/info", headers={"Host": host, **auth})
            assert r.status_code == 403, host
            assert "loopback" in r.json()["error"]
    finally:
        delete_prefix(conn)
        conn.close()


def test_a_slow_llm_preview_does_not_hold_up_another_preview(web_redis_dir, fresh_prefix):
    """While one browser's LLM preview waits on a server that has not answered, another
    browser's preview (rules, and a second LLM one) is planned at once."""
    import threading

    from langrobot.planning.llm import LLMConfig, LLMPlanner
    from llm_server import ChatServer, answer_json

    arrived, release = threading.Event(), threading.Event()

    def stalled(_request):
        arrived.set()
        release.wait(120)
        return answer_json({"steps": [{"op": "sort"}]})

    conn = open_conn(web_redis_dir, fresh_prefix)
    try:
        with ChatServer([stalled], then=answer_json({"steps": [{"op": "sort"}]})) as server:
            config = LLMConfig(
                model="test-model",
                base_url=server.base_url,
                api_key="sk-test",
                timeout_s=120.0,
                retries=0,
            )
            settings = Settings(
                planners={"rules": lambda: default_planner(None), "llm": lambda: LLMPlanner(config)}
            )
            api = TestClient(create_app(conn, settings), base_url="http://127.0.0.1:8765")
            slow: dict = {}
            first = threading.Thread(
                target=lambda: slow.update(r=preview(api, instruction="tidy up", planner="llm"))
            )
            first.start()
            try:
                assert arrived.wait(60)
                others: dict = {}
                done = threading.Event()

                def second() -> None:
                    others["rules"] = preview(api, instruction=GOOD, planner="rules")
                    others["llm"] = preview(api, instruction="tidy up", planner="llm")
                    done.set()

                threading.Thread(target=second, daemon=True).start()
                assert done.wait(60), "a preview waited for the stalled LLM preview"
                assert not release.is_set() and "r" not in slow
                assert others["rules"].json()["executable"]
                assert others["llm"].json()["program"]["steps"] == [{"op": "sort"}]
            finally:
                release.set()
                first.join(60)
            assert slow["r"].json()["executable"]
    finally:
        delete_prefix(conn)
        conn.close()


def test_the_moves_listed_are_the_current_cells_only(web_redis_dir, fresh_prefix):
    """Issue 19 A: moves of cells that no longer exist are not listed."""
    conn = open_conn(web_redis_dir, fresh_prefix)
    move = {"cube": "green-2", "color": "green", "from": "right", "to": "red plane"}
    try:
        api = make_client(conn)
        # the one stream older versions kept for every cell of the prefix
        conn.client.xadd(f"{fresh_prefix}moves", {"id": "old", "move": json.dumps(move)})
        assert api.get("/api/moves").json() == []
        from langrobot.bus.history import add_moves, start_cell_session

        gone = start_cell_session(conn)
        pipe = conn.client.pipeline()
        add_moves(pipe, conn, gone, "job-1", [move])
        pipe.execute()
        assert [m["id"] for m in api.get("/api/moves").json()] == ["job-1"]
        start_cell_session(conn)  # another cell (or a reset)
        assert api.get("/api/moves").json() == []
    finally:
        delete_prefix(conn)
        conn.close()


def test_the_preview_has_a_picture_of_the_predicted_result(api, cell_bus):
    conn = cell_bus[0] if isinstance(cell_bus, tuple) else cell_bus
    p = preview(api, instruction="Pick up green cube and place it on red plane").json()
    r = api.get(f"/api/preview/{p['preview']}/picture")  # this client was given no scene
    assert r.status_code == 404 and "does not know the cell's scene" in r.json()["error"]
    with_scene = make_client(conn, scene=DEFAULT_SCENE)
    r = with_scene.get(f"/api/preview/{p['preview']}/picture")
    assert r.status_code == 200 and r.headers["content-type"] == "image/png"
    with Image.open(io.BytesIO(r.content)) as im:
        assert im.size == (480, 360)
    refused = preview(api, instruction="make me a sandwich").json()
    r = with_scene.get(f"/api/preview/{refused['preview']}/picture")
    assert r.status_code == 404 and "validator" in r.json()["error"]
    assert with_scene.get("/api/preview/1234567890123-abcdefabcd/picture").status_code == 404
