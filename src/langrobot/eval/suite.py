"""Task suites: load and validate the YAML files that ``langrobot bench`` runs.

A suite is a YAML list of tasks (docs/architecture.md "Suites and benchmark files")::

    - id: T32
      class: C1
      text: Sort all cubes by color. Complete the blue plane first, ...
      scene: {cubes: {center: [red, green]}}   # optional, default: the thesis scene
      note: why the expectation reads the text this way   # optional
      expect: {final: ..., moves: 6, order: [...]}        # docs/suites.md

Everything is checked on load, and every error names the suite and the task.
The suites shipped with langrobot (``thesis``, ``paraphrases``, ``refusals``)
can be loaded by name.
"""

from __future__ import annotations

import re
from collections import Counter
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml

from langrobot.errors import LangrobotError, choices
from langrobot.eval.expect import Expectation, SuiteError, parse_expectation, selectors_of
from langrobot.files import FileTooLargeError, read_limited
from langrobot.world.effects import pick
from langrobot.world.locations import Color, Location, Plate, Zone, parse_color, parse_location
from langrobot.world.scene import DEFAULT_SCENE, SceneSpec, scene_from_dict
from langrobot.world.state import WorldState

SUITES_DIR = Path(__file__).with_name("suites")
"""Where the shipped suites live."""
BUILTIN_SUITES = (
    "thesis",
    "paraphrases",
    "refusals",
    "generalisation_a",
    "generalisation_b",
    "generalisation_c",
    "corpus",
)
"""Names accepted by :func:`load_suite` instead of a path."""
TASK_KEYS = ("id", "text", "class", "scene", "note", "history", "held", "answers", "expect")
"""The keys a task may have."""
MAX_SUITE_FILE_BYTES = 4 << 20
"""A suite file larger than this (4 MiB) is refused after reading one byte more; the
largest shipped suite (``corpus``) has 78 KB."""
MAX_SUITE_TASKS = 2000
"""Tasks in one suite; the largest shipped suite has 357. A bench run of 2,000 tasks
takes hours on one worker, so a larger list is a mistake, or a job for several suites."""
MAX_ID_CHARS = 64
"""Characters of a task id (it names the bench's ``<id>.json`` file)."""
TASK_ID = re.compile(r"[A-Za-z0-9][A-Za-z0-9._ -]*")
TASK_ID_FORM = (
    f"a string of 1 to {MAX_ID_CHARS} letters, digits, '.', '_', '-' and spaces, starting "
    "with a letter or a digit (e.g. T05 or my-task.2)"
)
"""What a task id may be, as error messages say it."""


@dataclass(frozen=True)
class SuiteTask:
    """One task of a suite."""

    id: str
    """Unique within the suite; the bench writes ``<id>.json``."""
    text: str
    """The instruction, as a person would type it."""
    task_class: str | None
    """The task class (``C1`` ... ``C4`` in the thesis suite), YAML key ``class``."""
    scene: SceneSpec
    """The scene the task starts from (the thesis scene when the task names none)."""
    expect: Expectation | None
    """What the outcome must satisfy; None means the task is only run, not judged."""
    note: str | None = None
    """Why the expectation reads the text the way it does, where the text is ambiguous."""
    history: tuple[dict[str, str], ...] = ()
    """The cell's move history before the instruction (oldest first; ``{cube, color, from,
    to, job}`` per move), for instructions that refer to earlier ones ("undo that"); the
    scene is the cell as those moves left it. Give it to the planner as ``history``."""
    held: str | None = None
    """A cube the tool holds when the instruction comes (picked from its place in the
    scene, which must expose it); None: the tool is empty."""
    answers: tuple[int | str, ...] = ()
    """The answers to the questions the planner is expected to ask, in order: a choice's
    number (from 1) or its text (its label or wording). Empty: a question is not
    answered (the bench counts it ``asked`` when a choice would have been correct)."""

    def initial_state(self) -> WorldState:
        """The world state the task starts in (the held cube on the tool)."""
        state = WorldState.from_scene(self.scene)
        if self.held is not None:
            state.selected = self.held
            pick(state)
        return state

    def scene_map(self) -> dict[str, Any] | None:
        """What to give the planner as ``scene_map``: None (the planner's own scene) unless
        the tool holds a cube, which a scene file cannot say."""
        return None if self.held is None else self.initial_state().to_dict()


