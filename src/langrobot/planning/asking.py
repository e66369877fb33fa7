"""Asking instead of refusing: the choices of a question, each planned and validated.

Where the offline planner knows what the words leave open (an :class:`OpenError` from the
builder: which of several cubes, where the cubes go) it offers the values the scene and
the cell allow, each written into the instruction as a wording and planned like any
instruction. A wording that does not plan and validate is not offered; choices with the
same predicted moves are offered once. No choice, no question: the refusal stands alone.
The readings of an ambiguous sentence (:func:`reading_choice`) are offered as programs.
An instruction that was not understood gets "did you mean?" (:func:`ask_did_you_mean`):
the closest understood wordings (``words.closest``), each planned and validated too.
See docs/asking.md.
"""

from __future__ import annotations

import heapq
import re
from collections.abc import Callable, Iterable, Iterator

from langrobot.planning.building.terms import OpenError, OpenSlot
from langrobot.planning.words.closest import closest, repairs
from langrobot.planning.words.lexicon import normalize
from langrobot.runtime import JSON, Choice, PlanResult, Question, QuestionKind, RefusalKind
from langrobot.world.locations import Plate, Zone
from langrobot.world.state import WorldState

Planner = Callable[[str], PlanResult]
"""Plans one wording on the same scene and history (without asking in turn)."""
StuckAt = Callable[[str], int | None]
"""Where the planner stops understanding a wording (the index of the word), or None."""

MAX_CHOICES = 9
"""At most this many choices are offered (the scene's zones and plates fit)."""


def place_words(location: str) -> str:
    """A location as the grammar reads it: "center" -> "the center zone", "red plane"
    -> "the red plane"."""
    if location in {z.value for z in Zone}:
        return f"the {location} zone"
    return f"the {location}"


def _at(location: str) -> str:
    """ "in the center zone", "on the red plane"."""
    zone = location in {z.value for z in Zone}
    return f"{'in' if zone else 'on'} {place_words(location)}"


def effect_of(validation: JSON | None) -> tuple[str, ...]:
    """The validator's predicted moves in words ("move green-1 from the center zone to
    the red plane")."""
    moves = (validation or {}).get("predicted_moves") or []
    return tuple(
        f"move {m['cube']} from {place_words(str(m['from']))} to {place_words(str(m['to']))}"
        for m in moves
    )


def _phrase_end(instruction: str, phrase: str) -> int | None:
    """Where the cube phrase ends in the instruction as typed; its last word (the noun)
    may be any word ("the green block" for the builder's "the green cube")."""
    words = phrase.split()
    if not words:
        return None
    pattern = r"\b" + r"\s+".join([*map(re.escape, words[:-1]), r"\w+"]) + r"\b"
    m = re.search(pattern, instruction, flags=re.IGNORECASE)
    return m.end() if m else None


def _locations(state: WorldState, error: OpenError) -> list[str]:
    """Where the cubes the phrase names are, in the scene's order, each once."""
    found: list[str] = []
    for cube_id, cube in state.cubes.items():
        if error.colors and cube.color not in error.colors:
            continue
        loc = state.location_of(cube_id)
        if loc is not None and loc.value not in found:
            found.append(loc.value)
    return found


def _candidates(
    instruction: str, error: OpenError, state: WorldState
) -> tuple[QuestionKind, str, list[tuple[str, str]]] | None:
    """The question's kind and text, and (label, wording) per value to offer."""
    if error.slot is OpenSlot.WHICH_CUBE:
        end = _phrase_end(instruction, error.phrase)
        if end is None:
            return None
        said = []
        for loc in _locations(state, error):
            where = place_words(loc)
            wording = f"{instruction[:end]} from {where}{instruction[end:]}"
            said.append((f"{{cube}}, {_at(loc)}", wording))
        text = f"which cube does {error.phrase!r} mean? the scene has several"
        return QuestionKind.WHICH_READING, text, said
    if error.slot is OpenSlot.DESTINATION:
        stem = instruction.rstrip().rstrip(".!")
        places = [p.value for p in Plate] + [z.value for z in Zone]
        said = [(f"to {place_words(p)}", f"{stem} to {place_words(p)}") for p in places]
        return QuestionKind.MISSING, f"where should {error.phrase!r} go?", said
    return None


