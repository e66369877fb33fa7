"""Event lines as a person reads them in the dashboard's log."""

from __future__ import annotations

from langrobot.web.present import EventText


def test_step_lines_name_the_step_its_values_and_its_simulated_duration():
    text = EventText()
    started = {
        "type": "step_started",
        "step": 4,
        "behaviour": "PlaceCube",
        "params": {"target_loc": "blue plane"},
        "sim_time": 3.3,
    }
    ended = {
        "type": "step_ended",
        "step": 4,
        "behaviour": "PlaceCube",
        "status": "success",
        "sim_time": 6.5,
    }
    assert text("job-a", started) == "step 4 PlaceCube(blue plane) started"
    assert text("job-a", ended) == "step 4 PlaceCube(blue plane) succeeded in 3.2 s"
    # another job's step 4 has no start remembered: no made-up duration
    assert text("job-b", ended) == "step 4 PlaceCube succeeded"
    failed = {**ended, "status": "failure", "reason": "grasp", "message": "nothing held"}
    assert text("job-a", failed) == (
        "step 4 PlaceCube(blue plane) failed in 3.2 s: grasp: nothing held"
    )


def test_other_events_read_as_sentences_without_field_names():
    text = EventText()
    move = {
        "type": "move",
        "step": 4,
        "cube": "green-1",
        "color": "green",
        "from": "center",
        "to": "red plane",
    }
    assert text("j", move) == "step 4 moved green-1 (green): center -> red plane"
    assert text("j", {"type": "plan_ended", "status": "succeeded"}) == "the run succeeded"
    assert "=" not in text("j", {"type": "halted", "step": 13, "reason": "stopped"})
    assert len(text("j", {"type": "odd", "message": "x" * 1000})) == 300