@dataclass(frozen=True)
class Suite:
    """A named, validated list of tasks."""

    name: str
    tasks: tuple[SuiteTask, ...]
    path: Path | None = None
    """The file it was read from, if any."""

    def task(self, task_id: str) -> SuiteTask:
        """The task with this id; raises :class:`SuiteError` listing the ids."""
        for t in self.tasks:
            if t.id == task_id:
                return t
        raise SuiteError(f"suite {self.name!r} has no task {task_id!r}; ids: {choices(self.ids())}")

    def ids(self) -> list[str]:
        return [t.id for t in self.tasks]

    def __len__(self) -> int:
        return len(self.tasks)


def _check_against_scene(expect: Expectation, scene: SceneSpec, where: str) -> None:
    """Expectations that cannot hold on the scene are typos: reject them on load."""
    have = Counter({c: n for c, n in scene.color_counts().items() if n})
    on_plates: Counter[Color] = Counter()
    on_zones: Counter[Color] = Counter()
    for loc, colors in expect.final.items():
        (on_plates if isinstance(loc, Plate) else on_zones).update(colors)
    if expect.surface is not None:
        surface = Counter(expect.surface)
        if on_zones - surface:
            raise SuiteError(f"{where}: the zones named in 'final' hold cubes 'surface' lacks")
        on_zones = surface
    named = on_plates + on_zones
    for color, n in named.items():
        if n > have[color]:
            raise SuiteError(
                f"{where}: 'final' places {n} {color.value} cube(s), the scene has {have[color]}"
            )
    every_plate = all(plate in expect.final for plate in Plate)
    every_zone = expect.surface is not None or all(zone in expect.final for zone in Zone)
    if every_plate and every_zone and named != have:
        raise SuiteError(
            f"{where}: 'final' covers every location but does not hold the scene's cubes "
            f"(it names {_counts(named)}; the scene has {_counts(have)})"
        )
    ids = {spec.id for spec in scene.cube_specs()}
    for sel in selectors_of(expect):
        if sel.cube is not None and sel.cube not in ids:
            raise SuiteError(
                f"{where}: selector {sel} names cube {sel.cube!r}; the scene has "
                f"{choices(sorted(ids))}"
            )


HISTORY_KEYS = ("cube", "color", "from", "to", "job")
"""The keys of one history move (``job`` optional)."""


def _history(value: Any, scene: SceneSpec, where: str) -> tuple[dict[str, str], ...]:
    """Validate a task's ``history``: real moves that end where the scene has the cubes."""
    if not isinstance(value, list):
        raise SuiteError(f"{where}: a list of moves {{cube, color, from, to, job}}, oldest first")
    specs = {spec.id: spec for spec in scene.cube_specs()}
    out: list[dict[str, str]] = []
    last: dict[str, Location] = {}
    for i, entry in enumerate(value):
        here = f"{where}[{i}]"
        if not isinstance(entry, Mapping):
            raise SuiteError(f"{here}: a move is a mapping with keys {choices(HISTORY_KEYS)}")
        unknown = sorted(set(map(str, entry)) - set(HISTORY_KEYS))
        missing = [k for k in HISTORY_KEYS[:4] if k not in entry]
        if unknown or missing:
            raise SuiteError(
                f"{here}: keys {choices(HISTORY_KEYS)} ('job' optional); "
                f"unknown {unknown}, missing {missing}"
            )
        cube = str(entry["cube"])
        if cube not in specs:
            raise SuiteError(
                f"{here}: the scene has no cube {cube!r}; cubes: {choices(sorted(specs))}"
            )
        try:
            color = parse_color(str(entry["color"]))
            src, dst = parse_location(str(entry["from"])), parse_location(str(entry["to"]))
        except LangrobotError as exc:
            raise SuiteError(f"{here}: {exc}") from None
        if color != specs[cube].color:
            raise SuiteError(f"{here}: {cube} is {specs[cube].color.value}, not {color.value}")
        if src == dst:
            raise SuiteError(f"{here}: a move ends somewhere other than where it started")
        if cube in last and last[cube] != src:
            raise SuiteError(
                f"{here}: {cube} was last moved to {last[cube].value}, not {src.value}"
            )
        last[cube] = dst
        move = {"cube": cube, "color": color.value, "from": src.value, "to": dst.value}
        if entry.get("job") is not None:
            move["job"] = str(entry["job"])
        out.append(move)
    for cube, loc in last.items():
        if specs[cube].location != loc:
            raise SuiteError(
                f"{where}: the history leaves {cube} at {loc.value}, but the scene has it at "
                f"{specs[cube].location.value} (the scene is the cell after the history)"
            )
    return tuple(out)


