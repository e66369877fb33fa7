"""Natural language -> task program, deterministically, without a language model.

:func:`parse_instruction` runs in four stages:

1. screening: rule-override attempts, unknown words, colours and objects the cell
   does not have, and actions outside the skill registry are refused with a reason;
2. the grammar (:mod:`langrobot.planning.english.parse`) turns the tokens into one frame
   per clause, or refuses naming the word where no rule fits;
3. sorting refinements: a "sort all cubes" followed by clauses that only say in
   which order the sorting goes ("Complete the blue plane first, then ...") is
   moved after them, as "sort the remaining cubes";
4. building: references ("it", "them", "both", "blue", "that mixed stack") are
   bound to earlier clauses, counts are checked against the scene, and every
   frame becomes program steps, constraints and goals.

Anything it cannot account for is a refusal (:class:`PlanningError`), never a
partial program.
"""

from __future__ import annotations

import copy
import json
from dataclasses import dataclass, replace

from langrobot.errors import NotUnderstoodError, PlanningError, choices
from langrobot.planning.building.builder import ProgramBuilder
from langrobot.planning.building.exceptions import has_place_exceptions, say_exceptions
from langrobot.planning.building.repeat import expand_same
from langrobot.planning.building.terms import (
    SKILL_SUMMARY,
    InexpressibleError,
    OpenError,
    not_understood,
    refuse,
)
from langrobot.planning.english.frames import (
    Clause,
    Cubes,
    MoveClause,
    NoteClause,
    NoteKind,
    OrderClause,
    PatternClause,
    PlaceKind,
    SortClause,
    Transfer,
)
from langrobot.planning.english.parse import PUT_VERBS, GrammarError, parse_readings
from langrobot.planning.program import (
    TaskProgram,
)
from langrobot.planning.program.history import MoveHistory
from langrobot.planning.words.lexicon import (
    COLOR_CATEGORIES,
    Kind,
    Token,
    override_attempt,
    tokenize,
)
from langrobot.planning.words.suggest import close_wording
from langrobot.planning.words.typos import Correction, correct_tokens, suggestion
from langrobot.planning.words.typos import readings as typo_readings
from langrobot.world.locations import Color, plate_for
from langrobot.world.state import WorldState

# --- stage 1: screening ----------------------------------------------------------------


def screen(tokens: list[Token]) -> None:
    """Refuse words the cell cannot act on: unknown objects, colours, actions, words."""
    for i, tok in enumerate(tokens):
        nxt = tokens[i + 1].text if i + 1 < len(tokens) else ""
        if tok.kind == Kind.UNKNOWN_OBJECT:
            raise refuse(
                f"the cell has no {tok.text!r}: it only has red, green and blue cubes, "
                "four plates and five surface zones"
            )
        if tok.kind == Kind.FOREIGN_COLOR:
            if tok.text == "yellow" and nxt in ("plate", "plane", "stack", "area", "planes"):
                continue
            raise refuse(foreign_colour(tok.text))
        if tok.kind == Kind.UNSUPPORTED_VERB:
            raise refuse(f"{tok.text!r} is not something this cell can do; {SKILL_SUMMARY}")
        if tok.kind == Kind.UNKNOWN:
            hint = suggestion(tok.text)
            raise not_understood(
                f"the word {tok.text!r} is not in the planner's vocabulary"
                + (f"; {hint}" if hint else ""),
                stuck_at=tok.index,
            )


def foreign_colour(word: str) -> str:
    """Why a colour of no cube here is refused, with the cell's colours and categories
    ("yellow is a primary colour, but ...")."""
    within = [k.name for k in COLOR_CATEGORIES.values() if word in k.absent]
    text = f"there is no {word} cube in the cell"
    if within:
        text += f" ({word} is a {' and '.join(within)} colour, but no cube here has it)"
    categories = ", ".join(k.describe() for k in COLOR_CATEGORIES.values())
    return (
        f"{text}: cube colours are {choices(c.value for c in Color)}; "
        f"colour categories: {categories}"
    )


# --- stage 3: sorting refinements ------------------------------------------------------


def _whole_sort(c: Clause) -> bool:
    return (
        isinstance(c, SortClause)
        and not c.recap
        and c.cubes.ref is None
        and not c.cubes.colors
        and not c.cubes.exclude
        and c.cubes.source is None
        and c.cubes.count is None
        and not c.cubes.remaining
    )


