"""The grammar's rules for notes, order constraints and sequence patterns.

Clauses such as "use one cube per color only", "stop after final placement",
"finish all green placements before any blue placement" and "alternate destination
planes as much as possible": they move nothing themselves.
"""

from __future__ import annotations

from langrobot.planning.frames import (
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
    Transfer,
)
from langrobot.planning.grammar_phrases import GrammarError, PhraseParser
from langrobot.planning.lexicon import Kind
from langrobot.world.locations import COLOR_PLATES, Color


class NoteRules(PhraseParser):
    """Rules for clauses that constrain or restate."""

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
        if self.verb("leave", "keep"):
            keep = self.attempt(self.keep_target)
            if keep is not None and self.expression("left_alone"):
                return keep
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
            verb = self.verb("move", "touch", "unstack")
            if verb:
                keep = self.attempt(self.keep_target)
                if keep is not None:
                    return keep
                if self.take("anything", "everything"):
                    limited = self.opt("else")
                else:
                    self.opt("any")
                    self.opt("the")
                    limited = self.opt("other")
                    self.take("cube", "cubes")
                if self.take("from"):
                    limited = True
                    self.opt("the")
                    self.opt("built", "new", "finished")
                    if not self.take("stack", "stacks"):
                        return None
                limited = self.opt("afterward", "afterwards") or limited
                if limited or verb == "unstack":
                    return NoteClause(NoteKind.STOP)
                # "do not move any cube": every move is forbidden, not only later ones
                words = " ".join(tok.text for tok in self.t[start : self.i])
                return NoteClause(NoteKind.NOTHING, text=words)
            return None
        self.i = start
        if self.seq("and", "nothing", "else") or self.seq("nothing", "else"):
            return NoteClause(NoteKind.STOP)
        stay = self.attempt(self.stay_words)
        if stay is not None:
            return stay
        self.i = start
        if self.attempt(self.sorted_goal):
            return NoteClause(NoteKind.RESTATE)
        return self.attempt(self.goal_words)

    def keep_target(self) -> NoteClause | None:
        """ "(do not touch) the storage stack" / "(do not move) the blue cubes"."""
        where = self.attempt(lambda: self.place("src"))
        if where is not None and where.kind in (PlaceKind.PLATE, PlaceKind.ZONE):
            return NoteClause(NoteKind.KEEP, place=where)
        cubes = self.attempt(self.selection)
        if cubes is not None and (cubes.colors or cubes.exclude) and cubes.ref is None:
            return NoteClause(NoteKind.KEEP, cubes=cubes)
        return None

    def stay_words(self) -> NoteClause | None:
        """ "the blue ones stay put", "the storage stack stays where it is"."""
        cubes = self.attempt(self.selection)
        where = None
        if cubes is None or not (cubes.colors or cubes.exclude):
            cubes = None
            where = self.place("src")
            if where is None or where.kind not in (PlaceKind.PLATE, PlaceKind.ZONE):
                return None
        if not self.verb("stay", "remain", "be"):
            return None
        if not (self.opt("put") or self.expression("left_alone")):
            return None
        return NoteClause(NoteKind.KEEP, cubes=cubes, place=where)

    def sorted_goal(self) -> bool | None:
        """ "every cube ends (up) on the plate of its own colour" / "... on its matching plate",
        "every plate holds only cubes of its own colour"."""
        if not self.opt("every", "each", "all"):
            return None
        if self.take("plate", "plane", "plates", "planes"):
            if not self.verb("hold", "have", "carry", "contain", "get"):
                return None
            self.opt("only")
            if not self.take("cubes"):
                return None
            if not self.seq("of", "its|their"):
                return None
            self.opt("own")
            return True if self.take("color") else None
        self.take("cube", "cubes")
        if not self.verb("end", "finish", "be", "sit", "land"):
            return None
        self.opt("up")
        if not self.take("on", "in"):
            return None
        where = self.place("dst")
        return True if where is not None and where.kind == PlaceKind.MATCHING else None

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
        return True if self.expression("left_alone") else None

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
        per_color = self.seq("for", "each|every", "color")
        self.opt(",")
        self.opt("always")
        # "use center zone cubes before right zone cubes (whenever both options exist)"
        if self.verb("use", "take", "process", "handle", "sort", "place", "move", "pick", "put"):
            earlier = self.attempt(self.move_sel_cubes)
            if earlier is not None:
                self.attempt(self.matching_dest)
            if earlier is not None and self.take("before"):
                later = self.attempt(self.move_sel_cubes) or self.attempt(
                    lambda: self.anything_else(earlier)
                )
                if later is not None:
                    self.order_hedge()
                    return [OrderClause(earlier, later, per_color=per_color)]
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
            if earlier is None:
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
            n = self.number()
            if n is None:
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
            # the n-th cube taken from there comes before that placement
            first = (
                MoveSel(source=where, pick=PickWord.FIRST)
                if n == 1
                else MoveSel(source=where, pick=PickWord.NTH, n=n)
            )
            return [OrderClause(first, later)]
        return None

    def matching_dest(self) -> bool | None:
        """ "(put the reds) on their plate": a sorting destination inside an order clause."""
        if not self.take("on", "onto", "to", "into"):
            return None
        where = self.place("dst")
        return True if where is not None and where.kind == PlaceKind.MATCHING else None

    def anything_else(self, earlier: MoveSel) -> MoveSel | None:
        """ "before anything else" / "before the rest": every other placement."""
        if not (self.seq("anything|everything", "else") or self.seq("the", "rest")):
            return None
        if earlier.colors:
            return MoveSel(colors=tuple(c for c in Color if c not in earlier.colors))
        return MoveSel()

    def order_hedge(self) -> None:
        """ "whenever both options exist", "where possible" (lexicon: ``when_possible``)."""
        self.expression("when_possible")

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

    def no_plate_twice(self) -> bool | None:
        """ "no plate gets two cubes in a row unless it has to"."""
        if not self.take("no"):
            return None
        if not self.take("plate", "plane", "stack", "destination"):
            return None
        if not self.verb("get", "receive", "take", "have"):
            return None
        self.opt("two")
        self.take("cubes", "placements")
        if not self.seq("in", "a", "row") and not self.opt("consecutively"):
            return None
        if self.take("unless", "until"):
            self.opt("it", "this")
            if self.verb("have") and self.take("to"):
                return True
            self.take("is")
            return True if self.opt("unavoidable", "necessary") else None
        return True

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
            so_that = self.i
            if self.seq("so", "that") and self.attempt(self.no_plate_twice):
                return PatternClause(PatternKind.ALTERNATE)
            self.i = so_that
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
