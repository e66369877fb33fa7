"""The suite loader: shipped suites load, and malformed suites fail naming the task."""

from __future__ import annotations

import pytest
import yaml

from langrobot.eval.expect import SuiteError
from langrobot.eval.suite import BUILTIN_SUITES, load_suite, suite_from_data
from langrobot.world.scene import DEFAULT_SCENE


def test_thesis_suite_has_the_88_tasks_in_four_classes():
    suite = load_suite("thesis")
    assert len(suite) == 88
    assert sorted(suite.ids()) == [f"T{i:02d}" for i in range(1, 89)]
    for klass in ("C1", "C2", "C3", "C4"):
        assert sum(t.task_class == klass for t in suite.tasks) == 22
    assert all(t.scene == DEFAULT_SCENE and t.expect is not None for t in suite.tasks)


def test_paraphrase_suite_uses_other_scenes():
    suite = load_suite("paraphrases")
    assert len(suite) >= 40
    assert all(t.expect is not None and not t.expect.refused for t in suite.tasks)
    scenes = {tuple(sorted((k.value, v) for k, v in t.scene.cubes.items())) for t in suite.tasks}
    assert len(scenes) >= 4
    assert sum(t.scene != DEFAULT_SCENE for t in suite.tasks) >= 30
    thesis_texts = {t.text for t in load_suite("thesis").tasks}
    assert not thesis_texts & {t.text for t in suite.tasks}


def test_refusal_suite_expects_refusals_with_reasons():
    suite = load_suite("refusals")
    assert len(suite) >= 30
    assert all(t.expect is not None and t.expect.refused for t in suite.tasks)
    assert all(t.expect.reason_contains for t in suite.tasks)


@pytest.mark.parametrize("name", BUILTIN_SUITES)
def test_shipped_suite_loads_from_its_path(name, tmp_path):
    a = load_suite(name)
    copy = tmp_path / f"{name}.yaml"
    copy.write_text(a.path.read_text())
    assert load_suite(copy).ids() == a.ids()


def load(yaml_text: str):
    return suite_from_data(yaml.safe_load(yaml_text), "demo")


@pytest.mark.parametrize(
    ("text", "words"),
    [
        ("{a: 1}", ["suite 'demo'", "non-empty YAML list"]),
        ("- {text: hi}", ["task 1", "needs an 'id'"]),
        ("- {id: A, text: hi, colour: x}", ["task 1 (A)", "'colour'", "'class'"]),
        ("- {id: A}", ["(A)", "'text'"]),
        ("- {id: A, text: hi}\n- {id: A, text: ho}", ["'A' is used twice"]),
        ("- {id: A, text: hi, scene: {cubes: {kitchen: [red]}}}", ["(A)", "scene", "'kitchen'"]),
        (
            "- {id: A, text: hi, expect: {final: {red plane: [red, red, red]}}}",
            ["(A)", "3 red", "has 2"],
        ),
        (
            "- {id: A, text: hi, expect: {order: [{first: [{to: attic}]}]}}",
            ["(A) expect.order[0].first[0].to", "'attic'"],
        ),
        (
            "- {id: A, text: hi, expect: {order: [{first: [{cube: red-3}]}]}}",
            ["(A)", "'red-3'", "'red-2'"],
        ),
        (
            "- id: A\n  text: hi\n  expect:\n    final: {red plane: [red], green plane: [], blue plane: [],"
            " storage area: [], surface: [red]}",
            ["(A)", "covers every location", "names 2 red; the scene has 2 blue"],
        ),
        ("- {id: A, text: hi, class: 3}", ["(A)", "'class' must be a string"]),
        # the held cube comes off an exposed place of the scene
        (
            "- {id: A, text: hi, held: red-9}",
            ["(A)", "'held' must name an exposed cube", "'red-1'"],
        ),
        (
            "- {id: A, text: hi, held: red-1, scene: {cubes: {red plane: [red, blue]}}}",
            ["(A)", "'held' must name an exposed cube", "'blue-1'"],
        ),
        # the move history before the instruction must describe the scene
        ("- {id: A, text: hi, history: {cube: red-1}}", ["(A) history", "a list of moves"]),
        (
            "- {id: A, text: hi, history: [{cube: red-9, color: red, from: left, to: center}]}",
            ["(A) history[0]", "no cube 'red-9'"],
        ),
        (
            "- {id: A, text: hi, history: [{cube: red-1, color: blue, from: left, to: center}]}",
            ["(A) history[0]", "red-1 is red, not blue"],
        ),
        (
            "- {id: A, text: hi, history: [{cube: red-1, color: red, from: left, to: right}]}",
            ["(A) history", "leaves red-1 at right", "has it at center"],
        ),
        (
            "- {id: A, text: hi, history: [{cube: red-1, color: red, from: left, to: center,"
            " when: now}]}",
            ["(A) history[0]", "unknown ['when']"],
        ),
    ],
)
def test_malformed_suites_fail_naming_the_task(text, words):
    with pytest.raises(SuiteError) as info:
        load(text)
    for w in words:
        assert w in str(info.value)