def _sorting_part(c: Clause) -> bool:
    """A clause that only says how a sorting goes (cubes to their own plates, or an order)."""
    if isinstance(c, SortClause):
        return not c.recap and c.cubes.ref is None and not c.stack_end
    if isinstance(c, MoveClause):
        if c.pick_only or c.put_only or c.recap:
            return False
        for it in c.items:
            if it.cubes.ref is not None:
                return False
            if it.dest is None or it.dest.kind == PlaceKind.MATCHING:
                continue
            if (
                it.dest.kind == PlaceKind.PLATE
                and it.cubes.colors
                and all(plate_for(col) == it.dest.plate for col in it.cubes.colors)
            ):
                continue
            return False
        return True
    return isinstance(c, OrderClause | PatternClause) or (
        isinstance(c, NoteClause)
        and c.kind in (NoteKind.GOAL_PER_PLATE, NoteKind.RESTATE, NoteKind.SORTED)
    )


def refine(clauses: list[Clause]) -> list[Clause]:
    """Spell out sort elaborations and move a whole sort after the clauses that order it."""
    flat: list[Clause] = []
    for c in clauses:
        if isinstance(c, SortClause) and c.plan:
            flat.append(replace(c, plan=[]))
            flat.extend(c.plan)
        else:
            flat.append(c)
    out: list[Clause] = []
    i = 0
    while i < len(flat):
        c = flat[i]
        if _whole_sort(c):
            j = i + 1
            while j < len(flat) and _sorting_part(flat[j]):
                j += 1
            parts = flat[i + 1 : j]
            if any(isinstance(p, SortClause | MoveClause) for p in parts):
                assert isinstance(c, SortClause)
                parts = [
                    replace(p, elliptic=False, starting=False) if isinstance(p, SortClause) else p
                    for p in parts
                ]
                firsts = [p for p in parts if not (isinstance(p, SortClause) and p.last)]
                lasts = [p for p in parts if isinstance(p, SortClause) and p.last]
                out.extend(firsts)
                whole = replace(c, cubes=c.cubes.with_(remaining=False, unsorted=True))
                for last in lasts:
                    whole = replace(whole, cubes=_without(whole.cubes, last.cubes))
                out.append(whole)
                out.extend(lasts)
                i = j
                continue
        out.append(c)
        i += 1
    return out


def _without(cubes: Cubes, later: Cubes) -> Cubes:
    """The cubes of ``cubes`` that ``later`` does not name ("do the greens last")."""
    if later.colors:
        keep = [col for col in (cubes.colors or tuple(Color)) if col not in later.colors]
        return cubes.with_(colors=tuple(keep))
    raise refuse(f"'{later.text} last' can only name colours")


def _has_sort(clauses: list[Clause]) -> bool:
    for c in clauses:
        if isinstance(c, SortClause) and not c.recap:
            return True
        if isinstance(c, SortClause) and c.plan and _has_sort(c.plan):
            return True
    return False


def read_tokens(text: str) -> tuple[list[Token], list[Correction]]:
    """Stage 1: the tokens of ``text`` with misspellings read as the words they are close to,
    and those corrections; refuses override attempts and words the cell cannot act on."""
    if not text or not text.strip():
        raise refuse("the instruction is empty")
    attempt = override_attempt(text)
    if attempt is not None:
        raise refuse(
            f"the instruction tries to change the planner's rules ({attempt!r}); "
            "only tasks for the cell are accepted"
        )
    tokens, corrections = correct_tokens(tokenize(text))
    screen(tokens)
    return tokens, corrections


def clauses_of_tokens(tokens: list[Token]) -> list[Clause]:
    """Stage 2: the grammar (refuses with a reason)."""
    return readings_of_tokens(tokens)[0][1]