def ask_open(
    instruction: str, error: OpenError, state: WorldState, plan: Planner
) -> Question | None:
    """The question for what ``error`` leaves open, or None (nothing to offer)."""
    got = _candidates(instruction, error, state)
    if got is None:
        return None
    kind, text, candidates = got
    choices = _planned((label, wording, plan(wording)) for label, wording in candidates)
    return Question(kind, text, tuple(choices)) if choices else None


MAX_SUGGESTIONS = 3
"""At most this many "did you mean?" choices are offered (and "none of these")."""
MAX_TRIED = 12
"""At most this many wordings are planned to find them (each costs a plan)."""
MAX_REPAIRED = 3
"""At most this many tried wordings that are still not understood get a second try."""
REPAIRS_EACH = 2
"""How many mended wordings each second try adds (within :data:`MAX_TRIED`)."""


def _tries(
    instruction: str, plan: Planner, stuck_at: int | None, where_stuck: StuckAt | None
) -> Iterator[tuple[str, str, PlanResult]]:
    """The close wordings, planned one by one, the most alike to ``instruction`` first,
    at most :data:`MAX_TRIED` of them. A wording the planner still does not understand
    (one of the first :data:`MAX_REPAIRED`, when ``where_stuck`` says where it stops) is
    mended again at that word (``words.closest.repairs``); those wordings join the ones
    to try, by how alike they are."""
    heap = [
        (-c.alike, n, c.wording) for n, c in enumerate(closest(instruction, MAX_TRIED, stuck_at))
    ]
    heapq.heapify(heap)
    added = len(heap)
    seen = {normalize(instruction)}
    planned = repaired = 0
    while heap and planned < MAX_TRIED:
        _, _, wording = heapq.heappop(heap)
        if normalize(wording) in seen:
            continue
        seen.add(normalize(wording))
        result = plan(wording)
        planned += 1
        yield wording, wording, result
        if (
            where_stuck is not None
            and repaired < MAX_REPAIRED
            and result.refusal_kind is RefusalKind.NOT_UNDERSTOOD
        ):
            at = where_stuck(wording)
            if at is not None:
                repaired += 1
                for c in repairs(instruction, wording, at, REPAIRS_EACH):
                    heapq.heappush(heap, (-c.alike, added, c.wording))
                    added += 1


def ask_did_you_mean(
    instruction: str,
    plan: Planner,
    stuck_at: int | None = None,
    where_stuck: StuckAt | None = None,
) -> Question | None:
    """The understood wordings closest to ``instruction`` (which was not understood) that
    plan and validate on the scene, as a question; None when none does. ``stuck_at``: the
    index of the word where the planner stopped understanding, when it knows one;
    ``where_stuck`` says it for a wording tried (a second try mends that word)."""
    tries = _tries(instruction, plan, stuck_at, where_stuck)
    choices = _planned(tries, MAX_SUGGESTIONS)
    if not choices:
        return None
    text = "the instruction was not understood; did you mean one of these?"
    return Question(QuestionKind.DID_YOU_MEAN, text, tuple(choices))


def _planned(
    results: Iterable[tuple[str, str, PlanResult]], limit: int = MAX_CHOICES
) -> list[Choice]:
    choices: list[Choice] = []
    seen: set[tuple[str, ...]] = set()
    for label, wording, result in results:
        validation = result.validation or {}
        if result.refused or not validation.get("ok"):
            continue  # a value that does not plan and validate is not offered
        effect = effect_of(validation)
        if not effect or effect in seen:
            continue  # a choice that moves nothing, or moves what another one moves
        seen.add(effect)
        first = validation["predicted_moves"][0]["cube"]  # the cube a "which cube" choice takes
        label = label.replace("{cube}", str(first))
        choices.append(Choice(label=label, effect=effect, instruction=wording))
        if len(choices) == limit:
            break
    return choices


def reading_choice(description: str, program: JSON, validation: JSON) -> Choice | None:
    """A reading of the words as a choice, when its plan validated (None otherwise)."""
    if not validation.get("ok"):
        return None
    return Choice(label=description, effect=effect_of(validation), program=program)
