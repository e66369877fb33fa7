"""The dashboard's question API (web/asking.py) against a real Redis, the rules planner
and a MuJoCo executor: choices planned with their predictions, a pick planned again, a
bad choice refused, and jobs held on a question listed and opened."""

from __future__ import annotations

import test_api

from langrobot.bus import client as bus

api, cell_bus = test_api.api, test_api.cell_bus
"""The API tests' fixtures, for this module's own cell."""

AMBIGUOUS = "pick up the green cube and place it on the red plane"


def test_a_question_preview_lists_planned_choices_and_a_pick_plans_one(api):
    p = api.post("/api/preview", json={"instruction": AMBIGUOUS}).json()
    assert p["refused"] and not p["executable"]
    q = p["question"]
    assert q["kind"] == "which_reading" and q["job"] is None
    assert [c["label"] for c in q["choices"]] == [
        "green-1, in the center zone",
        "green-2, in the right zone",
    ]
    assert all(c["ok"] for c in q["choices"])
    first, second = (c["predicted_final"] for c in q["choices"])
    assert first["red plane"] == second["red plane"] == ["green"]  # by colour, as records
    assert first["right"] == ["green", "blue"] and second["right"] == ["blue"]
    assert q["choices"][1]["effect"] == ["move green-2 from the right zone to the red plane"]
    assert q["choices"][0]["preview"] != q["choices"][1]["preview"]

    bad = api.post("/api/answer", json={"preview": p["preview"], "choice": 3})
    assert bad.status_code == 422
    assert bad.json()["error"] == (
        "choice 3 is not one of the question's 2 choices (1-2): "
        "1. green-1, in the center zone; 2. green-2, in the right zone"
    )
    picked = api.post("/api/answer", json={"preview": p["preview"], "choice": 2}).json()
    assert picked["executable"] and picked["question"] is None
    assert picked["planning"]["asked"]["answer"] == 2
    assert [m["cube"] for m in picked["validation"]["predicted_moves"]] == ["green-2"]
    plain = api.post("/api/preview", json={"instruction": "sort all cubes by colour"}).json()
    assert plain["question"] is None
    no_question = api.post("/api/answer", json={"preview": plain["preview"], "choice": 1})
    assert no_question.status_code == 422 and "asks no question" in no_question.json()["error"]


def test_a_job_held_on_its_question_is_listed_and_opened(api, cell_bus):
    conn, _ = cell_bus
    job = bus.submit(conn, AMBIGUOUS, ask=True)
    assert bus.wait_outcome(conn, job, timeout=60)["status"] == "needs_answer"
    listed = api.get("/api/questions").json()
    assert {"job": job, "instruction": AMBIGUOUS, "choices": 2}.items() <= next(
        j for j in listed if j["job"] == job
    ).items()
    shown = api.post("/api/questions/show", json={"job": job}).json()
    assert shown["refused"] and shown["question"]["job"] == job
    picked = api.post("/api/answer", json={"preview": shown["preview"], "choice": 1}).json()
    assert picked["answers_job"] == job and picked["executable"]
    assert api.post("/api/execute", json={"preview": picked["preview"]}).json() == {"job": job}
    record = bus.wait_record(conn, job, timeout=120)
    assert [m["cube"] for m in record["moves"]] == ["green-1"]
    assert record["planning"]["asked"]["answer"] == 1
    assert all(j["job"] != job for j in api.get("/api/questions").json())
    assert api.post("/api/questions/show", json={"job": job}).status_code == 404