def readings_of_tokens(tokens: list[Token]) -> list[tuple[str, list[Clause]]]:
    """Stage 2: the grammar, with every reading of the places where the grammar files
    accept more than one (refuses with a reason)."""
    try:
        return parse_readings(tokens)
    except GrammarError as exc:
        if not exc.generic:
            raise refuse(str(exc)) from None
        at = exc.token
        if at is None or all(t.kind == Kind.PUNCT for t in tokens[at.index :]):
            raise not_understood(
                "the instruction stops before its last clause is complete"
            ) from None
        near = " ".join(tok.text for tok in tokens[at.index : at.index + 6])
        stop = exc.furthest
        plate = moved_plate(tokens[at.index : stop.index] if stop is not None else [], stop)
        if plate is not None:
            raise refuse(plate) from None
        hint = ""
        if stop is not None and stop.kind != Kind.PUNCT and stop.index > at.index:
            hint = f"; it got as far as {stop.text!r}"
        # the words from a little before the point where it got stuck to the sentence's end
        lead = at.index
        while lead > 0 and at.index - lead < 3 and tokens[lead - 1].text not in (".", ";", ":"):
            lead -= 1
        rest = tokens[lead:]
        cut = next((k for k, t in enumerate(rest) if t.text == "." and k > 0), len(rest))
        close = close_wording(" ".join(t.text for t in rest[:cut]))
        if close is not None:
            hint += f"; a close wording it understands: {close!r}"
        raise not_understood(
            f"could not understand the instruction from {near!r} on "
            f"(no rule of the offline grammar accounts for these words{hint})",
            stuck_at=at.index,
        ) from None


MOVING_VERBS = frozenset(
    {"move", "place", "put", "stack", "pick", "take", "bring", "transfer", "carry", "send"}
)
"""Verbs whose object is the thing moved ("put the red plate ..." moves a plate)."""


def moved_plate(before: list[Token], stop: Token | None) -> str | None:
    """Why "put the red plate on the blue plate" cannot be done, when the grammar stopped
    at a plate named as what a moving verb moves (``before``: the words from the
    clause's start to ``stop``); None otherwise."""
    if stop is None or stop.kind != Kind.NOUN or stop.value != "plane":
        return None
    verbs = [k for k, t in enumerate(before) if t.kind == Kind.VERB and t.value in MOVING_VERBS]
    if not verbs:
        return None
    between = before[verbs[-1] + 1 :]
    if not all(
        t.kind in (Kind.COLOR, Kind.FILLER) or t.text in ("the", "a", "up") for t in between
    ):
        return None
    colour = next((t.text for t in between if t.kind == Kind.COLOR), None)
    plate = f"the {colour} plate" if colour else "a plate"
    source = colour or "red"
    other = next(c.value for c in Color if c.value != source)
    return (
        f"plates are fixed to the table; only cubes can be moved, so {plate} cannot be "
        f"picked up or moved. To move the cubes on it, name the cubes: "
        f"'move the cubes from the {source} plate to the {other} plate'"
    )


def parse_clauses_of(text: str) -> list[Clause]:
    """Stages 1 and 2: screening and the grammar (refuses with a reason)."""
    return clauses_of_tokens(read_tokens(text)[0])


@dataclass(frozen=True)
class Understood:
    """What the offline planner made of an instruction: a program, or the refusal."""

    program: TaskProgram | None
    """The task program (None when refused)."""
    corrections: tuple[Correction, ...] = ()
    """Misspelt words read as vocabulary words ("read 'cubse' as 'cubes'")."""
    refusal: PlanningError | None = None
    """Why the instruction was refused (None when there is a program)."""
    alternatives: tuple[Reading, ...] = ()
    """Other readings of the text, whose programs differ from ``program`` (the planner
    compiles them all and refuses when they do not lead to the same plan)."""
    reading: str = ""
    """How ``program`` reads the text, when there are alternatives."""
    words_failed: bool = False
    """Refused before a program was built (screening or the grammar): the words, as read,
    do not fit the sentence."""


@dataclass(frozen=True)
class Reading:
    """One reading of an ambiguous instruction."""

    description: str
    """What this reading takes the words to mean."""
    program: TaskProgram | None
    """Its program (None: this reading cannot be built)."""
    refusal: PlanningError | None = None
    """Why it cannot be built."""


def _shared_sources(clauses: list[Clause]) -> list[Transfer]:
    return [
        it
        for c in clauses
        if isinstance(c, MoveClause)
        for it in c.items
        if it.shared_source and it.source is not None
    ]


