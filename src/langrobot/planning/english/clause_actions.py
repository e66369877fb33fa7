"""The actions of ``planning/english/clauses.grammar``: captured values -> frames.

Each function is named in the grammar after ``->``; it gets the :class:`Match` and the
alternative's arguments in the order written, and returns a frame (or a value for the
rule that called it), or None to reject the match; none moves the parser. Where words
are given back (a last item that is not one, trail parts that do not fit the clause), the
action rejects and the grammar's yielding repetition (``x*~``) tries again with one
repetition fewer. :data:`PHRASES` are the few tests that the file calls as ``$name``
(what a word class cannot say: a verb's form, the word before it).
"""

from __future__ import annotations

import copy
from dataclasses import dataclass
from typing import Any

from langrobot.planning.english.frames import (
    BuildClause,
    Clause,
    Cubes,
    ExceptedAt,
    MoveClause,
    OrderWord,
    Place,
    PlaceKind,
    Ref,
    RefKind,
    SortClause,
    Transfer,
)
from langrobot.planning.english.modifier_actions import attach_fronted
from langrobot.planning.english.note_actions import listed
from langrobot.planning.english.phrases import (
    PICK_VERBS,
    PUT_VERBS,
    UNSTACK_VERBS,
    GrammarError,
    PhraseParser,
    apply_order,
)
from langrobot.planning.peg.engine import Match, by_name
from langrobot.planning.words.lexicon import Kind
from langrobot.world.locations import Color

__all__ = ["ACTIONS", "PHRASES", "onto_one_plate", "take_trail"]


# --- tests of a token's form (phrases) --------------------------------------------------


GERUND_OK = (",", "while", "by", "after", "once", "when", "before", "with", "still", "mind")
"""The words after which a clause may open with a verb's -ing form."""


def verb_form_fits(p: PhraseParser) -> bool | None:
    """A clause opens with the verb's base form ("sort", "move"); an -ing form only after
    a comma or a word that asks for one ("while taking", "by moving", ", starting with");
    "sorted", "moves", "made" never open a clause. Anything but a verb fits."""
    tok = p.peek()
    if tok is None or tok.kind != Kind.VERB or tok.verb is None or tok.text == tok.verb:
        return True
    before = p.t[p.i - 1].text if p.i > 0 else ""
    return True if tok.text.endswith("ing") and before in GERUND_OK else None


def gerund(p: PhraseParser) -> bool | None:
    """A verb in its -ing form comes next ("(after) sorting", "(after) staging")."""
    tok = p.peek()
    if tok is None or tok.verb is None or not tok.text.endswith("ing"):
        return None
    return True


# --- instruction -------------------------------------------------------------------------


def instruction(
    m: Match, announced: int | None, first: list[Clause] | None, rest: list[list[Clause]]
) -> list[Clause]:
    """The clauses of the instruction, in the order written; as many clause parts as
    announced ("two steps: ..."), if the instruction announces them."""
    parts = [first, *rest] if first is not None else rest
    if announced is not None and announced != len(parts):
        raise GrammarError(
            f"the instruction announces {announced} step(s) but gives {len(parts)}", m.parser.t[0]
        )
    return [c for clauses in parts for c in clauses]


def no_separator(m: Match) -> None:
    """A clause follows the previous one without a separator or an order word: refused."""
    raise GrammarError("a new clause starts without a separator", m.parser.peek(), True)


def no_rule_fits(m: Match) -> None:
    """No clause rule accounts for the words here: refused, naming where the clause got
    stuck and the furthest word any rule reached."""
    p = m.parser
    furthest = p.t[p.stuck] if p.stuck < len(p.t) else None
    raise GrammarError("no rule of the grammar fits", p.peek(), True, furthest)


# --- clause ------------------------------------------------------------------------------


def except_in(
    core: list[Clause], unless: tuple[tuple[Color, ...], Place | None] | ExceptedAt
) -> bool:
    """A fronted exception applied to the one clause after it: a sort, or a move of one
    selection of every cube ("everything", "all cubes"); False when there is no such
    clause (or the selection names colours, a place or a count of its own). "Except for
    the green cube in the right zone": said on the scene by the builder."""
    if len(core) != 1:
        return False
    clause = core[0]
    if isinstance(clause, SortClause):
        cubes = clause.cubes
    elif isinstance(clause, MoveClause) and len(clause.items) == 1:
        item = clause.items[0]
        if item.source is not None:
            return False
        cubes = item.cubes
    else:
        return False
    if cubes.ref or cubes.count is not None or cubes.colors or cubes.exclude or cubes.source:
        return False
    if isinstance(unless, ExceptedAt):
        cubes = cubes.with_(exclude=unless.colors, exclude_at=unless)
    else:
        excluded, elsewhere = unless
        cubes = cubes.with_(exclude=excluded, source=elsewhere)
    if isinstance(clause, SortClause):
        clause.cubes = cubes
    else:
        clause.items[0].cubes = cubes
    return True


