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

from langrobot.planning.clause_actions import finish_move, take_trail_part
from langrobot.planning.english_grammar import english_grammar
from langrobot.planning.frames import (
    Clause,
    Cubes,
    MoveClause,
    OrderWord,
    Place,
    PlaceKind,
    RefKind,
    SortClause,
    Transfer,
)
from langrobot.planning.grammar_build import BuildRules
from langrobot.planning.grammar_phrases import (
    PUT_VERBS,
    UNSTACK_VERBS,
    GrammarError,
)
from langrobot.planning.lexicon import Token

__all__ = ["GrammarError", "PUT_VERBS", "UNSTACK_VERBS", "parse_clauses", "parse_readings"]


class _Parser(BuildRules):
    """Clause rules on top of the phrase and note rules."""

    # --- instruction and clauses --------------------------------------------------------

    def instruction(self) -> list[Clause]:
        """The instruction's clauses; raises :class:`GrammarError` where no rule fits."""
        return english_grammar().run("instruction", self)

    def separators(self) -> bool:
        return english_grammar().run("separators", self) is not None

    def clause(self) -> list[Clause] | None:
        return english_grammar().run("clause", self)

    def fronted_place(self) -> tuple[str, Place] | None:
        return english_grammar().run("fronted_place", self)

    def recap(self) -> list[Clause] | None:
        return english_grammar().run("recap", self)

    def noun_sorting(self) -> bool:
        return english_grammar().run("noun_sorting", self) is not None

    def core(self) -> list[Clause] | None:
        return english_grammar().run("core", self)

    # --- undo frame -------------------------------------------------------------------

    def undo_clause(self) -> MoveClause | None:
        return english_grammar().run("undo_clause", self)

    # --- move frame -------------------------------------------------------------------

    def move_clause(self) -> MoveClause | None:
        """The move frame (``move_items`` of clauses.grammar), then its trail."""
        clause = english_grammar().run("move_items", self)
        if clause is None:
            return None
        self.move_trail(clause)
        return finish_move(clause)

    def wish_clause(self) -> MoveClause | None:
        """ "I would like the green cubes on the storage area": a wish for cubes at a place is
        a request to put them there (``would`` is a filler)."""
        if not self.seq("i", "like"):
            return None
        item = self.transfer("put")
        if item is None or item.dest is None:
            return None
        clause = MoveClause("put", [item])
        self.move_trail(clause)
        return clause

    def move_trail(self, clause: MoveClause) -> None:
        """What follows a move clause's items: order words ("in that order"; then, if no
        item says where it goes, their destination: "unstack it in order blue, green,
        red to random spots"), and the parts of ``move_trail_part`` that fit the clause."""
        while True:
            start = self.i
            self.opt(",")
            if self.order_words(clause):
                if clause.items and all(it.dest is None for it in clause.items):
                    late = Transfer(Cubes(""))
                    self.prepositions(late)
                    for it in clause.items:
                        it.dest = late.dest
                continue
            self.i = start
            part = english_grammar().run("move_trail_part", self)
            if part is None or not take_trail_part(clause, part):
                self.i = start
                return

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
        """ "clear (only) the blue and red stacks by moving one top cube from each to random surface",
        "take apart the stack on the storage plate and put its cubes on the table"."""
        verb = self.verb("clear", "empty", "unload", "unstack")
        if verb is None and self.verb("take") and self.opt("apart"):
            verb = "clear"  # "take apart the tower on P": every cube of it leaves
        if verb is None:
            return None
        self.opt("only")
        where = self.place("src")
        if where is None or where.kind not in (PlaceKind.PLATE, PlaceKind.STACKS, PlaceKind.ZONE):
            return None
        plates = where.plates or ((where.plate,) if where.plate else ())
        if where.kind in (PlaceKind.PLATE, PlaceKind.ZONE) and verb in ("clear", "empty", "unload"):
            if self.take(":"):
                return self.clear_items(where)
            save = self.i
            if self.take(",", "and") and self.verb("put", "place", "move", "send", "bring"):
                # "empty the right zone, putting the green cube on the green plate and ..."
                if self.opt("its", "their") and self.take("cubes", "cube"):
                    item = Transfer(Cubes(f"all cubes of {where.describe()}"), source=where)
                    self.prepositions(item)
                    if item.dest is None:
                        return None
                    return MoveClause("clear", [item], clears=where)
                got = self.attempt(lambda: self.clear_items(where))
                if got is not None:
                    return got
            self.i = save
        if self.take("by"):
            inner = self.attempt(self.move_clause) or self.attempt(self.sort_clause)
            if isinstance(inner, SortClause):
                if inner.cubes.source is not None and inner.cubes.source.kind == PlaceKind.EACH:
                    inner.cubes = inner.cubes.with_(source=where)
                return inner
            if not isinstance(inner, MoveClause):
                return None
            if where.kind == PlaceKind.ZONE or len(plates) == 1:
                for it in inner.items:
                    if it.cubes.source is not None and it.cubes.source.kind == PlaceKind.EACH:
                        it.cubes = it.cubes.with_(source=where)
                    if it.source is not None and it.source.kind == PlaceKind.EACH:
                        it.source = where
            inner.each = plates  # type: ignore[assignment]
            return inner
        if verb == "unstack":
            return None
        item = Transfer(Cubes(f"all cubes of {where.describe()}"), source=where)
        self.prepositions(item)
        if where.kind == PlaceKind.ZONE and item.dest is None:
            return None  # a zone's cubes need somewhere to go
        clears = where if where.kind == PlaceKind.ZONE else None
        clause = MoveClause("clear", [item], pick_only=item.dest is None, clears=clears)
        self.move_trail(clause)
        return clause

    def clear_items(self, where: Place) -> MoveClause | None:
        """ "clear the right zone: the green cube to the green plate and everything else to
        storage": each item from the place cleared, "everything else" (last) the cubes still
        there; in the written order, which markers may restate ("first the blue cube to the
        blue plate, then ...", "first ..., second ..., third ...")."""
        items: list[Transfer] = []
        marks: list[str | None] = []
        while True:
            marks.append(self.list_mark())
            if (
                self.seq("everything", "else")
                or self.seq("all", "the", "rest")
                or self.seq("the", "rest")
                or self.seq("all", "other", "cubes")
                or self.seq("the", "other", "cubes")
                or self.seq("all", "the", "others")
                or self.seq("the", "others")
            ):
                item = Transfer(Cubes("everything else", remaining=True))
                self.prepositions(item)
            else:
                got = self.attempt(lambda: self.transfer("move"))
                if got is None:
                    return None
                item = got
            if item.dest is None and self.verb("go"):
                # "the blue cube goes to the blue plate and the rest to the red plate"
                self.prepositions(item)
            if item.dest is None or (items and items[-1].cubes.text == "everything else"):
                return None  # every item says where it goes; "everything else" comes last
            ref = item.cubes.ref
            if ref is not None and ref.kind == RefKind.COLOR and ref.color is not None:
                # "reds to the red plate": the place's cubes of that colour, not a reference
                plural = item.cubes.text.endswith("s")
                item.cubes = Cubes(
                    item.cubes.text, count=None if plural else 1, colors=(ref.color,)
                )
            elif ref is not None:
                return None
            own = item.source or item.cubes.source
            if own is not None and own != where:
                return None
            item.source, item.cubes = where, item.cubes.with_(source=None)
            items.append(item)
            if not self.take(",", "and", ";"):
                break
            self.opt("and")
        if not self.marks_fit(marks):
            return None
        return MoveClause("move", items, order=OrderWord.IN_THAT_ORDER, clears=where)

    # --- sort frame -------------------------------------------------------------------

    def sort_clause(self) -> SortClause | list[Clause] | None:
        return english_grammar().run("sort_clause", self)


