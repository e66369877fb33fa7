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


# --- issue 19 A: a history every entry of which can be read, one per cell session --------

T05 = (
    "Build two mixed stacks: first stack on red plane with red then green then blue; "
    "second stack on blue plane with red then green then blue."
)


def test_a_cube_knocked_loose_is_an_event_and_later_instructions_plan_normally(conn, make_planner):
    """T05 with 10 mm of perception noise on seed 2 knocks blue-1 loose once (the
    recovery puts it on the red plane). The history says so as events, never as a move to
    a place named 'loose', and the next instruction refers to the history as usual."""
    from langrobot.pipeline import default_executor
    from langrobot.world.scene import DEFAULT_SCENE

    sim = default_executor(DEFAULT_SCENE.with_seed(2), viewer=False, noise_mm=10.0)
    try:
        planner = PlannerService(conn, make_planner(), block_ms=0)
        executor = ExecutorService(conn, sim, block_ms=0, json_channel=None, lock_wait_s=0)
        first = run(conn, planner, executor, T05)
        assert first["status"] == "succeeded", first["message"]
        assert ("blue-1", "center", "loose") in trips(first)  # the record says what happened
        history = client.history(conn)
        assert [(h["cube"], h["from"], h["to"], h.get("event")) for h in history][2:4] == [
            ("blue-1", "center", "unknown", "left_locations"),
            ("blue-1", "unknown", "red plane", "returned"),
        ]
        assert all(h["job"] == first["bus"]["id"] for h in history)
        back = run(conn, planner, executor, "Put it back.")
        assert back["status"] == "succeeded", back["message"]
        assert trips(back) == [("blue-2", "blue plane", "right")]
        executor.close()
    finally:
        sim.cell.close()


def test_each_cell_has_its_own_history_and_every_record_names_its_session(conn, services):
    """A new executor service builds a new cell: its planner sees none of the moves the
    cell before it made, and the moves of that cell are gone from the listing."""
    from langrobot.bus.history import cell_session

    planner, executor = services(conn)
    first = run(
        conn, planner, executor, "Move the green cube from the right zone to the red plane."
    )
    assert first["status"] == "succeeded", first["message"]
    assert first["cell_session"] == cell_session(conn) == executor.cell_session
    assert [m["cube"] for m in client.moves(conn)] == ["green-2"]
    executor.close()

    planner, executor = services(conn)  # a fresh cell on the same Redis and prefix
    executor.start()
    assert executor.cell_session != first["cell_session"]
    assert client.history(conn) == [] and client.moves(conn) == []
    assert not conn.client.exists(conn.keys.moves(first["cell_session"]))
    again = run(conn, planner, executor, "Put it back.")
    assert again["status"] == "rejected"
    assert "history" in again["message"]
    assert again["cell_session"] == executor.cell_session
    executor.close()


def test_a_reset_begins_a_new_history_and_the_old_shared_stream_is_dropped(conn, services):
    from langrobot.bus.history import session_moves

    conn.client.xadd(  # as older versions wrote every cell's moves, one of them unreadable
        conn.keys.moves_before_sessions,
        {"id": "old", "move": '{"cube": "blue-1", "color": "blue", "from": "x", "to": "loose"}'},
    )
    planner, executor = services(conn)
    executor.start()
    assert not conn.client.exists(conn.keys.moves_before_sessions)
    first = run(
        conn, planner, executor, "Move the green cube from the right zone to the red plane."
    )
    assert len(client.history(conn)) == 1
    old = executor.cell_session
    executor.new_cell_session()  # what the shell's /reset does after resetting its cell
    assert client.history(conn) == [] and session_moves(conn, session=old) == []
    assert first["cell_session"] == old != executor.cell_session
    executor.close()


def test_an_unreadable_stored_entry_is_skipped_with_a_warning(conn, services, caplog):
    from langrobot.bus.history import cell_session

    planner, executor = services(conn)
    executor.start()
    key = conn.keys.moves(cell_session(conn))
    conn.client.xadd(key, {"id": "x", "move": "{not json"})
    conn.client.xadd(
        key,
        {
            "id": "y",
            "move": '{"cube": "green-2", "color": "green", "from": "right", "to": "red plane"}',
        },
    )
    with caplog.at_level("WARNING", logger="langrobot.bus.history"):
        assert [h["job"] for h in client.history(conn)] == ["y"]
    assert "skipping move history entry" in caplog.text and key in caplog.text
    executor.close()