MAX_ANSWERS = 5
"""Answers one task may give (one per question it expects)."""


def _answers(value: Any, where: str) -> tuple[int | str, ...]:
    """Validate a task's ``answers``: a short list of choice numbers (from 1) or texts."""
    form = (
        f"a list of 1 to {MAX_ANSWERS} answers, each a choice's number (from 1) or its text "
        "(e.g. answers: [2] or answers: ['sort all cubes by color'])"
    )
    if not isinstance(value, list) or not 1 <= len(value) <= MAX_ANSWERS:
        raise SuiteError(f"{where}: {form}")
    out: list[int | str] = []
    for item in value:
        if isinstance(item, bool) or not isinstance(item, int | str):
            raise SuiteError(f"{where}: {item!r} is not a choice; {form}")
        if isinstance(item, int) and item < 1:
            raise SuiteError(f"{where}: choice numbers start at 1, got {item}; {form}")
        if isinstance(item, str) and not item.strip():
            raise SuiteError(f"{where}: an empty answer; {form}")
        out.append(item if isinstance(item, int) else " ".join(item.split()))
    return tuple(out)


def _counts(counter: Counter[Color]) -> str:
    return ", ".join(f"{n} {c.value}" for c, n in sorted(counter.items())) or "no cubes"


def check_task_id(value: Any, where: str) -> str:
    """A task id of the safe form (:data:`TASK_ID_FORM`); raises :class:`SuiteError`."""
    if value is None:
        raise SuiteError(f"{where}: every task needs an 'id', {TASK_ID_FORM}")
    if not isinstance(value, str):
        shown = repr(value) if not isinstance(value, int) or value.bit_length() < 64 else "a number"
        raise SuiteError(
            f"{where}: the id {shown[:40]} is a {type(value).__name__}; an id is {TASK_ID_FORM} "
            "(quote it in YAML: id: '7')"
        )
    if len(value) > MAX_ID_CHARS or not TASK_ID.fullmatch(value):
        raise SuiteError(
            f"{where}: the id {value[:40]!r}{'...' if len(value) > 40 else ''} "
            f"({len(value):,} characters) is not {TASK_ID_FORM}"
        )
    return value


