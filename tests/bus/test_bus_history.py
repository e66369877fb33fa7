"""References to earlier instructions through the services: the planner reads the cell's
move history from the ``moves`` stream, so a second instruction can undo the first or put
its cube back (the real rules planner and the real MuJoCo executor, driven with run_once)."""

from __future__ import annotations

import pytest

from langrobot.bus import client
from langrobot.bus.executor_service import ExecutorService
from langrobot.bus.planner_service import PlannerService


@pytest.fixture
def services(make_planner, make_executor):
    """``services(conn)`` -> a planner and an executor service; the executor's MuJoCo cell
    is closed at the end (a process that leaks cells runs out of rendering contexts)."""
    cells = []

    def make(conn):
        planner = PlannerService(conn, make_planner(), block_ms=0)
        sim = make_executor()
        cells.append(sim.cell)
        executor = ExecutorService(conn, sim, block_ms=0, json_channel=None, lock_wait_s=0)
        return planner, executor

    yield make
    for cell in cells:
        cell.close()


def run(conn, planner, executor, text: str) -> dict:
    job = client.submit(conn, text)
    assert planner.run_once() == 1
    assert executor.run_once() == 1
    return client.wait_record(conn, job, timeout=5)


def trips(record: dict) -> list[tuple[str, str, str]]:
    return [(m["cube"], m["from"], m["to"]) for m in record["moves"]]


def test_undo_that_reverses_the_previous_instruction(conn, services):
    planner, executor = services(conn)
    first = run(conn, planner, executor, "Stack both red cubes on the storage area.")
    assert first["status"] == "succeeded", first["message"]
    assert first["final"]["storage area"] == ["red", "red"]
    bottom, top = (m["cube"] for m in first["moves"])
    undo = run(conn, planner, executor, "Undo that.")
    assert undo["status"] == "succeeded", undo["message"]
    # the top cube comes off first, and each goes back to the zone it came from
    assert trips(undo) == [(top, "storage area", "center"), (bottom, "storage area", "center")]
    assert undo["final"]["storage area"] == []
    assert sorted(undo["final"]["center"]) == ["blue", "green", "red", "red"]
    assert undo["program"]["steps"] == [
        {"op": "return", "ref": "last_instruction", "to": "origin", "order": "reverse"}
    ]
    executor.close()


def test_put_it_back_returns_the_last_moved_cube(conn, services):
    planner, executor = services(conn)
    first = run(
        conn, planner, executor, "Move the green cube from the right zone to the red plane."
    )
    assert first["status"] == "succeeded", first["message"]
    ((cube, _, _),) = trips(first)
    back = run(conn, planner, executor, "Put it back.")
    assert back["status"] == "succeeded", back["message"]
    assert trips(back) == [(cube, "red plane", "right")]
    assert back["final"]["red plane"] == [] and sorted(back["final"]["right"]) == ["blue", "green"]
    executor.close()


def test_the_cubes_moved_last_time_go_back_where_they_came_from(conn, services):
    planner, executor = services(conn)
    first = run(conn, planner, executor, "Move both cubes from the right zone to the green plane.")
    assert first["status"] == "succeeded", first["message"]
    moved = {m["cube"]: m["from"] for m in first["moves"]}  # cube -> where it came from
    back = run(
        conn,
        planner,
        executor,
        "Move the cubes you moved last time back to where they came from.",
    )
    assert back["status"] == "succeeded", back["message"]
    assert (
        {m["cube"]: m["to"] for m in back["moves"]}
        == moved
        == {"green-2": "right", "blue-2": "right"}
    )
    assert back["final"]["green plane"] == [] and sorted(back["final"]["right"]) == [
        "blue",
        "green",
    ]
    executor.close()


def test_without_an_earlier_instruction_undo_is_refused_and_nothing_moves(conn, services):
    planner, executor = services(conn)
    record = run(conn, planner, executor, "Undo that.")
    assert record["status"] == "rejected"
    assert "history" in record["message"]
    assert record["moves"] == [] and client.moves(conn) == []
    executor.close()
