"""What each rule of english.lark means: one small function per rule, parse tree -> frames.

A :class:`Actions` transformer runs bottom-up over one reading of an instruction. Phrase
rules return small values (a :class:`~langrobot.planning.frames.Place`, a
:class:`~langrobot.planning.frames.Cubes`, a colour list, a tagged tuple for modifiers);
clause rules return frames of :mod:`langrobot.planning.frames`; ``start`` returns the list
of clauses. Nothing here looks at words the grammar did not give it.
"""

from __future__ import annotations

from dataclasses import replace
from typing import Any

from lark import Token as LarkToken
from lark import Transformer, Tree, v_args

from langrobot.planning.frames import (
    BuildClause,
    Clause,
    Cubes,
    MoveClause,
    NoteClause,
    NoteKind,
    OrderWord,
    Place,
    PlaceKind,
    Ref,
    RefKind,
    SortClause,
    StackSpec,
    Transfer,
)
from langrobot.planning.grammar_phrases import GrammarError
from langrobot.world.locations import Color, Plate, Zone, plate_for

Tagged = tuple[str, Any]
"""A modifier: its kind and its value (("dest", Place), ("rank", 1), ...)."""

PUT_VERBS = ("place", "put", "drop", "set")
PICK_VERBS = ("pick", "take", "lift", "grab")
UNSTACK_VERBS = ("unstack", "remove", "unload")


def _words(children: list[Any]) -> list[str]:
    return [str(c) for c in children if isinstance(c, LarkToken)]


def _of(children: list[Any], cls: type) -> list[Any]:
    return [c for c in children if isinstance(c, cls)]


def _tagged(children: list[Any], tag: str) -> list[Any]:
    return [c[1] for c in children if isinstance(c, tuple) and len(c) == 2 and c[0] == tag]