def parse_clauses(tokens: list[Token]) -> list[Clause]:
    """Parse tokens into clause frames; raises :class:`GrammarError` where no rule fits."""
    return _Parser(tokens).instruction()


MAX_FORKS = 4
"""At most this many points of ambiguity are read in their other ways."""


def parse_readings(tokens: list[Token]) -> list[tuple[str, list[Clause]]]:
    """The readings of the tokens, as (description, clause frames): the first parse, then
    one parse for each other alternative of a readings group (``{ ... }`` in a grammar
    file) that matched too. One reading: its description is empty. Raises
    :class:`GrammarError` when the first parse fails; another reading that fails later on
    is no reading."""
    parser = _Parser(tokens)
    clauses = parser.instruction()
    forks = list({f.key: f for f in parser.forks}.values())[:MAX_FORKS]
    readings: list[tuple[str, list[Clause]]] = []
    seen = {repr(clauses)}
    for fork in forks:
        for alternative, description in fork.readings:
            if alternative == fork.chosen:
                continue
            other = _Parser(tokens)
            other.choices = {fork.key: alternative}
            try:
                got = other.instruction()
            except GrammarError:
                continue
            if repr(got) not in seen:
                seen.add(repr(got))
                readings.append((description, got))
    if not readings:
        return [("", clauses)]
    chosen = [d for f in forks for k, d in f.readings if k == f.chosen]
    return [("; ".join(chosen), clauses), *readings]