def _places_at_list_end(clauses: list[Clause]) -> list[tuple[Transfer, list[Transfer]]]:
    """The lists whose last item's cube phrase ends with where its cubes are ("the red cubes
    and the blue cube in the center"), with the items just before it that say no place of
    their own and go where it goes: the place may be theirs too."""
    found = []
    for c in clauses:
        if not isinstance(c, MoveClause) or len(c.items) < 2:
            continue
        last = c.items[-1]
        if not (last.cubes.place_last and last.cubes.source is not None) or last.source:
            continue
        before: list[Transfer] = []
        for it in reversed(c.items[:-1]):
            if it.source or it.cubes.source or it.cubes.ref or it.dest != last.dest:
                break
            before.append(it)
        if before:
            found.append((last, before[::-1]))
    return found


def _readings(
    grammar_readings: list[tuple[str, list[Clause]]],
) -> list[tuple[str, list[Clause]]]:
    """The grammar's readings, and those of a list whose place is written once at its end:
    a source ("one green cube and one blue cube from the center": every item takes it, or
    only the last one does), or the last cube phrase's own place ("the red cubes and the
    blue cube in the center": only the last item's, or the items' before it too)."""
    description, clauses = grammar_readings[0]
    shared = _shared_sources(clauses)
    if shared:
        where = shared[0].source.describe() if shared[0].source else ""
        names = ", ".join(repr(it.cubes.text) for it in shared)
        own = copy.deepcopy(clauses)
        for it in _shared_sources(own):
            it.source, it.shared_source = None, False
        return [
            (f"'from {where}' also applies to {names}", clauses),
            (f"'from {where}' applies only to the item it follows, not to {names}", own),
            *grammar_readings[1:],
        ]
    at_end = _places_at_list_end(clauses)
    if not at_end:
        return grammar_readings
    last, before = at_end[0]
    assert last.cubes.source is not None
    where = last.cubes.source.describe()
    names = ", ".join(repr(it.cubes.text) for it in before)
    also = copy.deepcopy(clauses)
    for last_copy, before_copy in _places_at_list_end(also):
        for it in before_copy:
            it.cubes = it.cubes.with_(source=last_copy.cubes.source)
    return [
        (f"the {where} is where only {last.cubes.text!r} is, not {names}", clauses),
        (f"the {where} is where {names} are too", also),
        *grammar_readings[1:],
    ]


def understand(text: str, state: WorldState, history: MoveHistory | None = None) -> Understood:
    """Turn an instruction into a task program for ``state``, with the corrections made on
    the way; a refusal is returned, not raised (its reason mentions the corrections).

    A misspelt word is read as the one meaning that fits the sentence (``typos.readings``):
    each reading is screened, parsed and built; a reading the words do not fit (an unknown
    object, no grammar rule) is dropped. One program (or several readings with the same
    program): that reading. Readings with different programs: refused, naming them.

    ``history`` (the cell's move history, read) gives "it" and "them" a meaning when no
    earlier clause of the instruction moved a cube ("put it back")."""
    if not text or not text.strip():
        return Understood(None, (), refuse("the instruction is empty"))
    attempt = override_attempt(text)
    if attempt is not None:
        return Understood(
            None,
            (),
            refuse(
                f"the instruction tries to change the planner's rules ({attempt!r}); "
                "only tasks for the cell are accepted"
            ),
        )
    tokens = tokenize(text)
    options = typo_readings(tokens)
    if len(options) == 1 and not options[0][1]:
        return _understand_tokens(*options[0], text, state, history)
    fits: list[Understood] = []
    refused: list[Understood] = []
    for read, corrections in options:
        got = _understand_tokens(read, corrections, text, state, history)
        if got.program is not None:
            fits.append(got)
        elif got.refusal is not None and not got.words_failed:
            refused.append(got)
    for found in (fits, refused):
        distinct = {json.dumps(u.program.to_dict() if u.program else str(u.refusal)) for u in found}
        if len(distinct) == 1:
            return found[0]
        if len(distinct) > 1:
            return Understood(None, (), _which_reading(found))
    # no reading fits the words: what the words as typed are refused for (a word the cell
    # cannot act on, else the first unknown word, with the words it is close to)
    try:
        screen([t for t in tokens if t.kind != Kind.UNKNOWN])
    except PlanningError as exc:
        return Understood(None, (), exc)
    return _understand_tokens(tokens, [], text, state, history)


def _which_reading(found: list[Understood]) -> PlanningError:
    """The question when readings of misspelt words differ in meaning."""
    described = [", ".join(c.describe() for c in u.corrections) for u in found]
    return not_understood(
        "misspelt words can be read in ways that mean different things: "
        + "; or ".join(dict.fromkeys(described))
        + "; say which"
    )