@v_args(meta=True)
class Actions(Transformer):
    """Parse tree -> frames, for the tokens the tree was parsed from."""

    def __init__(self, words: list[str]) -> None:
        super().__init__(visit_tokens=False)
        self.words = words
        """The instruction's words, to quote phrases in messages."""

    def _text(self, meta: Any) -> str:
        if getattr(meta, "empty", True):
            return ""
        return " ".join(self.words[meta.start_pos : meta.end_pos])

    # --- the instruction ------------------------------------------------------------------

    def start(self, meta: Any, children: list[Any]) -> list[Clause]:
        out: list[Clause] = []
        for c in children:
            if isinstance(c, list):
                out.extend(c)
            elif c is not None and not isinstance(c, LarkToken):
                out.append(c)
        return out

    # --- sorting ----------------------------------------------------------------------------

    def sort_clause(self, meta: Any, children: list[Any]) -> SortClause:
        cubes = next(iter(_of(children, Cubes)), None) or Cubes("all cubes")
        return self._sort_mods(SortClause(cubes), children)

    def _sort_mods(self, clause: SortClause, children: list[Any]) -> SortClause:
        for where in _tagged(children, "dest"):
            clause.dest = where
        for where in _tagged(children, "from"):
            if clause.cubes.source is not None:
                raise GrammarError(f"{clause.cubes.text!r} names two places to take cubes from")
            clause.cubes = clause.cubes.with_(source=where)
        for excluded, elsewhere in _tagged(children, "except"):
            cubes = clause.cubes
            colors = tuple(c for c in cubes.colors if c not in excluded)
            clause.cubes = cubes.with_(exclude=excluded, colors=colors, source=elsewhere)
        return clause

    def by_color(self, meta: Any, children: list[Any]) -> Tagged:
        return ("by_color", True)

    def sort_dest(self, meta: Any, children: list[Any]) -> Tagged:
        return ("dest", children[-1])

    def sort_from(self, meta: Any, children: list[Any]) -> Tagged:
        return ("from", children[-1])

    def step_first(self, meta: Any, children: list[Any]) -> Tagged:
        return ("first", True)

    def sort_noun_clause(self, meta: Any, children: list[Any]) -> SortClause:
        cubes = next(iter(_of(children, Cubes)), None) or Cubes("all cubes")
        return self._sort_mods(SortClause(cubes), children)

    def do_verb(self, meta: Any, children: list[Any]) -> None:
        return None

    def sorting_words(self, meta: Any, children: list[Any]) -> None:
        return None

    def full_stacks_clause(self, meta: Any, children: list[Any]) -> SortClause:
        return SortClause(Cubes("all cubes"))

    def stacks_adj(self, meta: Any, children: list[Any]) -> None:
        return None

    def plate_sort_clause(self, meta: Any, children: list[Any]) -> list[Clause]:
        verb = children[0]
        parts = [c for c in children[1:] if isinstance(c, tuple) and c[0] == "part"]
        out: list[Clause] = []
        for position, (_, (colors, rank)) in enumerate(parts):
            more = position < len(parts) - 1
            if rank is not None and not _rank_fits(rank, position, more):
                raise GrammarError(
                    f"'{' and '.join(c.value for c in colors)} {rank}' contradicts the order "
                    "the parts are written in"
                )
            text = " and ".join(c.value for c in colors)
            if verb in ("initialize", "start", "begin"):
                cube = Cubes(f"one {text} cube", count=1, colors=colors)
                out.append(MoveClause(verb, [Transfer(cube, dest=Place(PlaceKind.MATCHING))]))
            else:
                out.append(SortClause(Cubes(f"{text} cubes", colors=colors)))
        return out

    def plate_verb(self, meta: Any, children: list[Any]) -> str:
        return self.words[meta.start_pos]

    def plate_part(self, meta: Any, children: list[Any]) -> Tagged:
        colors = next(c for c in children if isinstance(c, tuple) and c and isinstance(c[0], Color))
        ranks = _tagged(children, "rank")
        return ("part", (colors, ranks[0] if ranks else None))

    def rank(self, meta: Any, children: list[Any]) -> Tagged:
        return ("rank", self.words[meta.start_pos])

    def recap_sort(self, meta: Any, children: list[Any]) -> SortClause:
        return SortClause(Cubes("all cubes"), recap=True)

    def elliptic_part(self, meta: Any, children: list[Any]) -> SortClause:
        cubes = next(iter(_of(children, Cubes)))
        if cubes.ref is not None or not (cubes.colors or cubes.exclude or cubes.source):
            raise GrammarError(f"{cubes.text!r} does not name a part of the cubes")
        part = cubes.with_(count=None, anaphoric=False, exact=False)
        ranks = _tagged(children, "part_rank")
        rank = ranks[0] if ranks else None
        return SortClause(part, last=rank == "last", first=rank == "first", elliptic=True)

    def cubes_part(self, meta: Any, children: list[Any]) -> Cubes:
        got = _of(children, Cubes)
        if got:
            return got[0]
        colors = next(c for c in children if isinstance(c, tuple))
        return Cubes(" and ".join(c.value for c in colors), colors=colors)

    def part_rank(self, meta: Any, children: list[Any]) -> Tagged:
        return ("part_rank", self.words[meta.start_pos])

    # --- moving -------------------------------------------------------------------------------

    def move_clause(self, meta: Any, children: list[Any]) -> MoveClause:
        verb = children[0]
        items: list[Transfer] = children[1]
        clause = MoveClause(verb, items)
        for mod in children[2:]:
            if not isinstance(mod, tuple):
                continue
            if mod[0] == "order":
                clause.order = mod[1]
            elif mod[0] == "order_colors":
                clause.order, clause.order_colors = OrderWord.COLORS, mod[1]
        if all(it.dest is None for it in items):
            if verb in PICK_VERBS or verb in UNSTACK_VERBS:
                clause.pick_only = True
        elif verb in PICK_VERBS and verb != "take":
            clause.verb = "move"
        if verb in PUT_VERBS and all(it.cubes.ref is not None for it in items):
            clause.put_only = True
        return clause

    def move_verb(self, meta: Any, children: list[Any]) -> str:
        return (
            children[0] if children and isinstance(children[0], str) else self.words[meta.start_pos]
        )

    def plain_verb(self, meta: Any, children: list[Any]) -> str:
        from langrobot.planning.lexicon import VERBS

        word = self.words[meta.start_pos]
        return VERBS.get(word, word)

    def pick_and_put(self, meta: Any, children: list[Any]) -> str:
        return "move"

    def take_off(self, meta: Any, children: list[Any]) -> str:
        return "unstack"

    def items(self, meta: Any, children: list[Any]) -> list[Transfer]:
        items = [c for c in children if isinstance(c, Transfer)]
        _distribute(items)
        if len(items) > 1 and items[-1].dest is None and all(it.dest for it in items[:-1]):
            last = items[-1]
            if not (last.cubes.ref is not None and last.cubes.ref.kind == RefKind.COLOR):
                last.dest = items[-2].dest
        return items

    def item(self, meta: Any, children: list[Any]) -> Transfer:
        cubes = children[0]
        item = Transfer(cubes)
        for kind, value in (c for c in children[1:] if isinstance(c, tuple)):
            if kind == "source":
                if item.source is not None:
                    raise GrammarError(f"{cubes.text!r} names two places to take it from")
                item.source = value
            elif kind == "dest":
                if item.dest is not None:
                    raise GrammarError(f"{cubes.text!r} names two destinations")
                item.dest = value
            elif kind == "rank":
                item.rank = value
            elif kind == "back" and item.dest is None:
                item.dest = Place(PlaceKind.ORIGIN)
        return item

    def source(self, meta: Any, children: list[Any]) -> Tagged:
        return ("source", children[-1])

    def dest(self, meta: Any, children: list[Any]) -> Tagged:
        return ("dest", children[-1])

    def item_rank(self, meta: Any, children: list[Any]) -> Tagged:
        word = self.words[meta.start_pos]
        return ("rank", {"first": 1, "second": 2, "third": 3, "last": 99}[word])

    def back(self, meta: Any, children: list[Any]) -> Tagged:
        return ("back", True)

    def in_that_order(self, meta: Any, children: list[Any]) -> Tagged:
        return ("order", OrderWord.IN_THAT_ORDER)

    def in_reverse_order(self, meta: Any, children: list[Any]) -> Tagged:
        return ("order", OrderWord.REVERSE)

    def in_color_order(self, meta: Any, children: list[Any]) -> Tagged:
        colors = next(c for c in children if isinstance(c, tuple) and c and isinstance(c[0], Color))
        return ("order_colors", colors)

    # --- building -----------------------------------------------------------------------------

    def build_clause(self, meta: Any, children: list[Any]) -> BuildClause:
        counts = _tagged(children, "count")
        count = counts[0] if counts else 1
        storage = any(c == ("storage", True) for c in children)
        sizes = _tagged(children, "size")
        specs = [c for c in children if isinstance(c, StackSpec)]
        bodies = _tagged(children, "body")
        if bodies:
            where, colors = bodies[0]
            if where is None and storage:
                where = Place(PlaceKind.PLATE, plate=Plate.STORAGE)
            if where is None or where.kind != PlaceKind.PLATE:
                raise GrammarError("a stack is built on a plate; say which one")
            specs = [StackSpec(where, colors, size=sizes[0] if sizes else None)]
        if count != len(specs):
            raise GrammarError(
                f"the instruction announces {count} stack(s) but describes {len(specs)}"
            )
        return BuildClause(specs, count=count if count > 1 else None)

    def build_verb(self, meta: Any, children: list[Any]) -> None:
        return None

    def build_count(self, meta: Any, children: list[Any]) -> Tagged:
        word = self.words[meta.start_pos]
        return ("count", _number(word))

    def stack_adj(self, meta: Any, children: list[Any]) -> Any:
        return children[0] if children else None

    def storage_adj(self, meta: Any, children: list[Any]) -> Tagged:
        return ("storage", True)

    def stack_size(self, meta: Any, children: list[Any]) -> Tagged:
        return ("size", children[0])

    def stack_body(self, meta: Any, children: list[Any]) -> Tagged:
        where = next(iter(_tagged(children, "at")), None)
        colors = next(iter(_tagged(children, "order")))
        return ("body", (where, colors))

    def stack_at(self, meta: Any, children: list[Any]) -> Tagged:
        return ("at", children[-1])

    def stack_item(self, meta: Any, children: list[Any]) -> StackSpec:
        where = next(iter(_tagged(children, "at")))
        colors = next(iter(_tagged(children, "order")))
        if where.kind != PlaceKind.PLATE:
            raise GrammarError("a stack is built on a plate; say which one")
        return StackSpec(where, colors)

    def stack_order(self, meta: Any, children: list[Any]) -> Tagged:
        colors = next(c for c in children if isinstance(c, tuple) and c and isinstance(c[0], Color))
        return ("order", colors)

    # --- notes ------------------------------------------------------------------------------------

    def keep_clause(self, meta: Any, children: list[Any]) -> NoteClause:
        kept = next(c for c in children if isinstance(c, tuple) and c[0] in ("cubes", "place"))
        if kept[0] == "place":
            where = kept[1]
            if where.kind not in (PlaceKind.PLATE, PlaceKind.ZONE):
                raise GrammarError(f"{where.describe()!r} is not a place cubes can be kept on")
            return NoteClause(NoteKind.KEEP, place=where)
        cubes: Cubes = kept[1]
        if not (cubes.colors or cubes.exclude) or cubes.ref is not None:
            raise GrammarError(f"{cubes.text!r}: say which cubes to keep by colour or place")
        return NoteClause(NoteKind.KEEP, cubes=cubes)

    def kept(self, meta: Any, children: list[Any]) -> Tagged:
        value = children[0]
        return ("place", value) if isinstance(value, Place) else ("cubes", value)

    def place_only(self, meta: Any, children: list[Any]) -> Place:
        return children[0]

    def stop_clause(self, meta: Any, children: list[Any]) -> NoteClause:
        return NoteClause(NoteKind.STOP)

    def stop_after(self, meta: Any, children: list[Any]) -> None:
        return None

    def nothing_clause(self, meta: Any, children: list[Any]) -> NoteClause:
        return NoteClause(NoteKind.NOTHING, text=self._text(meta))

    def one_per_color_clause(self, meta: Any, children: list[Any]) -> NoteClause:
        return NoteClause(NoteKind.ONE_PER_COLOR)

    # --- noun phrases ----------------------------------------------------------------------------

    def cubes(self, meta: Any, children: list[Any]) -> Cubes:
        text = self._text(meta)
        quant = next(iter(_tagged(children, "quant")), ())
        heads = _tagged(children, "head")
        head = heads[0] if heads else "cube"
        count: int | None = None
        exact = definite = quantified = remaining = top = per_color = unsorted = False
        anaphoric = False
        colors: list[Color] = []
        exclude: list[Color] = []
        source: Place | None = None
        if quant:
            words = list(quant)
            definite = words[0] == "the" or words[:2] == ["only", "the"]
            if any(w in ("all", "every", "each", "any") for w in words):
                quantified = True
            numbers = [_number(w) for w in words if _number(w) is not None]
            if "both" in words:
                count, exact = 2, True
            elif numbers:
                count = numbers[0]
                exact = definite or "all" in words
            elif "only" in words and definite:
                count, exact = 1, True
            elif words in (["a"], ["an"]):
                count = 1
        for kind, value in (c for c in children if isinstance(c, tuple)):
            if kind == "colors":
                if colors:
                    raise GrammarError(f"{text!r}: one cube has one colour")
                colors.extend(value)
            elif kind == "non":
                exclude.append(value)
            elif kind in ("zone", "storage_src", "surface_src", "place"):
                if source is not None and source != value:
                    raise GrammarError(f"{text!r} names two places")
                source = value
            elif kind == "top":
                top = True
            elif kind == "remaining":
                remaining = True
            elif kind == "per_color":
                per_color = True
                count = count or 1
            elif kind == "unsorted":
                unsorted = True
                if value is not None:
                    source = value
        plural = head.endswith("s")
        if head.startswith("one"):
            anaphoric = not colors or plural
            if count is None and not plural:
                count = 1
        if count is None and not plural and not exact and not quantified and not remaining:
            count = 1
        if anaphoric or top:
            exact = False
        return Cubes(
            text,
            count=count,
            colors=tuple(dict.fromkeys(colors)),
            exclude=tuple(exclude),
            per_color=per_color,
            source=source,
            top=top,
            remaining=remaining,
            exact=exact,
            definite=definite,
            anaphoric=anaphoric,
            unsorted=unsorted,
        )

    def one_of_each(self, meta: Any, children: list[Any]) -> Cubes:
        quant = next(iter(_tagged(children, "quant")), ())
        numbers = [_number(w) for w in quant if _number(w) is not None]
        return Cubes(self._text(meta), count=numbers[0] if numbers else 1, per_color=True)

    def pronoun(self, meta: Any, children: list[Any]) -> Cubes:
        text = self._text(meta)
        if text == "it":
            return Cubes(text, ref=Ref(RefKind.IT))
        if "both" in text:
            return Cubes(text, count=2, exact=True, ref=Ref(RefKind.THEM, count=2))
        return Cubes(text, ref=Ref(RefKind.THEM))

    def same_cube(self, meta: Any, children: list[Any]) -> Cubes:
        colors = [c for c in children if isinstance(c, LarkToken) and c.type == "COLOR"]
        color = Color(str(colors[0])) if colors else None
        return Cubes(self._text(meta), ref=Ref(RefKind.IT, color=color))

    def those_cubes(self, meta: Any, children: list[Any]) -> Cubes:
        numbers = [c for c in children if isinstance(c, int)]
        n = numbers[0] if numbers else None
        return Cubes(self._text(meta), count=n, ref=Ref(RefKind.THEM, count=n))

    def bare_color(self, meta: Any, children: list[Any]) -> Cubes:
        color = Color(str(children[0]))
        return Cubes(color.value, ref=Ref(RefKind.COLOR, color=color))

    def the_rest(self, meta: Any, children: list[Any]) -> Cubes:
        return Cubes(self._text(meta), remaining=True)

    def quant(self, meta: Any, children: list[Any]) -> Tagged:
        return ("quant", tuple(self.words[meta.start_pos : meta.end_pos]))

    def color_adj(self, meta: Any, children: list[Any]) -> Tagged:
        return ("colors", children[0])

    def non_color(self, meta: Any, children: list[Any]) -> Tagged:
        return ("non", Color(str(children[0])))

    def zone_adj(self, meta: Any, children: list[Any]) -> Tagged:
        return ("zone", Place(PlaceKind.ZONE, zone=_zone(self.words[meta.start_pos])))

    def top_adj(self, meta: Any, children: list[Any]) -> Tagged:
        return ("top", True)

    def remaining_adj(self, meta: Any, children: list[Any]) -> Tagged:
        return ("remaining", True)

    def surface_adj(self, meta: Any, children: list[Any]) -> Tagged:
        return ("surface_src", Place(PlaceKind.SURFACE))

    def head(self, meta: Any, children: list[Any]) -> Tagged:
        return ("head", self.words[meta.start_pos])

    def from_place(self, meta: Any, children: list[Any]) -> Tagged:
        return ("place", children[-1])

    def in_place(self, meta: Any, children: list[Any]) -> Tagged:
        return ("place", children[-1])

    def on_place(self, meta: Any, children: list[Any]) -> Tagged:
        return ("place", Place(PlaceKind.SURFACE))

    def of_each_color(self, meta: Any, children: list[Any]) -> Tagged:
        return ("per_color", True)

    def per_color(self, meta: Any, children: list[Any]) -> Tagged:
        return ("per_color", True)

    def not_yet_sorted(self, meta: Any, children: list[Any]) -> Tagged:
        return ("unsorted", None)

    def still_on_surface(self, meta: Any, children: list[Any]) -> Tagged:
        return ("unsorted", Place(PlaceKind.SURFACE))

    def exception(self, meta: Any, children: list[Any]) -> Tagged:
        colors = next(
            (c for c in children if isinstance(c, tuple) and c and isinstance(c[0], Color)), ()
        )
        places = _of(children, Place)
        if places:
            where = places[0]
            if where.kind != PlaceKind.ZONE:
                raise GrammarError("an exception by place names a zone")
            return ("except", ((), Place(PlaceKind.ELSEWHERE, zone=where.zone)))
        return ("except", (tuple(colors), None))

    # --- places ------------------------------------------------------------------------------------

    def plate(self, meta: Any, children: list[Any]) -> Place:
        color = next(
            Color(str(c)) for c in children if isinstance(c, LarkToken) and c.type == "COLOR"
        )
        return Place(PlaceKind.PLATE, plate=plate_for(color))

    def plate_noun(self, meta: Any, children: list[Any]) -> None:
        return None

    def storage(self, meta: Any, children: list[Any]) -> Place:
        return Place(PlaceKind.PLATE, plate=Plate.STORAGE)

    def zone(self, meta: Any, children: list[Any]) -> Place:
        words = self.words[meta.start_pos : meta.end_pos]
        word = words[1] if words[0] == "the" else words[0]
        return Place(PlaceKind.ZONE, zone=_zone(word))

    def random(self, meta: Any, children: list[Any]) -> Place:
        return Place(PlaceKind.RANDOM)

    def surface(self, meta: Any, children: list[Any]) -> Place:
        return Place(PlaceKind.SURFACE)

    def matching(self, meta: Any, children: list[Any]) -> Place:
        return Place(PlaceKind.MATCHING)

    def color_list(self, meta: Any, children: list[Any]) -> tuple[Color, ...]:
        return tuple(
            Color(str(c)) for c in children if isinstance(c, LarkToken) and c.type == "COLOR"
        )

    def number(self, meta: Any, children: list[Any]) -> int:
        word = self.words[meta.start_pos]
        n = _number(word)
        assert n is not None
        return n


def _number(word: str) -> int | None:
    from langrobot.planning.lexicon import NUMBERS

    if word.isdigit():
        return int(word)
    return NUMBERS.get(word)


def _zone(word: str) -> Zone:
    from langrobot.planning.lexicon import ZONES

    return ZONES[word] if word in ZONES else Zone(word)


def _rank_fits(word: str, position: int, more: bool) -> bool:
    """Whether a rank word written on the part at ``position`` (0-based) agrees with it."""
    if word == "first":
        return position == 0
    if word == "second":
        return position == 1
    if word == "third":
        return position == 2
    if word == "last":
        return position > 0 and not more
    return position > 0  # "next"


def _distribute(items: list[Transfer]) -> None:
    """A source or destination written once at the end applies to earlier items without one."""
    for attr in ("dest", "source"):
        later = None
        for it in reversed(items):
            value = getattr(it, attr)
            if value is not None:
                later = value
            elif later is not None and not (attr == "source" and it.cubes.ref is not None):
                setattr(it, attr, later)


__all__ = ["Actions", "Tree", "replace"]
