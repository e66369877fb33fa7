"""The dashboard's watching routes against a real embedded Redis, the rules planner and
a MuJoCo executor in a thread: the pace, the blackboard panel, camera frames newer than
the page's, and the replay of a finished run from its record."""

from __future__ import annotations

import io
import uuid

import pytest
from fastapi.testclient import TestClient
from PIL import Image
from web_support import delete_prefix, open_conn

from langrobot.bus import client as bus
from langrobot.pipeline import cell_views, default_executor, default_planner
from langrobot.web.app import Settings, create_app
from langrobot.web.server import CellParts, InProcessExecutor, InProcessPlanner
from langrobot.world.scene import DEFAULT_SCENE

GOOD = "Pick up green cube and place it on red plane"
RANK = {"idle": 0, "RUNNING": 1, "SUCCESS": 2, "FAILURE": 2, "STOPPED": 2}


@pytest.fixture(scope="module")
def cell(web_redis_dir):
    conn = open_conn(web_redis_dir, f"lrwatch:{uuid.uuid4().hex[:10]}:")

    def make() -> CellParts:
        ex = default_executor(None)
        return CellParts(ex, cell_views(ex), ex.cell.close)

    inproc = InProcessExecutor(conn, make, frame_hz=8)
    inproc.start()
    planner = InProcessPlanner(conn, lambda: default_planner(None))
    planner.start()
    settings = Settings(planners={"rules": lambda: default_planner(None)}, scene=DEFAULT_SCENE)
    api = TestClient(create_app(conn, settings), base_url="http://127.0.0.1:8765")
    yield conn, api
    planner.stop()
    inproc.stop()
    delete_prefix(conn)
    conn.close()


@pytest.fixture(scope="module")
def finished(cell):
    """(job id, record) of one run of GOOD."""
    conn, api = cell
    preview = api.post("/api/preview", json={"instruction": GOOD}).json()
    job = api.post("/api/execute", json={"preview": preview["preview"]}).json()["job"]
    return job, bus.wait_record(conn, job, timeout=120)


def test_the_pace_is_read_and_changed(cell):
    _, api = cell
    assert api.get("/api/pace").json() == {
        "speed": None,
        "paused": False,
        "text": "as fast as possible",
    }
    assert api.post("/api/pace", json={"speed": 2}).json()["text"] == "x2"
    paused = api.post("/api/pace", json={"paused": True}).json()
    assert paused == {"speed": 2.0, "paused": True, "text": "x2, paused"}
    for bad in ({"speed": 0}, {"speed": "fast"}, {"paused": "yes"}, {"tempo": 1}):
        answer = api.post("/api/pace", json=bad)
        assert answer.status_code == 422, bad
        assert "speed" in answer.json()["error"] or "paused" in answer.json()["error"]
    assert api.get("/api/pace").json()["paused"] is True  # a bad request changed nothing
    back = api.post("/api/pace", json={"speed": "max", "paused": False}).json()
    assert back["text"] == "as fast as possible"


def test_frames_newer_than_the_page_has(cell):
    _, api = cell
    first = api.get("/api/frames/perspective?after=0")
    assert first.status_code == 200  # the executor published one at its start
    assert first.headers["content-type"] == "image/jpeg"
    seq = int(first.headers["X-Frame-Seq"])
    assert float(first.headers["X-Sim-Time"]) >= 0
    assert api.get(f"/api/frames/perspective?after={seq}").status_code == 204
    assert api.get("/api/frames/sideways").status_code == 404


def test_the_blackboard_panel_after_a_run(cell, finished):
    _, api = cell
    job, _ = finished
    board = api.get("/api/board").json()
    assert board["job"] == job
    assert set(board["board"]) == {"held", "target", "detection"}
    assert board["board"]["held"] is None  # the cube was put down
    assert board["board"]["detection"].startswith("green at (")
    assert board["pace"]["text"]


def test_the_replay_of_a_run(cell, finished):
    _, api = cell
    job, record = finished
    assert record["status"] == "succeeded"
    replay = api.get(f"/api/records/{job}/replay").json()
    frames = replay["frames"]
    assert replay["steps"] == len(record["plan"]["children"])
    assert [n["status"] for n in frames[0]["nodes"]] == ["idle"] * (replay["steps"] + 1)
    assert [n["status"] for n in frames[-1]["nodes"]] == ["SUCCESS"] * (replay["steps"] + 1)
    for before, after in zip(frames, frames[1:], strict=False):  # statuses never go back
        assert after["t"] >= before["t"]
        ranks = zip(before["nodes"][1:], after["nodes"][1:], strict=True)
        assert all(RANK[b["status"]] <= RANK[a["status"]] for b, a in ranks)
    texts = [f["text"] for f in frames]
    assert any(t.startswith("step 4 PlaceCube(red plane) succeeded in ") for t in texts)
    assert any(t.startswith("step 4 moved green-") for t in texts)
    held = [f["board"]["held"] for f in frames]
    assert any(h and h.startswith("green-") and "from" in h for h in held)  # while carried
    assert held[-1] is None
    assert frames[-1]["picture"] == replay["steps"]
    # the pictures: the start, and the cell after every step (480 x 360)
    start = api.get(f"/api/records/{job}/replay/picture?steps=0")
    end = api.get(f"/api/records/{job}/replay/picture?steps={replay['steps']}")
    assert start.status_code == end.status_code == 200
    a, b = Image.open(io.BytesIO(start.content)), Image.open(io.BytesIO(end.content))
    assert a.size == b.size == (480, 360)
    assert a.tobytes() != b.tobytes()  # the green cube moved
    assert api.get(f"/api/records/{job}/replay/picture?steps=-1").status_code == 422