def clause_leads(m: Match, early: list[Any], late: list[Any] | None) -> list[Any]:
    """The opening words of a clause, in the order written."""
    return [*early, *(late or [])]


def clause(
    m: Match,
    leads: list[Any],
    fronted: tuple[str, Place] | None,
    unless: tuple[tuple[Color, ...], Place | None] | None,
    core: list[Clause],
) -> list[Clause] | None:
    """The clause rule's clauses after the recaps of the opening words. A fronted
    exception limits the one clause after it; a fronted place goes to the one move
    clause's items that lack one; "from the bottom up" orders one stack, or cubes onto
    one plate, bottom first; "immediately" marks the moves; a fronted modifier ("starting
    with the blue ones, ...") follows the one clause it constrains, as if written after it."""
    out = [c for lead in leads if isinstance(lead, list) for c in lead]
    if unless is not None and not except_in(core, unless):
        return None
    if fronted is not None:
        role, where = fronted
        movers = [c for c in core if isinstance(c, MoveClause)]
        if len(movers) != 1:
            return None
        for it in movers[0].items:
            if role == "dst" and it.dest is None:
                it.dest = where
            elif role == "src" and it.source is None:
                it.source = where
    if "bottom_up" in leads:
        # the order written is bottom -> top: one stack, or cubes onto one plate
        if len(core) != 1:
            return None
        if isinstance(core[0], MoveClause) and onto_one_plate(core[0]):
            core[0].order = core[0].order or OrderWord.IN_THAT_ORDER
        elif not isinstance(core[0], BuildClause) or len(core[0].stacks) != 1:
            return None
    for lead in leads:
        if isinstance(lead, OrderLead) and not _attach_order(lead.order, core):
            return None
    if "immediately" in leads:
        for c in core:
            if isinstance(c, MoveClause):
                c.immediately = True
    after = attach_fronted(leads, core)
    if after is None:
        return None
    return out + core + after


@dataclass(frozen=True)
class OrderLead:
    """Order words written before the clause they order ("in any order, ...")."""

    order: tuple[Any, ...]
    """The ``order_words`` rule's value."""


def order_lead(m: Match, order: tuple[Any, ...]) -> OrderLead:
    """ "in any order,", "in reverse order,": an order modifier before its clause."""
    return OrderLead(order)


def _attach_order(order: tuple[Any, ...], core: list[Clause]) -> bool:
    """A fronted order modifier applied to the one clause it can order: a move clause
    (as its trail would), or a sort when the order is left open ("in any order, sort ...",
    which says nothing a sort does not). False when it attaches to none: then the clause
    does not fit and the instruction is refused, not read without it."""
    if len(core) != 1:
        return False
    target = core[0]
    if isinstance(target, MoveClause):
        apply_order(target, order)
        return True
    return isinstance(target, SortClause) and order[0] == "any"


def clause_list(m: Match, got: Clause | list[Clause]) -> list[Clause]:
    """What a clause rule returned, as a list of clauses."""
    return got if isinstance(got, list) else [got]


def fronted(m: Match, role: str, where: Place) -> tuple[str, Place]:
    """A place written before the verb, as a source (``src``) or destination (``dst``)."""
    return role, where


def recap_sort(m: Match) -> list[Clause]:
    """ "after sorting, ...": the sort already asked for, recalled."""
    return [SortClause(Cubes("all cubes"), recap=True)]


def recap_core(m: Match, core: list[Clause]) -> list[Clause] | None:
    """ "after staging all three, ...": a clause already asked for, recalled. Only a
    recap of cubes already named can be skipped."""
    for c in core:
        if isinstance(c, MoveClause) and any(it.cubes.ref is None for it in c.items):
            return None
        if isinstance(c, SortClause | MoveClause):
            c.recap = True
    return core


# --- undo frame --------------------------------------------------------------------------


def undo(m: Match, kind: str) -> MoveClause:
    """Cubes of the move history back where they came from, the last moved first:
    ``it`` the cube of the latest move, ``them`` every cube of the latest instruction."""
    cubes = Cubes(m.text, ref=Ref(RefKind(kind), past=True))
    return MoveClause(
        "return", [Transfer(cubes, dest=Place(PlaceKind.ORIGIN))], order=OrderWord.REVERSE
    )


# --- move frame --------------------------------------------------------------------------