def test_missing_file_lists_the_shipped_suites(tmp_path):
    with pytest.raises(SuiteError) as info:
        load_suite(tmp_path / "nope.yaml")
    assert "thesis" in str(info.value)


def test_a_task_without_expect_is_only_run():
    suite = load("- {id: A, text: Sort the cubes, scene: {cubes: {left: [blue]}}}")
    task = suite.task("A")
    assert task.expect is None and task.initial_state().final()["left"] == ["blue"]
    with pytest.raises(SuiteError, match="ids: 'A'"):
        suite.task("B")


def test_a_history_is_kept_oldest_first_with_its_jobs():
    suite = load(
        "- id: A\n  text: Undo that.\n  scene: {cubes: {storage area: [red], center: [red]}}\n"
        "  history:\n"
        "    - {cube: red-1, color: red, from: center, to: left, job: a}\n"
        "    - {cube: red-1, color: red, from: left, to: storage area, job: b}\n"
    )
    assert suite.task("A").history == (
        {"cube": "red-1", "color": "red", "from": "center", "to": "left", "job": "a"},
        {"cube": "red-1", "color": "red", "from": "left", "to": "storage area", "job": "b"},
    )
    assert load("- {id: B, text: hi}").task("B").history == ()


def test_a_held_cube_starts_on_the_tool_and_reaches_the_planner_in_the_scene_map():
    suite = load("- {id: A, text: Put it down., held: green-2}")
    task = suite.task("A")
    state = task.initial_state()
    assert state.held == "green-2" and state.held_from.value == "right"
    assert state.location_of("green-2") is None
    assert task.scene_map()["held"] == "green-2"
    assert load("- {id: B, text: hi}").task("B").scene_map() is None


# --- hostile suites (issue 19 D3): refused on load, before anything runs ------------------


@pytest.mark.parametrize(
    ("raw", "words"),
    [
        (b"[" * 100_000 + b"]" * 100_000, ["nests too deeply"]),
        (b"- {id: A, text: sort the cubes \xff}\n", ["not valid UTF-8 (byte 0xff at offset 31)"]),
        (b"- {id: " + b"7" * 5000 + b", text: hi}\n", ["a number too long to read"]),
        (
            b"- {id: " + b"a" * 300 + b", text: hi}\n",
            ["(300 characters) is not a string of 1 to 64 letters, digits", "T05"],
        ),
        (b"- {id: true, text: hi}\n", ["the id True is a bool", "quote it"]),
        (b"- {id: 7, text: hi}\n", ["the id 7 is a int", "id: '7'"]),
        (b"- {id: ../up, text: hi}\n", ["'../up'", "starting with a letter or a digit"]),
        (b"- {id: 'a/b', text: hi}\n", ["'a/b'", "letters, digits, '.', '_', '-' and spaces"]),
    ],
)
def test_hostile_suite_files_are_refused_with_the_problem_named(tmp_path, raw, words):
    path = tmp_path / "hostile.yaml"
    path.write_bytes(raw)
    with pytest.raises(SuiteError) as info:
        load_suite(path)
    for w in words:
        assert w in str(info.value)


def test_a_suite_has_at_most_2000_tasks():
    from langrobot.eval.suite import MAX_SUITE_TASKS

    tasks = [{"id": f"t{i}", "text": "sort all cubes"} for i in range(MAX_SUITE_TASKS)]
    assert len(suite_from_data(tasks, "big")) == MAX_SUITE_TASKS == 2000
    tasks.append({"id": "one-more", "text": "sort all cubes"})
    with pytest.raises(SuiteError, match="has 2,001 tasks; at most 2,000 are allowed"):
        suite_from_data(tasks, "big")


def test_a_suite_file_has_at_most_4_mib(tmp_path):
    """(``bench --suite /dev/zero``, read at most one byte over, is tests/cli's.)"""
    from langrobot.eval.suite import MAX_SUITE_FILE_BYTES

    path = tmp_path / "big.yaml"
    path.write_bytes(b"- {id: A, text: hi}\n" + b" " * MAX_SUITE_FILE_BYTES)
    with pytest.raises(SuiteError, match="larger than 4,194,304 bytes; at most 4,194,304"):
        load_suite(path)