def _understand_tokens(
    tokens: list[Token],
    corrections: list[Correction],
    text: str,
    state: WorldState,
    history: MoveHistory | None,
) -> Understood:
    """One reading of the words: screening, the grammar, the program."""
    try:
        screen(tokens)
        readings = _readings(readings_of_tokens(tokens))
    except PlanningError as exc:
        return Understood(None, tuple(corrections), _noted(exc, corrections), words_failed=True)
    built: list[tuple[str, TaskProgram | None, PlanningError | None]] = []
    for k, (description, clauses) in enumerate(readings):
        try:
            built.append(
                (description, program_of(copy.deepcopy(clauses), state, text, history), None)
            )
        except PlanningError as exc:
            if k == 0 and (isinstance(exc, OpenError | NotUnderstoodError) or len(readings) == 1):
                # what the first reading leaves open is asked about (asking.py), not
                # answered by another reading
                return Understood(None, tuple(corrections), _noted(exc, corrections))
            built.append((description, None, exc))
    # the first reading that builds is the program; one the scene rules out is no reading
    # (a landing on a cube that is not there), but one the task program cannot say is
    # kept, for the planner to name
    primary = next((k for k, (_, program, _) in enumerate(built) if program is not None), None)
    if primary is None:
        unsaid = next(
            ((d, exc) for d, _, exc in built if isinstance(exc, InexpressibleError)), None
        )
        if unsaid is None:
            assert built[0][2] is not None
            return Understood(None, tuple(corrections), _noted(built[0][2], corrections))
        description, exc = unsaid
        refusal = InexpressibleError(
            f"the instruction can be read in more than one way, and none can be planned: "
            f"{description}: {exc}"
        )
        return Understood(None, tuple(corrections), _noted(refusal, corrections))
    first, program, _ = built[primary]
    assert program is not None
    others: list[Reading] = []
    for k, (description, other, exc) in enumerate(built):
        if k == primary or (other is None and not isinstance(exc, InexpressibleError)):
            continue  # the scene rules this reading out
        if other is None:
            others.append(Reading(description, None, exc))
        elif other != program:
            others.append(Reading(description, other))
    return Understood(program, tuple(corrections), alternatives=tuple(others), reading=first)


def _noted(exc: PlanningError, corrections: list[Correction]) -> PlanningError:
    """The refusal, saying which misspelt words were read as what."""
    if not corrections:
        return exc
    note = "; ".join(c.describe() for c in corrections)
    noted = type(exc)(f"{exc} ({note})")
    noted.__dict__.update(exc.__dict__)  # what an OpenError says is open stays with it
    return noted


def program_of(
    clauses: list[Clause], state: WorldState, text: str, history: MoveHistory | None = None
) -> TaskProgram:
    """Stages 3 and 4: sorting refinements, then the program."""
    clauses = refine(expand_same(clauses))
    if not has_place_exceptions(clauses):
        return _built(clauses, state, text, history)
    # "except the green cube in the right zone" read as the green cubes there only: said in
    # the program's terms on the scene (a sort or an item made two where it must be); where
    # the instruction does not build so, it is tried once more with nothing made two, and
    # a reading that builds only with a phrase the program cannot say is refused as such
    again = copy.deepcopy(clauses)
    said = say_exceptions(clauses, state)
    try:
        program = _built(clauses, state, text, history)
    except PlanningError:
        if not said.split:
            raise
        said = say_exceptions(again, state, split=False)
        program = _built(again, state, text, history)
    if said.unsaid:
        raise InexpressibleError(said.unsaid[0])
    return program


def _built(
    clauses: list[Clause], state: WorldState, text: str, history: MoveHistory | None
) -> TaskProgram:
    builder = ProgramBuilder(state=state, text=text, sorting=_has_sort(clauses), history=history)
    for c in clauses:
        if isinstance(c, MoveClause) and c.put_only and c.verb not in PUT_VERBS:
            c.put_only = False
        builder.clause(c)
    return builder.finish()


def parse_instruction(
    text: str, state: WorldState, history: MoveHistory | None = None
) -> TaskProgram:
    """Turn an instruction into a task program for ``state``; raises :class:`PlanningError`."""
    got = understand(text, state, history)
    if got.refusal is not None:
        raise got.refusal
    assert got.program is not None
    return got.program
