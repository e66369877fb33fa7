"""The grammar: tokens -> clause frames, by recursive descent with backtracking.

An instruction is a sequence of clauses joined by punctuation, "and", "but" and
order adverbs (first, then, next, after that, finally ...). Each clause starts
with a verb whose frame decides what may follow (see docs/offline-planner.md for
the list). Noun phrases are compositional: a quantity, adjectives (colours,
"non-red", "top", "remaining", a zone), a head noun and post-modifiers; items of
a list can share a trailing source or destination. Every token must be consumed
by some rule: if parsing stops before the end, :class:`GrammarError` names the
word where it got stuck.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TypeVar

from langrobot.errors import PlanningError
from langrobot.planning.frames import (
    BuildClause,
    Clause,
    Cubes,
    MoveClause,
    MoveSel,
    NoteClause,
    NoteKind,
    OrderClause,
    OrderWord,
    PatternClause,
    PatternKind,
    PickWord,
    Place,
    PlaceKind,
    Ref,
    RefKind,
    SortClause,
    StackSpec,
    Transfer,
)
from langrobot.planning.lexicon import Kind, Token
from langrobot.world.locations import COLOR_PLATES, Color, Plate, Zone, plate_for

T = TypeVar("T")

MOVE_VERBS = frozenset(
    [
        "move",
        "place",
        "put",
        "bring",
        "transfer",
        "carry",
        "take",
        "stage",
        "return",
        "unstack",
        "remove",
        "unload",
        "pick",
        "lift",
        "grab",
        "drop",
        "set",
        "stack",
        "restore",
    ]
)
"""Verbs of the move frame: VERB items [from PLACE] [to PLACE]."""
PICK_VERBS = frozenset({"pick", "lift", "grab", "take"})
"""Verbs that pick without placing unless a destination follows."""
PUT_VERBS = frozenset({"place", "put", "drop", "set"})
"""Verbs that may put down cubes picked by the previous clause."""
UNSTACK_VERBS = frozenset({"unstack", "remove", "unload"})
"""Verbs that take the top cube of a stack."""
SORT_VERBS = frozenset({"sort", "organize", "arrange"})
"""Verbs of the sort frame."""
DO_VERBS = frozenset({"complete", "perform", "do", "carry", "create", "finish", "make", "start"})
"""Verbs that take "sorting" as object ("complete full color sorting")."""
PROCESS_VERBS = frozenset({"finish", "process", "handle", "complete", "do"})
"""Verbs that, with cubes as object and no destination, mean "sort these"."""
BUILD_VERBS = frozenset({"build", "create", "make", "construct", "stack"})
"""Verbs of the build frame."""

_DETS = ("the", "a", "an")
_POSSESSIVES = ("its", "their", "his", "her")
_LEADS = {
    "first": "first",
    "firstly": "first",
    "then": "then",
    "next": "then",
    "finally": "then",
    "lastly": "then",
    "afterward": "then",
    "afterwards": "then",
    "also": "and",
    "and": "and",
    "now": "then",
}
_STACK_WORDS = ("stack", "stacks")


class GrammarError(PlanningError):
    """The grammar cannot account for the instruction; ``token`` is where it got stuck."""

    def __init__(self, message: str, token: Token | None = None) -> None:
        super().__init__(message)
        self.token = token


class _Parser:
    """One parse of one token list (no state survives the parse)."""

    def __init__(self, tokens: list[Token]) -> None:
        self.t = [tok for tok in tokens if tok.kind != Kind.FILLER]
        self.i = 0
        self.stuck = 0

    # --- primitives -------------------------------------------------------------------

    def peek(self, k: int = 0) -> Token | None:
        j = self.i + k
        return self.t[j] if j < len(self.t) else None

    def at(self, *words: str, k: int = 0) -> bool:
        tok = self.peek(k)
        return tok is not None and tok.text in words

    def take(self, *words: str) -> Token | None:
        tok = self.peek()
        if tok is not None and tok.text in words:
            self.i += 1
            return tok
        self.note()
        return None

    def seq(self, *words: str) -> bool:
        """Consume exactly this word sequence (each item may be 'a|b' alternatives)."""
        for k, alts in enumerate(words):
            if not self.at(*alts.split("|"), k=k):
                self.stuck = max(self.stuck, self.i + k)
                return False
        self.i += len(words)
        return True

    def opt(self, *words: str) -> bool:
        return self.take(*words) is not None

    def note(self) -> None:
        self.stuck = max(self.stuck, self.i)

    def attempt(self, rule: Callable[[], T | None]) -> T | None:
        """Run a rule; on failure rewind to where it started."""
        start = self.i
        out = rule()
        if out is None:
            self.note()
            self.i = start
        return out

    def end(self) -> bool:
        return self.i >= len(self.t)

    def kind(self, k: int = 0) -> Kind | None:
        tok = self.peek(k)
        return tok.kind if tok else None

    def verb(self, *lemmas: str) -> str | None:
        tok = self.peek()
        if tok is not None and tok.verb in lemmas:
            self.i += 1
            return tok.verb
        self.note()
        return None

    def noun(self, *lemmas: str) -> Token | None:
        tok = self.peek()
        if tok is not None and tok.noun in lemmas and tok.kind != Kind.NUMBER:
            self.i += 1
            return tok
        self.note()
        return None

    def number(self) -> int | None:
        tok = self.peek()
        if tok is not None and tok.kind == Kind.NUMBER:
            self.i += 1
            return int(tok.value)  # type: ignore[call-overload]
        self.note()
        return None

    def color(self) -> Color | None:
        tok = self.peek()
        if tok is not None and tok.kind == Kind.COLOR:
            self.i += 1
            return tok.value  # type: ignore[return-value]
        self.note()
        return None

    def text_from(self, start: int) -> str:
        return " ".join(tok.text for tok in self.t[start : self.i])

    def stuck_token(self) -> Token | None:
        return self.t[self.stuck] if self.stuck < len(self.t) else None

    # --- instruction and clauses --------------------------------------------------------

    def instruction(self) -> list[Clause]:
        clauses: list[Clause] = []
        while True:
            had_sep = self.separators()
            if self.end():
                break
            if (
                clauses
                and not had_sep
                and not self.at(*_LEADS, "after", "only", "immediately", "first")
            ):
                raise GrammarError("a new clause starts without a separator", self.peek())
            got = self.clause()
            if got is None:
                raise GrammarError("no rule of the grammar fits", self.stuck_token())
            clauses.extend(got)
        return clauses

    def separators(self) -> bool:
        seen = False
        while True:
            if self.take(",", ";", ".", "and", "but", ")", "while") is not None or self.seq(
                "so", "that"
            ):
                seen = True
                continue
            return seen

    def clause(self) -> list[Clause] | None:
        out: list[Clause] = []
        immediately = False
        while True:
            if self.opt("immediately", "directly"):
                immediately = True
                continue
            if (
                self.seq("after", "that|this")
                or self.seq("only", "then")
                or self.seq("and", "then")
            ):
                self.opt(",")
                continue
            if (
                self.at(*_LEADS)
                and not self.at("first", k=0)
                or self.at("first")
                and self.at(",", k=1)
            ):
                self.i += 1
                self.opt(",")
                continue
            if self.at("first", "firstly") and self.kind(1) == Kind.VERB:
                self.i += 1
                continue
            if self.at("after", "once", "when"):
                recap = self.attempt(self.recap)
                if recap is not None:
                    out.extend(recap)
                    continue
            break
        core = self.attempt(self.core)
        if core is None:
            return None
        if immediately:
            for c in core:
                if isinstance(c, MoveClause):
                    c.immediately = True
        return out + core

    def recap(self) -> list[Clause] | None:
        """ "after sorting, ...", "after full sorting, ...", "after staging all three, ..."."""
        if not self.take("after", "once", "when"):
            return None
        start = self.i
        got = None
        if self.noun_sorting():
            got = [SortClause(Cubes("all cubes"), recap=True)]
        else:
            self.i = start
            core = self.attempt(self.core)
            if core is None:
                return None
            for c in core:
                if isinstance(c, SortClause | MoveClause):
                    c.recap = True
            got = core
        self.seq("is|are", "done|complete|finished|built")
        if not self.take(","):
            return None
        return got

    def noun_sorting(self) -> bool:
        """ "[the] [full|complete|color] sorting [is done]"."""
        self.opt("the")
        while self.opt("full", "complete", "color", "entire", "the"):
            pass
        if self.at("sorting", "sort"):
            self.i += 1
            self.opt("by")
            if self.at("color") and self.at("color"):
                self.i += 1
            return True
        return False

    def core(self) -> list[Clause] | None:
        for rule in (
            self.intro_clause,
            self.note_clause,
            self.order_clause,
            self.pattern_clause,
            self.ensure_clause,
            self.by_clause,
            self.build_clause,
            self.sort_clause,
            self.plate_sort_clause,
            self.clear_clause,
            self.buffer_clause,
            self.unstack_order_clause,
            self.move_clause,
            self.process_clause,
        ):
            got = self.attempt(rule)
            if got is not None:
                return got if isinstance(got, list) else [got]
        return None

    # --- places -------------------------------------------------------------------------

    def plate_noun(self) -> bool:
        """plane | plate | stack | plane stack | color plane (after a colour word)."""
        self.opt("color")
        if self.noun("plane"):
            self.opt("stack", "stacks")
            return True
        return self.take(*_STACK_WORDS) is not None

    def place(self, role: str) -> Place | None:
        """A location phrase; ``role`` is 'src' or 'dst'."""
        start = self.i
        possessive = self.take(*_POSSESSIVES) is not None
        if not possessive:
            self.opt(*_DETS)
        after_det = self.i
        if self.seq("top", "of"):
            inner = self.place(role)
            return inner if inner and inner.kind in (PlaceKind.PLATE, PlaceKind.STACKS) else None
        if possessive or self.at("matching", "corresponding", "respective", "own"):
            while self.opt("matching", "corresponding", "respective", "own", "color"):
                pass
            if self.noun("plane") or self.take(*_STACK_WORDS):
                return Place(PlaceKind.MATCHING)
            return None
        if self.noun("plane") and self.seq("of", "its|their", "color|own"):
            return Place(PlaceKind.MATCHING)
        self.i = after_det
        if self.opt("random"):
            self.opt("free")
            self.opt("surface")
            self.noun("position")
            return Place(PlaceKind.RANDOM)
        if self.at("free") and (self.at("surface", "position", "positions", "spot", "spots", k=1)):
            self.i += 1
            self.opt("surface")
            self.noun("position")
            return Place(PlaceKind.RANDOM)
        if self.noun("surface"):
            if self.at("position", "positions", "spot", "spots"):
                self.i += 1
            return Place(PlaceKind.SURFACE)
        if (
            self.at("storage")
            or self.at("yellow")
            and self.at("plane", "plate", "stack", "area", "planes", k=1)
        ):
            self.i += 1
            if self.at("plane", "plate", "stack", "area", "zone"):
                self.i += 1
                self.opt("stack")
            return Place(PlaceKind.PLATE, plate=Plate.STORAGE)
        tok = self.peek()
        if tok is not None and tok.kind == Kind.COLOR:
            colors = self.color_list()
            if not colors:
                return None
            if len(colors) == 1 and role == "dst" and self.noun("cube"):
                return Place(PlaceKind.ON_CUBE, color=colors[0])
            if not self.plate_noun():
                return None
            plates = tuple(plate_for(c) for c in colors)
            if len(plates) == 1:
                return Place(PlaceKind.PLATE, plate=plates[0])
            return Place(PlaceKind.STACKS, plates=plates)
        if tok is not None and tok.kind == Kind.ZONE:
            self.i += 1
            self.opt("zone", "area", "side")
            return Place(PlaceKind.ZONE, zone=tok.value)  # type: ignore[arg-type]
        if self.at("top", "bottom"):
            word = self.peek()
            assert word is not None
            zone = Zone.TOP if word.text == "top" else Zone.BOTTOM
            if self.at("zone", "area", k=1):
                self.i += 2
                return Place(PlaceKind.ZONE, zone=zone)
            if role == "src" and (self.peek(1) is None or self.at(",", ".", ";", "to", "and", k=1)):
                self.i += 1
                return Place(PlaceKind.ZONE, zone=zone)
            return None
        if self.opt("each"):
            if self.seq("of", "the"):
                pass
            self.opt("color")
            self.take(*_STACK_WORDS, "plane", "planes")
            return Place(PlaceKind.EACH)
        if self.at("that", "this", "the") or self.i > start:
            self.opt("that", "this", "the")
            if self.opt("mixed", "temporary", "intermediate", "built"):
                while self.opt("mixed", "temporary", "intermediate", "built"):
                    pass
                if self.take("stack"):
                    if self.at("in", "on") and self.attempt(lambda: self.place_after_in()):
                        pass
                    return Place(PlaceKind.BUILT)
                return None
        self.i = start
        self.opt(*_DETS)
        n = None
        n = self.number() if self.opt("all") else self.number()
        self.opt("color", "plate")
        if self.take("stacks") or (n is None and self.take("stack")):
            if n is not None and n != 3:
                return None
            return Place(PlaceKind.STACKS, plates=COLOR_PLATES)
        self.i = start
        return None

    def place_after_in(self) -> Place | None:
        if not self.take("in", "on"):
            return None
        return self.place("src")

    def color_list(self, allow_then: bool = False) -> tuple[Color, ...]:
        """COLOR ((, | and | , and | then | or) COLOR)*."""
        first = self.color()
        if first is None:
            return ()
        out = [first]
        while True:
            start = self.i
            seps = 0
            while self.take(",", "and", "or", *(("then", "followed") if allow_then else ())):
                seps += 1
                self.opt("by")
            nxt = self.color() if seps else None
            if nxt is None:
                self.i = start
                break
            out.append(nxt)
        return tuple(out)

    # --- cube phrases -----------------------------------------------------------------

    def cubes(self) -> Cubes | None:
        """A cube phrase: a reference or a selection."""
        return self.attempt(self.reference) or self.attempt(self.selection)

    def reference(self) -> Cubes | None:
        start = self.i
        if self.opt("it"):
            return Cubes("it", ref=Ref(RefKind.IT))
        if self.opt("them"):
            return Cubes("them", ref=Ref(RefKind.THEM))
        if self.at("both") and not self.at_noun_phrase(1):
            self.i += 1
            self.seq("of", "them")
            return Cubes("both", ref=Ref(RefKind.THEM, count=2))
        if self.at("all") and self.kind(1) == Kind.NUMBER and not self.at_noun_phrase(2):
            self.i += 1
            n = self.number()
            self.opt("of")
            self.opt("them")
            return Cubes(self.text_from(start), ref=Ref(RefKind.THEM, count=n))
        if self.seq("all", "of", "them"):
            return Cubes("all of them", ref=Ref(RefKind.THEM))
        if self.at("that", "this", "those", "these") or (self.at("the") and self.at("same", k=1)):
            det = self.peek().text  # type: ignore[union-attr]
            self.i += 1
            same = self.opt("same")
            n = self.number()
            color = self.color()
            source = None
            if self.opt("storage"):
                source = Place(PlaceKind.PLATE, plate=Plate.STORAGE)
            while self.opt("picked", "removed", "staged", "unstacked", "moved"):
                pass
            head = self.noun("cube", "one")
            if head is None:
                return None
            plural = det in ("those", "these") or head.plural or (n or 1) > 1
            if det == "the" and not same:
                return None
            return Cubes(
                self.text_from(start),
                ref=Ref(RefKind.THEM if plural else RefKind.IT, color=color, count=n),
                source=source,
            )
        self.i = start
        if self.at("each", "every", "all", "the") and self.at(
            "picked", "removed", "staged", "unstacked", k=1
        ):
            self.i += 2
            self.noun("cube", "one")
            return Cubes(self.text_from(start), ref=Ref(RefKind.THEM))
        if (
            self.at("all", "the")
            and self.kind(1) == Kind.NUMBER
            and self.at("picked", "removed", "staged", "unstacked", k=2)
        ):
            self.i += 1
            n = self.number()
            self.i += 1
            self.noun("cube", "one")
            return Cubes(self.text_from(start), ref=Ref(RefKind.THEM, count=n))
        # a bare colour used as a noun: "return blue to blue plane"
        self.opt("the")
        self.opt("only")
        tok = self.peek()
        if tok is not None and tok.kind == Kind.COLOR and not self.at_noun_phrase(1):
            nxt = self.peek(1)
            if (
                nxt is None
                or nxt.kind in (Kind.PUNCT, Kind.ORDINAL)
                or nxt.text
                in (
                    "to",
                    "onto",
                    "into",
                    "back",
                    "and",
                    "then",
                    "from",
                    "on",
                    "first",
                    "last",
                )
            ):
                self.i += 1
                return Cubes(tok.text, ref=Ref(RefKind.COLOR, color=tok.value))  # type: ignore[arg-type]
        return None

    def at_noun_phrase(self, k: int) -> bool:
        """True when the token at offset ``k`` continues a noun phrase (adjective or noun)."""
        tok = self.peek(k)
        if tok is None:
            return False
        if tok.kind in (Kind.COLOR, Kind.ZONE):
            nxt = self.peek(k + 1)
            return nxt is not None and (
                nxt.noun in ("cube", "zone", "area", "plane", "stack", "one")
                or nxt.kind in (Kind.COLOR, Kind.ZONE)
                or nxt.text in ("top", "and", ",", "non")
            )
        return tok.noun in ("cube", "one") or tok.text in (
            "picked",
            "removed",
            "staged",
            "unstacked",
            "top",
            "remaining",
            "non",
            "storage",
            "surface",
            "other",
            "center",
        )

    def selection(self) -> Cubes | None:
        start = self.i
        count: int | None = None
        exact = False
        definite = False
        remaining = False
        per_color = False
        quantified = False
        self.opt("only")
        if self.opt("the"):
            definite = True
        elif self.opt("a", "an"):
            count = 1
        self.opt("only")
        if self.seq("at", "least"):
            count = self.number()
            if count is None:
                return None
        elif self.opt("all", "every", "each", "any"):
            quantified = True
            word = self.t[self.i - 1].text
            self.seq("of", "the")
            self.opt("the")
            n = self.number()
            if n is not None:
                count, exact = n, True
            elif word == "each":
                count = None
        elif self.opt("both"):
            self.seq("of", "the")
            count, exact = 2, True
        else:
            n = self.number()
            if n is not None:
                count = n
                if definite:
                    exact = True
        if self.seq("of", "each|every", "color"):
            return Cubes(self.text_from(start), count=count or 1, per_color=True)
        colors: list[Color] = []
        exclude: list[Color] = []
        source: Place | None = None
        top = False
        has_adj = False
        while True:
            tok = self.peek()
            if tok is None:
                break
            if tok.kind == Kind.COLOR:
                # a colour before plane/stack is a place, not an adjective
                save = self.i
                group = self.color_list()
                if self.at("plane", "planes", "plate", "plates", "stack", "stacks"):
                    self.i = save
                    break
                colors.extend(group)
                has_adj = True
                continue
            if self.seq("non", "color") or tok.text == "non":
                if tok.text == "non":
                    self.i += 1
                    c = self.color()
                    if c is None:
                        return None
                    exclude.append(c)
                has_adj = True
                continue
            if tok.text == "top" and not self.at("zone", "area", k=1):
                self.i += 1
                top = True
                has_adj = True
                continue
            if tok.text in ("remaining", "other", "rest"):
                self.i += 1
                remaining = True
                has_adj = True
                continue
            if tok.kind == Kind.NUMBER and count is None and has_adj:
                self.i += 1
                count = int(tok.value)  # type: ignore[call-overload]
                exact = definite
                continue
            if tok.kind == Kind.ZONE or (tok.text in ("top", "bottom")):
                self.i += 1
                zone = tok.value if tok.kind == Kind.ZONE else Zone(tok.text)
                self.opt("zone", "area")
                source = Place(PlaceKind.ZONE, zone=zone)  # type: ignore[arg-type]
                has_adj = True
                continue
            if tok.text == "storage":
                self.i += 1
                self.opt("area", "plane")
                source = Place(PlaceKind.PLATE, plate=Plate.STORAGE)
                has_adj = True
                continue
            if tok.text == "surface" and self.at("cube", "cubes", k=1):
                self.i += 1
                source = Place(PlaceKind.SURFACE)
                has_adj = True
                continue
            break
        head = self.noun("cube", "one")
        # headless: "one from green stack", "one red and one green cube", "two on the left"
        headless_ok = count is not None and (
            bool(colors) or self.at("from", "of", "to", "on", "in")
        )
        if head is None and not headless_ok:
            return None
        if head is not None and head.text == "one" and not has_adj and count is None:
            return None
        if self.seq("of", "each|every", "color") or self.seq("per", "color"):
            per_color = True
            count = count or 1
        if (
            count is None
            and head is not None
            and not head.plural
            and not exact
            and not quantified
            and not remaining
        ):
            count = 1
        if self.seq("not", "yet", "sorted") or self.seq("not", "sorted", "yet"):
            remaining = True
        elif self.seq("still|left", "on", "the", "surface") or self.seq(
            "still|left", "on", "surface"
        ):
            remaining = True
            source = Place(PlaceKind.SURFACE)
        elif self.seq("that", "remain") or self.opt("left"):
            remaining = True
        elif self.at("in", "on", "at"):
            save = self.i
            self.i += 1
            where = self.place("src")
            if where is not None and where.kind in (PlaceKind.ZONE, PlaceKind.SURFACE):
                source = where
            else:
                self.i = save
        return Cubes(
            self.text_from(start),
            count=count,
            colors=tuple(dict.fromkeys(colors)),
            exclude=tuple(exclude),
            per_color=per_color,
            source=source,
            top=top,
            remaining=remaining,
            exact=exact,
            definite=definite,
        )

    # --- move frame -------------------------------------------------------------------

    def transfer(self, verb: str) -> Transfer | None:
        cubes = self.cubes()
        if cubes is None and verb in UNSTACK_VERBS:
            where = self.attempt(lambda: self.place("src"))
            if where is None or where.kind not in (PlaceKind.PLATE, PlaceKind.STACKS):
                return None
            item = Transfer(Cubes(where.describe(), count=1, top=True), source=where)
        elif cubes is None:
            return None
        else:
            item = Transfer(cubes)
        self.prepositions(item)
        if self.at("("):
            return self.parenthetical(item, verb)
        return item

    def prepositions(self, item: Transfer) -> None:
        while True:
            start = self.i
            if self.order_words(None):
                self.i = start
                return
            if self.take("from", "off") or self.seq("out", "of"):
                where = self.place("src")
                if where is None or item.source is not None:
                    self.i = start
                    return
                item.source = where
                continue
            back = self.opt("back")
            if self.take("to", "onto", "into", "on", "in", "at") or self.seq("on", "top", "of"):
                where = self.place("dst")
                if where is None or item.dest is not None:
                    self.i = start
                    return
                item.dest = where
                continue
            if back:
                if item.dest is None:
                    item.dest = Place(PlaceKind.ORIGIN)
                continue
            tok = self.peek()
            if (
                tok is not None
                and tok.kind == Kind.ORDINAL
                and tok.text != "first"
                or self.at("first", "last")
            ):
                nxt = self.peek(1)
                if (
                    nxt is not None
                    and nxt.kind in (Kind.NOUN, Kind.COLOR, Kind.VERB)
                    and not (tok and tok.text == "first" and nxt.kind == Kind.VERB)
                ):
                    return
                self.i += 1
                item.rank = {"first": 1, "second": 2, "third": 3, "last": 99}.get(tok.text, 1)  # type: ignore[union-attr]
                continue
            return

    def parenthetical(self, item: Transfer, verb: str) -> Transfer | None:
        """ "(both from center)" or "(one from center and one from right)"."""
        start = self.i
        self.take("(")
        if self.opt("both", "all", "each"):
            if not self.take("from"):
                self.i = start
                return item
            where = self.place("src")
            if where is None or not self.take(")"):
                return None
            item.source = where
            return item
        subs: list[Transfer] = []
        while True:
            n = self.number()
            if n is None:
                return None
            self.noun("cube")
            sub = Transfer(Cubes(f"{n}", count=n))
            self.prepositions(sub)
            subs.append(sub)
            if self.take(")"):
                break
            if not self.take(",", "and"):
                return None
            self.opt("and")
        total = sum(s.cubes.count or 0 for s in subs)
        if item.cubes.count is not None and total != item.cubes.count:
            raise GrammarError(
                f"the parenthesis splits {item.cubes.text!r} into {total} cubes, "
                f"but the phrase names {item.cubes.count}",
                self.t[start],
            )
        item.cubes = item.cubes.with_(split=tuple((s.cubes.count, s.source) for s in subs))  # type: ignore[call-arg]
        return item

    def order_words(self, clause: MoveClause | None) -> bool:
        """ "in that order", "in reverse order", "in order blue, green, red", "one after another"."""
        start = self.i
        if (
            self.seq("in", "that|this|the", "order")
            and not self.at(":")
            or self.opt("respectively")
        ):
            if self.at("from") or (self.kind() == Kind.COLOR):
                self.i = start
            else:
                if clause:
                    clause.order = OrderWord.IN_THAT_ORDER
                return True
        self.i = start
        if self.seq("in", "same", "order"):
            if clause:
                clause.order = OrderWord.IN_THAT_ORDER
            return True
        if self.seq("one", "after", "another") or self.seq("one", "by", "one"):
            if clause and clause.order is None:
                clause.order = OrderWord.IN_THAT_ORDER
            return True
        self.i = start
        if self.take("in"):
            self.opt("the")
            if self.opt("reverse", "reversed", "opposite") and self.take("order"):
                if clause:
                    clause.order = OrderWord.REVERSE
                return True
        self.i = start
        if self.take("in"):
            self.opt("the")
            if self.take("order"):
                self.opt(":")
                colors = self.color_list(allow_then=True)
                if len(colors) >= 2:
                    if clause:
                        clause.order = OrderWord.COLORS
                        clause.order_colors = colors
                    return True
        self.i = start
        return False

    def move_verb(self) -> str | None:
        tok = self.peek()
        if tok is None or tok.verb not in MOVE_VERBS:
            return None
        self.i += 1
        verb = tok.verb
        if verb == "pick":
            self.opt("up")
            if self.at("and") and self.peek(1) and self.peek(1).verb in ("place", "put", "move"):  # type: ignore[union-attr]
                self.i += 2
                verb = "move"
        elif verb == "take":
            if self.opt("away", "off"):
                verb = "unstack"
        elif verb == "carry" and self.at("out"):
            return None
        elif verb == "set" and self.opt("aside"):
            verb = "unstack"
        return verb

    def move_clause(self) -> MoveClause | None:
        verb = self.move_verb()
        if verb is None:
            return None
        clause = MoveClause(verb, [])
        first = self.transfer(verb)
        if first is None:
            return None
        items = [first]
        while True:
            start = self.i
            then = False
            seen = False
            while True:
                if self.take(",", "and"):
                    seen = True
                elif self.take("then") or self.seq("after", "that"):
                    seen = then = True
                else:
                    break
            if not seen:
                break
            if self.at("each") and self.at("to", "onto", "on", "in", "into", k=1):
                self.i += 1
                shared = Transfer(Cubes("each"))
                self.prepositions(shared)
                if shared.dest is None:
                    self.i = start
                    break
                for it in items:
                    if it.dest is None:
                        it.dest = shared.dest
                break
            nxt = self.attempt(lambda: self.transfer(verb))
            if nxt is None:
                self.i = start
                break
            if then:
                clause.order = OrderWord.IN_THAT_ORDER
            items.append(nxt)
        self.distribute(items)
        clause.items = items
        self.move_trail(clause)
        if all(it.dest is None for it in items):
            if verb in PICK_VERBS or verb in UNSTACK_VERBS:
                clause.pick_only = True
        elif verb in PICK_VERBS and verb != "take":
            clause.verb = "move"
        if verb in PUT_VERBS and all(it.cubes.ref is not None for it in items):
            clause.put_only = True
        return clause

    def move_trail(self, clause: MoveClause) -> None:
        while True:
            start = self.i
            self.opt(",")
            if self.order_words(clause):
                continue
            if self.opt("first", "afterward", "afterwards", "immediately", "instead"):
                continue
            self.i = start
            return

    @staticmethod
    def distribute(items: list[Transfer]) -> None:
        """A source or destination written once at the end applies to earlier items without one."""
        for attr in ("dest", "source"):
            later = None
            for it in reversed(items):
                value = getattr(it, attr)
                if value is not None:
                    later = value
                elif later is not None and not (attr == "source" and it.cubes.ref is not None):
                    setattr(it, attr, later)

    def unstack_order_clause(self) -> MoveClause | None:
        """ "perform (reverse) unstacking order: blue stack, green stack, red stack"."""
        if not self.verb("perform", "do", "use", "follow"):
            return None
        self.opt("the", "this", "a")
        self.opt("reverse", "reversed")
        if not self.at("unstacking", "unstack", "removal"):
            return None
        self.i += 1
        self.opt("order", "sequence")
        self.opt(":")
        plates: list[Plate] = []
        while True:
            where = self.place("src")
            if where is None or where.kind != PlaceKind.PLATE or where.plate is None:
                return None
            plates.append(where.plate)
            if not (self.at(",", "then", "and") and self.kind(1) in (Kind.COLOR, Kind.WORD)):
                break
            save = self.i
            while self.take(",", "then", "and"):
                pass
            if self.kind() != Kind.COLOR and not self.at("storage", "the"):
                self.i = save
                break
        items = [
            Transfer(
                Cubes(f"top of {p.value}", count=1, top=True),
                source=Place(PlaceKind.PLATE, plate=p),
            )
            for p in plates
        ]
        return MoveClause("unstack", items, order=OrderWord.IN_THAT_ORDER, pick_only=True)

    def buffer_clause(self) -> MoveClause | None:
        """ "use storage area as (a) temporary buffer for one blue cube and one green cube"."""
        if not self.verb("use"):
            return None
        where = self.place("dst")
        if where is None or not self.take("as"):
            return None
        self.opt("a", "an", "the")
        while self.opt("temporary", "intermediate"):
            pass
        if not (self.noun("buffer", "storage") or self.seq("staging", "area")):
            return None
        if not self.take("for"):
            return None
        clause = self.attempt(lambda: self.items_only("stage"))
        if clause is None:
            return None
        for it in clause.items:
            if it.dest is None:
                it.dest = where
        return clause

    def items_only(self, verb: str) -> MoveClause | None:
        """A list of transfers without a verb (after "for", "by ...ing")."""
        first = self.transfer(verb)
        if first is None:
            return None
        items = [first]
        while True:
            start = self.i
            if not (self.take(",", "and") or self.take("then")):
                break
            while self.take(",", "and", "then"):
                pass
            nxt = self.attempt(lambda: self.transfer(verb))
            if nxt is None:
                self.i = start
                break
            items.append(nxt)
        self.distribute(items)
        clause = MoveClause(verb, items)
        self.move_trail(clause)
        return clause

    def clear_clause(self) -> MoveClause | None:
        """ "clear (only) the blue and red stacks by moving one top cube from each to random surface"."""
        if not self.verb("clear", "empty", "unload"):
            return None
        self.opt("only")
        where = self.place("src")
        if where is None or where.kind not in (PlaceKind.PLATE, PlaceKind.STACKS):
            return None
        plates = where.plates or ((where.plate,) if where.plate else ())
        if self.take("by"):
            inner = self.attempt(self.move_clause)
            if inner is None:
                return None
            inner.each = plates  # type: ignore[assignment]
            return inner
        item = Transfer(Cubes(f"all cubes of {where.describe()}"), source=where)
        self.prepositions(item)
        clause = MoveClause("clear", [item], pick_only=item.dest is None)
        self.move_trail(clause)
        return clause

    # --- sort frame -------------------------------------------------------------------

    def sort_clause(self) -> SortClause | list[Clause] | None:
        start = self.i
        self.opt("fully", "completely")
        clause: SortClause | None = None
        if self.verb(*SORT_VERBS):
            cubes = self.attempt(self.selection) or Cubes("all cubes")
            clause = SortClause(cubes)
        else:
            self.i = start
            if self.verb(*DO_VERBS):
                if self.at("out") and self.t[self.i - 1].verb == "carry":
                    self.i += 1
                if self.at("sorting", "sort") and not self.at("for", "of", k=1) and not self.end():
                    # "finish sorting the remaining cubes"
                    self.i += 1
                    cubes = self.attempt(self.selection) or Cubes("all cubes")
                    clause = SortClause(cubes)
                elif self.noun_sorting():
                    cubes = Cubes("all cubes")
                    if self.take("for", "of"):
                        got = self.attempt(self.selection)
                        if got is None:
                            return None
                        cubes = got
                    clause = SortClause(cubes)
            if clause is None:
                self.i = start
                if self.verb(*BUILD_VERBS, "complete", "finish"):
                    self.opt("the")
                    full = False
                    while self.opt("full", "complete", "all", "three", "3", "color", "sorted"):
                        full = True
                    n = self.number()
                    if n is not None and n != 3:
                        return None
                    self.opt("color")
                    if not (full or n) or not self.take("stacks"):
                        return None
                    if self.take("on"):
                        where = self.place("dst")
                        if where is None or where.kind != PlaceKind.MATCHING:
                            return None
                    clause = SortClause(Cubes("all cubes"))
        if clause is None:
            return None
        self.sort_mods(clause)
        if self.take(":"):
            plan = self.elaboration()
            if plan is None:
                return None
            clause.plan = plan
        return clause

    def sort_mods(self, clause: SortClause) -> None:
        while True:
            start = self.i
            if self.take("by"):
                self.opt("their", "its", "the")
                if self.take("color"):
                    continue
                self.i = start
                return
            if self.seq("according", "to"):
                self.opt("their", "its", "the")
                if self.take("color"):
                    continue
                self.i = start
                return
            if self.take("to", "onto", "on", "into"):
                where = self.place("dst")
                if where is None:
                    self.i = start
                    return
                clause.dest = where
                continue
            if self.take("from"):
                where = self.place("src")
                if where is None or clause.cubes.source is not None:
                    self.i = start
                    return
                clause.cubes = clause.cubes.with_(source=where)
                continue
            if self.opt("first", "again", "afterward", "afterwards"):
                continue
            if self.at("with", "using", "following") and self.attempt(self.constraint_intro):
                plan = self.elaboration()
                if plan is None:
                    self.i = start
                    return
                clause.plan.extend(plan)
                continue
            return

    def intro_clause(self) -> list[Clause] | None:
        """ "force this high-level order: initialize red stack, then complete green stack, ..."."""
        if not self.verb("force", "follow", "use", "respect", "apply", "keep"):
            return None
        if self.attempt(self.constraint_intro) is None:
            return None
        return self.elaboration()

    def constraint_intro(self) -> bool | None:
        """ "with this sequence constraint:", "force this high-level order:"."""
        self.opt("with", "using", "following")
        self.opt("this", "the", "these")
        self.opt("following")
        self.seq("high", "level")
        if not self.take("sequence", "order", "constraint", "constraints", "rule", "rules"):
            return None
        self.opt("constraint", "constraints")
        return True if self.take(":") else None

    def elaboration(self) -> list[Clause] | None:
        """Clauses after a colon, up to the end of the sentence."""
        out: list[Clause] = []
        while True:
            got = self.clause()
            if got is None:
                return None
            out.extend(got)
            start = self.i
            if self.at(".") or self.end():
                return out
            if not self.take(",", ";", "and", "but"):
                return out
            while self.take(",", ";", "and"):
                pass
            if self.end() or self.at("."):
                return out
            if self.attempt(lambda: self.peek_clause()) is None:
                self.i = start
                return out

    def peek_clause(self) -> bool | None:
        start = self.i
        got = self.attempt(self.clause)
        self.i = start
        return True if got is not None else None

    def plate_sort_clause(self) -> list[Clause] | None:
        """ "Complete the blue plane first, then the green plane, and finally the red plane",
        "build the red stack first", "initialize red stack", "complete the green and blue planes"."""
        verb = self.verb(
            "complete", "finish", "build", "fill", "create", "make", "initialize", "start", "begin"
        )
        if verb is None:
            return None
        out: list[Clause] = []
        while True:
            self.opt("the")
            colors = self.color_list()
            if not colors:
                return None
            if not self.plate_noun():
                return None
            if self.at("in", "with") and self.kind(1) != Kind.WORD:
                return None
            if self.seq("in", "order") or self.at(":"):
                return None
            self.opt("first", "second", "third", "last", "next")
            text = " and ".join(c.value for c in colors)
            if verb in ("initialize", "start", "begin"):
                out.append(
                    MoveClause(
                        verb,
                        [
                            Transfer(
                                Cubes(f"one {text} cube", count=1, colors=colors),
                                dest=Place(PlaceKind.MATCHING),
                            )
                        ],
                    )
                )
            else:
                cubes = Cubes(f"{text} cubes", colors=colors)
                if self.seq("with", "the", "remaining|other", "cubes"):
                    cubes = cubes.with_(remaining=True)
                out.append(SortClause(cubes))
            start = self.i
            while self.take(",", "and", "then", "finally", "lastly", "next"):
                pass
            if self.i == start:
                break
            if not (self.at("the") or self.kind() == Kind.COLOR):
                self.i = start
                break
        return out

    def process_clause(self) -> SortClause | None:
        """ "finish all center zone cubes first", "process right-zone cubes", "start with both center red cubes"."""
        verb = self.verb(*PROCESS_VERBS, "start", "begin")
        if verb is None:
            return None
        if verb in ("start", "begin") and not self.take("with"):
            return None
        cubes = self.selection()
        if cubes is None:
            return None
        clause = SortClause(cubes)
        self.sort_mods(clause)
        return clause

    def by_clause(self) -> list[Clause] | None:
        """ "finish by sorting both red cubes to red plane"."""
        if not self.verb("finish", "end", "complete", "start", "begin"):
            return None
        if not self.take("by", "with"):
            return None
        return self.core()

    # --- build frame ------------------------------------------------------------------

    def build_clause(self) -> BuildClause | None:
        verb = self.verb(*BUILD_VERBS)
        if verb is None:
            return None
        count = 1
        if self.opt("a", "an", "the"):
            count = 1
        else:
            n = self.number()
            count = n if n is not None else 1
        size = None
        storage = False
        while True:
            if self.opt("mixed", "temporary", "intermediate", "new", "single", "colored"):
                continue
            if self.seq("build", "only"):
                continue
            if self.kind() == Kind.NUMBER and self.at("cube", k=1):
                size = self.number()
                self.i += 1
                continue
            if self.opt("storage"):
                storage = True
                continue
            break
        if not self.take("stack", "stacks", "tower", "towers", "pile", "piles"):
            return None
        if self.take(":"):
            specs = self.stack_specs()
            if specs is None:
                return None
            if count != len(specs):
                raise GrammarError(
                    f"the instruction announces {count} stack(s) but describes {len(specs)}",
                    self.peek(),
                )
            return BuildClause(specs, count=count)
        spec = self.stack_body(Place(PlaceKind.PLATE, plate=Plate.STORAGE) if storage else None)
        if spec is None:
            return None
        spec.size = size
        specs = [spec]
        while True:
            start = self.i
            if not self.take(",", "and", ";"):
                break
            self.opt("and")
            more = self.attempt(self.stack_item)
            if more is None:
                self.i = start
                break
            specs.append(more)
        self.build_trail()
        return BuildClause(specs, count=count if count > 1 else None)

    def stack_specs(self) -> list[StackSpec] | None:
        specs: list[StackSpec] = []
        while True:
            spec = self.attempt(self.stack_item)
            if spec is None:
                return specs or None
            specs.append(spec)
            start = self.i
            if not self.take(",", ";", "and"):
                break
            while self.take(",", ";", "and"):
                pass
            if not (self.at("one", "the", "another", "a") or self.kind() == Kind.ORDINAL):
                self.i = start
                break
        self.build_trail()
        return specs

    def stack_item(self) -> StackSpec | None:
        """ "first stack on red plane with red then green then blue", "one on green plane in order green, blue"."""
        self.opt("the")
        if self.kind() == Kind.ORDINAL or self.at("one", "another", "a"):
            self.i += 1
        while self.opt("mixed", "temporary"):
            pass
        self.take("stack", "one")
        return self.stack_body(None)

    def stack_body(self, where: Place | None) -> StackSpec | None:
        colors: tuple[Color, ...] = ()
        for _ in range(3):
            if where is None and self.take("on", "onto", "in", "at"):
                got = self.place("dst")
                if got is None or got.kind != PlaceKind.PLATE:
                    return None
                where = got
                continue
            if not colors:
                got_colors = self.stack_order()
                if got_colors:
                    colors = got_colors
                    continue
            break
        if where is None or not colors or where.plate is None:
            return None
        return StackSpec(where, colors)

    def stack_order(self) -> tuple[Color, ...]:
        """ "in order red, green, blue", "in this order from bottom to top: ...", "with red then green"."""
        start = self.i
        reverse = False
        if self.take("with"):
            colors = self.color_list(allow_then=True)
            if colors:
                return colors
            self.i = start
            return ()
        if not self.take("in"):
            return ()
        self.opt("the", "this")
        if not self.take("order", "sequence"):
            self.i = start
            return ()
        for _ in range(2):
            if self.seq("from", "bottom", "to", "top"):
                continue
            if self.seq("from", "top", "to", "bottom"):
                reverse = True
                continue
            if self.seq("bottom", "to", "top"):
                continue
            if self.seq("top", "to", "bottom"):
                reverse = True
                continue
        self.opt(":")
        colors = self.color_list(allow_then=True)
        if not colors:
            self.i = start
            return ()
        if self.seq("from", "bottom", "to", "top") or self.seq("bottom", "to", "top"):
            pass
        elif self.seq("from", "top", "to", "bottom") or self.seq("top", "to", "bottom"):
            reverse = not reverse
        return tuple(reversed(colors)) if reverse else colors

    def build_trail(self) -> None:
        while True:
            start = self.i
            self.opt(",")
            if self.take("using") and self.attempt(self.one_per_color_words):
                continue
            self.i = start
            self.opt(",")
            if self.opt("first"):
                continue
            self.i = start
            return

    # --- notes, orders and patterns ---------------------------------------------------------

    def one_per_color_words(self) -> bool | None:
        """ "(only) one cube per (listed) color (in each stack) (only)" and variants."""
        self.opt("only")
        if not (self.take("one") or self.seq("a", "single")):
            return None
        self.noun("cube")
        if not (self.take("per") or self.seq("of", "each|every")):
            return None
        self.opt("listed")
        if not self.take("color"):
            return None
        self.seq("in", "each", "stack") or self.seq("for", "each", "stack")
        self.opt("only")
        return True

    def note_clause(self) -> NoteClause | None:
        start = self.i
        if self.verb("use"):
            if self.attempt(self.one_per_color_words):
                return NoteClause(NoteKind.ONE_PER_COLOR)
            if self.opt("only") and self.opt("surface") and self.take("cubes", "cube"):
                self.opt("only")
                if self.take("to", "for"):
                    if not self.verb("build", "make", "create"):
                        return None
                    self.opt("both", "all", "the", "each")
                    self.opt("two", "three")
                    if not self.take("stacks", "stack"):
                        return None
                return NoteClause(NoteKind.SURFACE_ONLY)
            return None
        self.i = start
        if self.verb("stop", "end"):
            word = self.t[self.i - 1].verb
            if word == "end":
                self.opt("the")
                if not self.take("plan", "task", "program", "sequence") and not self.opt(
                    "here", "there"
                ):
                    return None
                return NoteClause(NoteKind.STOP)
            if self.take("after"):
                self.opt("the", "that", "this")
                self.opt("final", "last", "mixed")
                if self.take("stack", "stacks"):
                    self.seq("is|are", "built|complete|done")
                elif not self.take("placement", "step", "that", "this", "stacking", "building"):
                    return None
            else:
                self.opt("here", "there", "then")
            return NoteClause(NoteKind.STOP)
        self.i = start
        if self.verb("leave", "keep") and self.attempt(self.leave_rest):
            return NoteClause(NoteKind.STOP)
        self.i = start
        if self.verb("keep"):
            self.opt("the")
            self.opt("final")
            if self.take("count", "counts") and self.opt("correct"):
                return NoteClause(NoteKind.RESTATE)
            return None
        self.i = start
        if self.seq("do", "not") or self.take("don't", "dont", "never"):
            if self.verb("perform", "do"):
                self.opt("any", "an")
                if self.opt("unstacking", "unstack") or self.opt("removal"):
                    self.take("action", "actions", "step", "steps")
                    self.opt("afterward", "afterwards")
                    self.seq("after", "that")
                    return NoteClause(NoteKind.STOP)
                return None
            if self.verb("move", "touch", "unstack"):
                self.opt("any")
                self.opt("the")
                self.opt("other")
                self.take("cube", "cubes")
                if self.take("from"):
                    self.opt("the")
                    self.opt("built", "new", "finished")
                    if not self.take("stack", "stacks"):
                        return None
                self.opt("afterward", "afterwards")
                return NoteClause(NoteKind.STOP)
            return None
        self.i = start
        return self.attempt(self.goal_words)

    def leave_rest(self) -> bool | None:
        """ "(leave) all other cubes untouched", "the other storage cubes in place", "everything else where it is"."""
        self.opt("all", "every", "any")
        self.opt("the")
        if not (self.opt("rest") or self.seq("everything", "else")):
            if not self.opt("other", "remaining"):
                return None
            self.opt("storage", "surface")
            if not self.take("cube", "cubes"):
                return None
        if self.opt("untouched", "unchanged", "alone", "intact") or self.seq("in", "place"):
            return True
        if self.seq("where", "they|it", "are|is"):
            return True
        return None

    def goal_words(self) -> NoteClause | None:
        """ "(still) finishing with two cubes on each (matching) color plane",
        "so that each color plane ends with two cubes"."""
        start = self.i
        self.opt("so")
        self.opt("that")
        self.opt("still")
        if self.verb("finish", "end"):
            if not self.take("with", "up"):
                return None
            self.opt("with")
            n = self.number()
            if n is None or not self.take("cubes", "cube"):
                return None
            if not self.take("on", "in"):
                return None
            if not self.each_color_plate():
                return None
            return NoteClause(NoteKind.GOAL_PER_PLATE, count=n)
        self.i = start
        self.opt("so")
        self.opt("that")
        if not self.each_color_plate():
            return None
        if not self.verb("end", "have", "hold", "finish"):
            return None
        self.opt("up")
        self.opt("with")
        n = self.number()
        if n is None or not self.take("cubes", "cube"):
            return None
        return NoteClause(NoteKind.GOAL_PER_PLATE, count=n)

    def each_color_plate(self) -> bool:
        if not self.opt("each", "every"):
            return False
        self.opt("matching")
        self.opt("color")
        return self.take("plane", "plate", "stack") is not None

    def ensure_clause(self) -> MoveClause | None:
        """ "ensure the first two placements are red to red plane and green to green plane
        (before continuing with the remaining cubes)"."""
        if not (self.verb("ensure") or self.seq("make", "sure")):
            return None
        self.opt("that")
        self.opt("the")
        if not self.take("first"):
            return None
        n = self.number() or 1
        if not self.take("placement", "placements", "moves", "move"):
            return None
        if not self.take("are", "is", "be"):
            return None
        items: list[Transfer] = []
        while True:
            c = self.color()
            if c is None:
                return None
            self.noun("cube")
            item = Transfer(Cubes(c.value, count=1, colors=(c,)))
            self.prepositions(item)
            if item.dest is None:
                return None
            items.append(item)
            if not self.take(",", "and", "then"):
                break
            while self.take(",", "and", "then"):
                pass
        if len(items) != n:
            raise GrammarError(
                f"'the first {n} placements' lists {len(items)} placement(s)", self.peek()
            )
        if self.take("before"):
            if not self.verb("continue", "sort", "move", "place"):
                return None
            self.take("with", "on")
            if self.attempt(self.selection) is None:
                return None
        return MoveClause("place", items, order=OrderWord.IN_THAT_ORDER)

    def move_sel_cubes(self) -> MoveSel | None:
        cubes = self.selection()
        if cubes is None:
            return None
        colors = cubes.colors
        if cubes.exclude:
            colors = tuple(c for c in Color if c not in cubes.exclude)
        return MoveSel(colors=colors, source=cubes.source)

    def placement_sel(self) -> MoveSel | None:
        """ "all green placements", "any blue placement", "the second red placement",
        "the final placement on each color plane", "the blue stack"."""
        start = self.i
        pick, n = PickWord.ALL, None
        self.opt("the")
        if self.opt("all", "any", "every"):
            pass
        tok = self.peek()
        if tok is not None and tok.kind == Kind.ORDINAL:
            self.i += 1
            pick, n = (PickWord.FIRST, None) if tok.value == 1 else (PickWord.NTH, int(tok.value))  # type: ignore[call-overload]
        elif self.opt("final", "last"):
            pick = PickWord.LAST
        colors = self.color_list()
        if self.take("placement", "placements", "move", "moves"):
            dest = None
            if self.take("on", "to", "onto"):
                if self.each_color_plate_place():
                    dest = Place(PlaceKind.EACH, plates=COLOR_PLATES)
                else:
                    dest = self.place("dst")
                    if dest is None:
                        return None
            return MoveSel(colors=colors, dest=dest, pick=pick, n=n)
        self.i = start
        where = self.attempt(lambda: self.place("dst"))
        if where is not None and where.kind in (PlaceKind.PLATE, PlaceKind.STACKS):
            return MoveSel(dest=where)
        return None

    def each_color_plate_place(self) -> bool:
        start = self.i
        if self.each_color_plate():
            return True
        self.i = start
        return False

    def order_clause(self) -> list[Clause] | None:
        start = self.i
        self.opt("always")
        # "use center zone cubes before right zone cubes (whenever both options exist)"
        if self.verb("use", "take", "process", "handle", "sort", "place", "move", "pick"):
            earlier = self.attempt(self.move_sel_cubes)
            if earlier is not None and self.take("before"):
                later = self.attempt(self.move_sel_cubes)
                if later is not None:
                    self.order_hedge()
                    return [OrderClause(earlier, later)]
        self.i = start
        # "prioritize (building) the blue stack before the green stack and the red stack"
        if self.verb("prioritize", "favor"):
            self.opt("building", "completing", "sorting", "filling")
            earlier = self.placement_sel()
            if earlier is None or not self.take("before", "over"):
                return None
            laters = self.placement_list()
            if not laters:
                return None
            return [OrderClause(earlier, later) for later in laters]
        self.i = start
        # "finish all green placements before any blue placement"
        if self.verb("finish", "complete", "do", "make"):
            earlier = self.placement_sel()
            if earlier is None or earlier.dest is not None and earlier.colors == ():
                return None
            if not self.take("before"):
                return None
            later = self.placement_sel()
            if later is None:
                return None
            return [OrderClause(earlier, later)]
        self.i = start
        # "(while) taking at least one cube from the right zone before finishing the final placement on each color plane"
        self.opt("while")
        if self.verb("take", "pick", "move", "use"):
            if not self.seq("at", "least"):
                return None
            if self.number() != 1:
                return None
            self.noun("cube")
            if not self.take("from"):
                return None
            where = self.place("src")
            if where is None or not self.take("before"):
                return None
            if not self.verb("finish", "complete", "make", "do"):
                return None
            later = self.placement_sel()
            if later is None:
                return None
            return [OrderClause(MoveSel(source=where, pick=PickWord.FIRST), later)]
        return None

    def order_hedge(self) -> None:
        for words in (
            ("whenever", "both", "options", "exist"),
            ("whenever", "both", "exist"),
            ("whenever", "possible"),
            ("where", "possible"),
            ("if", "possible"),
            ("when", "possible"),
        ):
            if self.seq(*words):
                return

    def placement_list(self) -> list[MoveSel]:
        out: list[MoveSel] = []
        while True:
            sel = self.attempt(self.placement_sel)
            if sel is None:
                break
            out.append(sel)
            start = self.i
            if not self.take(",", "and", "or"):
                break
            while self.take(",", "and", "or"):
                pass
            if not (self.at("the") or self.kind() in (Kind.COLOR, Kind.ORDINAL)):
                self.i = start
                break
        return out

    def pattern_clause(self) -> PatternClause | None:
        start = self.i
        # "alternate destination planes as much as possible so that two consecutive placements
        # to the same plane are avoided until unavoidable"
        if self.verb("alternate"):
            self.opt("the", "between")
            self.opt("destination", "target")
            if not self.take("plane", "planes", "plates", "destinations", "colors", "stacks"):
                return None
            self.seq("as", "much", "as", "possible") or self.seq("where", "possible") or self.seq(
                "whenever", "possible"
            )
            if self.seq("so", "that"):
                self.opt("no")
                self.opt("two")
                if not self.opt("consecutive"):
                    return None
                self.take("placements", "placement", "moves")
                self.take("to", "on", "onto")
                self.opt("the")
                if not self.seq("same", "plane|plate|destination"):
                    return None
                if self.take("are", "is"):
                    self.verb("avoid")
                else:
                    self.verb("happen")
                if self.take("until", "unless", "when", "where"):
                    self.opt("it", "this")
                    self.take("is")
                    if not self.opt("unavoidable", "necessary"):
                        return None
            return PatternClause(PatternKind.ALTERNATE)
        self.i = start
        # "handle all right-zone cubes consecutively in the middle of the sequence, not at the end"
        if self.verb("handle", "process", "sort", "place", "move", "do", "take"):
            sel = self.attempt(self.move_sel_cubes)
            if sel is None:
                return None
            if not self.opt("consecutively", "together") and not self.seq(
                "one", "after", "another"
            ):
                return None
            kind = PatternKind.CONSECUTIVE
            if self.seq("in", "the", "middle"):
                kind = PatternKind.MIDDLE
                self.seq("of", "the", "sequence|plan")
            if self.at(",", k=0) and self.at("not", k=1):
                self.i += 1
            if self.seq("not", "at", "the", "end|start|beginning"):
                pass
            return PatternClause(kind, sel)
        return None


def parse_clauses(tokens: list[Token]) -> list[Clause]:
    """Parse tokens into clause frames; raises :class:`GrammarError` where no rule fits."""
    return _Parser(tokens).instruction()
