"""What one bench run is: a suite task on one seed at one noise level.

A job travels through Redis as JSON (:meth:`BenchJob.to_json`), so it carries
everything a worker on another machine needs: the text, the scene (with the seed
applied), the noise level and the planner to use. Expectations stay with the
coordinator, which judges the records (:mod:`.judge`).
"""

from __future__ import annotations

import re
from dataclasses import asdict, dataclass
from typing import Any

from langrobot.errors import LangrobotError, choices
from langrobot.eval.suite import Suite
from langrobot.pipeline import PlannerKind
from langrobot.world.scene import SceneSpec, scene_from_dict


class BenchError(LangrobotError):
    """A bench run cannot start or finish (bad options, a suite id unfit for a file name,
    every worker gone)."""


_SEED_PART = re.compile(r"^\s*(\d+)\s*(?:-\s*(\d+)\s*)?$")
_ID = re.compile(r"^[A-Za-z0-9][A-Za-z0-9._ -]*$")
RESERVED_NAMES = ("summary", "report")
"""Record file stems a task id may not take (the bench's own files)."""


def parse_seeds(text: str) -> list[int]:
    """``"0-9"``, ``"3"``, ``"0,2,5-7"`` -> the seeds in order, without repeats."""
    seeds: list[int] = []
    for part in str(text).split(","):
        m = _SEED_PART.match(part)
        if not m:
            raise BenchError(
                f"--seeds {text!r}: {part.strip()!r} is not a seed; use N, A-B or a "
                "comma-separated list of them (e.g. 0-9 or 0,3,7)"
            )
        lo = int(m.group(1))
        hi = int(m.group(2)) if m.group(2) is not None else lo
        if hi < lo:
            raise BenchError(f"--seeds {text!r}: the range {lo}-{hi} is empty (write {hi}-{lo})")
        seeds += [s for s in range(lo, hi + 1) if s not in seeds]
    return seeds


def parse_noise(text: str) -> list[float]:
    """``"3"`` or ``"0,3,6"`` (millimetres, std dev of perceived x/y) -> the levels."""
    levels: list[float] = []
    for part in str(text).split(","):
        try:
            value = float(part)
        except ValueError:
            raise BenchError(
                f"--noise-mm {text!r}: {part.strip()!r} is not a number of millimetres; "
                "use MM or a comma-separated list (e.g. 3 or 0,3,6)"
            ) from None
        if not 0 <= value <= 100:
            raise BenchError(f"--noise-mm {text!r}: {value} mm is outside 0 to 100 mm")
        if value not in levels:
            levels.append(value)
    return levels


def mm_text(value: float) -> str:
    """``3.0`` -> ``"3"``, ``1.5`` -> ``"1.5"`` (file names and tables)."""
    return f"{value:g}"


def record_key(task_id: str, seed: int, noise_mm: float, *, seeds: int, levels: int) -> str:
    """The record's file stem: ``<id>`` with one seed, ``<id>-s<seed>`` with several;
    ``-n<mm>`` is added when the run has several noise levels."""
    key = task_id if seeds <= 1 else f"{task_id}-s{seed}"
    return key if levels <= 1 else f"{key}-n{mm_text(noise_mm)}"


@dataclass(frozen=True)
class BenchJob:
    """One run of one task: what a worker needs to plan and execute it."""

    run: str
    """The bench run it belongs to."""
    key: str
    """Unique within the run; the record is written to ``<key>.json``."""
    task_id: str
    text: str
    task_class: str | None
    scene: dict[str, Any]
    """The task's scene in its file form, with this job's seed."""
    seed: int
    noise_mm: float
    planner: PlannerKind
    history: tuple[dict[str, str], ...] = ()
    """The cell's move history before the instruction (the task's ``history``): given to
    the planner, so that "undo that" refers to it."""
    answers: tuple[int | str, ...] = ()
    """The task's ``answers``: the choices to take when the planner asks (docs/suites.md)."""

    def scene_spec(self) -> SceneSpec:
        return scene_from_dict(self.scene)

    def to_json(self) -> dict[str, Any]:
        data = asdict(self)
        data["planner"] = self.planner.value
        data["history"] = [dict(m) for m in self.history]
        data["answers"] = list(self.answers)
        return data

    @classmethod
    def from_json(cls, data: dict[str, Any]) -> BenchJob:
        try:
            return cls(
                run=str(data["run"]),
                key=str(data["key"]),
                task_id=str(data["task_id"]),
                text=str(data["text"]),
                task_class=data.get("task_class"),
                scene=dict(data["scene"]),
                seed=int(data["seed"]),
                noise_mm=float(data["noise_mm"]),
                planner=PlannerKind(data["planner"]),
                history=tuple(dict(m) for m in data.get("history") or ()),
                answers=tuple(
                    a if isinstance(a, int) else str(a) for a in data.get("answers") or ()
                ),
            )
        except (KeyError, TypeError, ValueError) as exc:
            raise BenchError(f"malformed bench job {data!r}: {exc}") from None


def check_ids(suite: Suite) -> None:
    """Task ids become file names: refuse ones that cannot."""
    for task in suite.tasks:
        if not _ID.match(task.id) or task.id.lower() in RESERVED_NAMES:
            raise BenchError(
                f"suite {suite.name!r}: task id {task.id!r} cannot name a record file; "
                "use letters, digits, '.', '_', '-' and spaces, starting with a letter or "
                f"digit, and not {choices(RESERVED_NAMES)}"
            )


def make_jobs(
    suite: Suite,
    run: str,
    *,
    seeds: list[int] | None,
    noise_levels: list[float],
    planner: PlannerKind,
) -> list[BenchJob]:
    """Every (task, seed, noise level) of the run: seed by seed, then noise level by
    noise level, the whole suite in each, so that a run stopped early has covered whole
    seeds. ``seeds=None`` keeps each task's own scene seed (one pass)."""
    check_ids(suite)
    levels = noise_levels or [0.0]
    n_seeds = len(seeds) if seeds else 1
    jobs = []
    for seed in seeds if seeds else [None]:
        for noise in levels:
            for task in suite.tasks:
                job_seed = task.scene.seed if seed is None else seed
                key = record_key(task.id, job_seed, noise, seeds=n_seeds, levels=len(levels))
                jobs.append(
                    BenchJob(
                        run=run,
                        key=key,
                        task_id=task.id,
                        text=task.text,
                        task_class=task.task_class,
                        scene=task.scene.with_seed(job_seed).to_dict(),
                        seed=job_seed,
                        noise_mm=noise,
                        planner=planner,
                        history=task.history,
                        answers=task.answers,
                    )
                )
    return jobs
