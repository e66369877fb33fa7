"""Seeds, noise levels and the record names they give (an interface: outside tools read them)."""

from __future__ import annotations

import pytest

from langrobot.eval.bench.jobs import (
    BenchError,
    BenchJob,
    PlannerKind,
    make_jobs,
    parse_noise,
    parse_seeds,
)
from langrobot.eval.expect import SuiteError
from langrobot.eval.suite import suite_from_data

SUITE = suite_from_data(
    [
        {"id": "T1", "text": "Pick up green cube and place it on red plane"},
        {"id": "T2", "text": "sort all cubes", "scene": {"seed": 7, "cubes": {"left": ["red"]}}},
    ],
    "names",
)


def test_seed_lists():
    assert parse_seeds("0-9") == list(range(10))
    assert parse_seeds("3") == [3]
    assert parse_seeds("0,2, 5-7,2") == [0, 2, 5, 6, 7]
    for bad in ("", "a", "1-", "-3", "9-0"):
        with pytest.raises(BenchError, match="--seeds"):
            parse_seeds(bad)


def test_noise_levels():
    assert parse_noise("3") == [3.0]
    assert parse_noise("0,1.5,3") == [0.0, 1.5, 3.0]
    for bad in ("x", "-1", "500"):
        with pytest.raises(BenchError, match="--noise-mm"):
            parse_noise(bad)


def _keys(**kw) -> list[str]:
    return [j.key for j in make_jobs(SUITE, "r", planner=PlannerKind.RULES, **kw)]


def test_record_names():
    assert _keys(seeds=None, noise_levels=[0.0]) == ["T1", "T2"]
    assert _keys(seeds=[4], noise_levels=[3.0]) == ["T1", "T2"]
    # seed by seed, the whole suite each time: a run stopped early covers whole seeds
    assert _keys(seeds=[0, 1], noise_levels=[3.0]) == ["T1-s0", "T2-s0", "T1-s1", "T2-s1"]
    assert _keys(seeds=[0], noise_levels=[0.0, 1.5]) == ["T1-n0", "T2-n0", "T1-n1.5", "T2-n1.5"]


def test_seeds_apply_to_the_task_scene_and_travel_as_json():
    own, other = make_jobs(SUITE, "r", seeds=None, noise_levels=[0.0], planner=PlannerKind.RULES)
    assert (own.seed, other.seed) == (0, 7)
    (job,) = make_jobs(
        suite_from_data([{"id": "x", "text": "t", "scene": {"seed": 7, "cubes": {"left": ["red"]}}}], "s"),
        "r", seeds=[2], noise_levels=[0.0], planner=PlannerKind.RULES,
    )  # fmt: skip
    assert job.scene == {"seed": 2, "cubes": {"left": ["red"]}}
    assert BenchJob.from_json(job.to_json()) == job


def test_ids_that_cannot_name_a_file():
    for bad in ("../up", ".hidden", "a" * 65):  # refused by the suite loader
        with pytest.raises(SuiteError, match="is not a string of 1 to 64 letters"):
            suite_from_data([{"id": bad, "text": "sort all cubes"}], "bad")
    suite = suite_from_data([{"id": "summary", "text": "sort all cubes"}], "bad")
    with pytest.raises(BenchError, match="cannot name a record file"):
        make_jobs(suite, "r", seeds=None, noise_levels=[0.0], planner=PlannerKind.RULES)