def _task(data: Any, where: str) -> SuiteTask:
    if not isinstance(data, Mapping):
        raise SuiteError(f"{where}: a task is a mapping with keys {choices(TASK_KEYS)}")
    task_id = check_task_id(data.get("id"), where)
    where = f"{where} ({task_id})"
    unknown = sorted(set(map(str, data)) - set(TASK_KEYS))
    if unknown:
        raise SuiteError(f"{where}: unknown key(s) {unknown}; allowed: {choices(TASK_KEYS)}")
    text = data.get("text")
    if not isinstance(text, str) or not text.strip():
        raise SuiteError(f"{where}: 'text' must be a non-empty instruction")
    klass = data.get("class")
    note = data.get("note")
    for key, value in (("class", klass), ("note", note)):
        if value is not None and not isinstance(value, str):
            raise SuiteError(f"{where}: '{key}' must be a string, got {value!r}")
    scene = DEFAULT_SCENE
    if data.get("scene") is not None:
        try:
            scene = scene_from_dict(data["scene"])
        except LangrobotError as exc:
            raise SuiteError(f"{where}: scene: {exc}") from None
    expect = None
    if "expect" in data:
        expect = parse_expectation(data["expect"], f"{where} expect")
        _check_against_scene(expect, scene, f"{where} expect")
    history = _history(data["history"], scene, f"{where} history") if "history" in data else ()
    held = data.get("held")
    if held is not None:
        state = WorldState.from_scene(scene)
        pile = state.pile_of(str(held))
        if pile is None or pile.top != str(held):
            ids = sorted(c for c, _ in state.exposed())
            raise SuiteError(
                f"{where}: 'held' must name an exposed cube of the scene (the tool picked it "
                f"from there); exposed cubes: {choices(ids)}"
            )
        held = str(held)
    answers = _answers(data["answers"], f"{where} answers") if "answers" in data else ()
    return SuiteTask(
        str(task_id), " ".join(text.split()), klass, scene, expect, note, history, held, answers
    )


def suite_from_data(data: Any, name: str, path: Path | None = None) -> Suite:
    """Validate parsed YAML (a list of tasks) into a :class:`Suite`."""
    if not isinstance(data, list) or not data:
        raise SuiteError(f"suite {name!r}: a suite is a non-empty YAML list of tasks")
    if len(data) > MAX_SUITE_TASKS:
        raise SuiteError(
            f"suite {name!r} has {len(data):,} tasks; at most {MAX_SUITE_TASKS:,} are allowed "
            "(split it into several suites)"
        )
    tasks = tuple(_task(item, f"suite {name!r} task {i + 1}") for i, item in enumerate(data))
    seen: set[str] = set()
    for t in tasks:
        if t.id in seen:
            raise SuiteError(f"suite {name!r}: task id {t.id!r} is used twice")
        seen.add(t.id)
    return Suite(name, tasks, path)


def suite_path(name_or_path: str | Path) -> Path:
    """The file of a shipped suite name, or the given path."""
    if str(name_or_path) in BUILTIN_SUITES:
        return SUITES_DIR / f"{name_or_path}.yaml"
    return Path(name_or_path)


def load_suite(name_or_path: str | Path) -> Suite:
    """Read and validate a suite file (or a shipped suite by name)."""
    path = suite_path(name_or_path)
    shown = repr(str(path))
    try:
        raw = read_limited(path, MAX_SUITE_FILE_BYTES, f"suite {shown}")
    except OSError as exc:
        raise SuiteError(
            f"cannot read suite {shown}: {exc.strerror}; shipped suites: {choices(BUILTIN_SUITES)}"
        ) from None
    except FileTooLargeError as exc:
        raise SuiteError(str(exc)) from None
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise SuiteError(
            f"suite {shown} is not valid UTF-8 (byte 0x{raw[exc.start]:02x} at offset "
            f"{exc.start}); save it as UTF-8"
        ) from None
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as exc:
        raise SuiteError(f"suite {shown} is not valid YAML: {exc}") from None
    except RecursionError:
        raise SuiteError(
            f"suite {shown} nests too deeply to read; a suite is a list of tasks, each a "
            "mapping a few levels deep (docs/suites.md)"
        ) from None
    except ValueError as exc:  # Python's limit on the digits of an integer
        what = (
            "a number too long to read" if "digits" in str(exc) else "a value that cannot be read"
        )
        raise SuiteError(f"suite {shown} holds {what}; numbers in a suite are short") from None
    return suite_from_data(data, path.stem, path)