def onto_one_plate(clause: MoveClause) -> bool:
    """True when every item of ``clause`` goes onto the same plate."""
    dests = {it.dest for it in clause.items}
    dest = next(iter(dests))
    return len(dests) == 1 and dest is not None and dest.kind == PlaceKind.PLATE


def constant(m: Match, word: str) -> str:
    """A word the rule stands for ("pick up and place" -> move, "after that" -> then)."""
    return word


def place_first(m: Match, lead: Transfer, item: Transfer) -> Transfer:
    """The item with the places written before it, where it has none of its own."""
    item.dest = item.dest or lead.dest
    item.source = item.source or lead.source
    return item


def next_item(m: Match, join: list[str], item: Transfer) -> tuple[bool, bool, Transfer]:
    """Another item: whether "and" or "then" joined it to the one before, and whether
    "then" did."""
    then = "then" in join
    return "and" in join or then, then, item


def each_dest(m: Match, shared: Transfer) -> Place | None:
    """ "(and) each to the red plate": the destination of the items without one."""
    return shared.dest


def move_items(
    m: Match,
    verb: str,
    first: Transfer,
    more: list[tuple[bool, bool, Transfer]],
    each: Place | None,
) -> MoveClause | None:
    """The move clause of these items. A source or destination written once at the end
    goes to the items before it without one. After items that all say where they go, a
    last item without a destination (", blue first", ", the one from the right first")
    is not an item: the match is rejected, and the grammar's yielding repetition
    (``move_next(verb)*~``) gives its words back for the trail or the next clause; but
    joined by "and" or "then" ("... and then the one from the right") it goes where the
    item before it goes."""
    clause = MoveClause(verb, [])
    # copies: the items are filled in below, and a yielding repetition that gives the last
    # item back calls this again with the same items (a source taken from the item given
    # back must not stay on the first one)
    items, conjoined = [copy.deepcopy(first)], [False]
    for joined, then, item in more:
        if then:
            clause.order = OrderWord.IN_THAT_ORDER
        items.append(copy.deepcopy(item))
        conjoined.append(joined)
    _share_head_forward(items)
    if _orders_the_items_before(items):
        return None
    if each is not None:
        for it in items:
            if it.dest is None:
                it.dest = each
    PhraseParser.distribute(items)
    if len(items) > 1 and items[-1].dest is None and all(it.dest for it in items[:-1]):
        last = items[-1]
        bare = last.cubes.ref is not None and last.cubes.ref.kind == RefKind.COLOR
        if not (last.rank is None and conjoined[-1] and not bare):
            return None
        last.dest = items[-2].dest
    clause.items = items
    return clause


def _every_cube_of(cubes: Cubes) -> bool:
    """A selection of every cube of its colours ("the red cubes", "the blues", "all the
    cubes"), no more said about them."""
    return (
        cubes.ref is None
        and cubes.count is None
        and cubes.source is None
        and not (cubes.top or cubes.per_color or cubes.remaining or cubes.anaphoric)
        and not cubes.unsorted
        and not cubes.split
    )


def _bare_color(cubes: Cubes) -> Color | None:
    """The colour of a bare colour used as a noun ("the blue", "blue"; not "the blues")."""
    ref = cubes.ref
    if ref is None or ref.kind != RefKind.COLOR or cubes.text.endswith("s"):
        return None
    return ref.color


def _share_head_forward(items: list[Transfer]) -> None:
    """ "the red cubes, then the blue (to the blue plate)": a bare colour of a new colour,
    written with "the", after an item that names every cube of its colours shares that
    item's plural noun, so it is every cube of its colour too (read alone, "the blue" is one
    blue cube). Without "the" ("the red cubes on P, then blue on top") it stays one cube, the
    reading of a colour used as a noun ("return blue to blue plane")."""
    for before, it in zip(items, items[1:], strict=False):
        color = _bare_color(it.cubes)
        if color is None or not it.cubes.definite or it.source is not None:
            continue
        if not before.cubes.colors:
            continue
        if _every_cube_of(before.cubes) and color not in before.cubes.colors:
            it.cubes = Cubes(it.cubes.text, colors=(color,), definite=True)


def _orders_the_items_before(items: list[Transfer]) -> bool:
    """ "(put all the cubes in storage), the blue ones on top": a last item "on top" whose
    cubes the items before it move already orders them (frames.grammar, ``at_stack_end``);
    it is not one more item."""
    if len(items) < 2:
        return False
    last = items[-1]
    if last.dest is None or last.dest.kind != PlaceKind.LAST or last.source is not None:
        return False
    ref = last.cubes.ref
    bare = ref is not None and ref.kind == RefKind.COLOR and ref.color is not None
    named: tuple[Color, ...] = (ref.color,) if bare and ref is not None and ref.color else ()
    colors = last.cubes.colors or named
    if not colors or (ref is not None and not named):
        return False
    moved: set[Color] = set()
    for it in items[:-1]:
        if _every_cube_of(it.cubes):
            moved.update(it.cubes.colors or (c for c in Color if c not in it.cubes.exclude))
    return all(c in moved for c in colors)


TrailPart = tuple[str, Any]
"""A part of a move clause's trail: its kind and its value."""


def trail_part(m: Match, kind: str, got: Any) -> TrailPart:
    """A part of a move clause's trail, and its value."""
    return kind, got


def trail_word(m: Match, kind: str) -> TrailPart:
    """A part of a move clause's trail that is a word or two."""
    return kind, None


def take_trail(clause: MoveClause, parts: list[TrailPart]) -> MoveClause | None:
    """A copy of the clause with the parts of its trail applied in turn; None if one does
    not fit it (the grammar's ``move_trail_part*~`` then gives that part's words back and
    asks again with one part fewer). The clause itself is left as it was."""
    clause = copy.deepcopy(clause)
    previous = None
    for kind, got in parts:
        if not _take_trail_part(clause, kind, got, previous):
            return None
        previous = kind
    return clause


def _take_trail_part(clause: MoveClause, kind: str, got: Any, previous: str | None) -> bool:
    """Apply one part of the trail (after the part ``previous``); False if it does not fit."""
    if kind == "order":
        apply_order(clause, got)
        return True
    if kind == "dest":
        # only right after order words, where no item says where it goes
        if previous != "order" or not all(it.dest is None for it in clause.items):
            return False
        for it in clause.items:
            it.dest = got.dest
        return True
    if kind == "bottom_up":
        if not onto_one_plate(clause):
            return False
        clause.order = clause.order or OrderWord.IN_THAT_ORDER
        return True
    if kind == "restated":
        return True
    if kind == "too":
        return any(it.dest is not None and it.dest.kind == PlaceKind.REF for it in clause.items)
    if len(clause.items) != 1:
        return False
    item = clause.items[0]
    if item.cubes.ref is not None or item.cubes.count is not None:
        return False
    cubes = item.cubes
    if isinstance(got, ExceptedAt):
        # "except the blue cube in the center": said on the scene by the builder
        if cubes.exclude_at is not None or cubes.source is not None or item.source is not None:
            return False
        item.cubes = cubes.with_(exclude=cubes.exclude + got.colors, exclude_at=got)
        return True
    excluded, elsewhere = got
    if elsewhere is not None:
        if item.source is not None or cubes.source is not None:
            return False
        item.source = elsewhere
    colors = tuple(c for c in cubes.colors if c not in excluded)
    if cubes.colors and not colors:
        return False  # "the red cubes except the red ones": nothing is left
    item.cubes = cubes.with_(exclude=cubes.exclude + excluded, colors=colors)
    return True


def placed_item(m: Match, item: Transfer) -> Transfer | None:
    """An item that says where it goes."""
    return item if item.dest is not None else None


def wish(m: Match, item: Transfer, trail: list[TrailPart]) -> MoveClause | None:
    """A request to put the cubes where the wish has them (with the parts of its trail)."""
    return take_trail(MoveClause("put", [item]), trail)


def move_clause(m: Match, clause: MoveClause, trail: list[TrailPart]) -> MoveClause | None:
    """The move clause with the parts of its trail (None if one does not fit it)."""
    got = take_trail(clause, trail)
    return None if got is None else finish_move(got)


def finish_move(clause: MoveClause) -> MoveClause:
    """A move clause whose items say nowhere to go picks only (pick, take, unstack ...);
    "pick" with a destination moves; "put it / them ..." puts down what was picked."""
    verb, items = clause.verb, clause.items
    if all(it.dest is None for it in items):
        if verb in PICK_VERBS or verb in UNSTACK_VERBS:
            clause.pick_only = True
    elif verb in PICK_VERBS and verb != "take":
        clause.verb = "move"
    if verb in PUT_VERBS and all(it.cubes.ref is not None for it in items):
        clause.put_only = True
    return clause


ACTIONS = by_name(
    listed,
    instruction,
    no_separator,
    no_rule_fits,
    clause_leads,
    order_lead,
    clause,
    clause_list,
    fronted,
    recap_sort,
    recap_core,
    undo,
    constant,
    place_first,
    next_item,
    each_dest,
    move_items,
    trail_part,
    trail_word,
    move_clause,
    placed_item,
    wish,
)
"""The actions by the name the grammar uses."""

PHRASES = by_name(verb_form_fits, gerund)
"""Tests of a token's form, called as ``$name`` (they consume nothing)."""
