"""The grammar's build frame: stacks in a colour order, bottom -> top.

"Build one mixed stack on red plane in order red, green, blue", "Build two mixed
stacks: first on ... ; second on ...", "Stack cubes on the green plate with blue at the
bottom, red in the middle and green on top", "Stack green on red on the blue plate",
"Build a tower on the storage plate from the bottom up: green, blue, red".
"""

from __future__ import annotations

from langrobot.planning.frames import (
    BuildClause,
    Cubes,
    MoveClause,
    Place,
    PlaceKind,
    StackSpec,
    Transfer,
)
from langrobot.planning.grammar_notes import NoteRules
from langrobot.planning.grammar_phrases import (
    BUILD_VERBS,
    GrammarError,
)
from langrobot.planning.lexicon import Kind
from langrobot.world.locations import COLOR_PLATES, Color, Plate, plate_for

ON_TOP_VERBS = ("put", "place", "set", "stack", "move")
"""Verbs of :meth:`BuildRules.on_top_clause` ("put green on top of red on the blue plate")."""


class BuildRules(NoteRules):
    """Rules of the build frame."""

    # --- build frame ------------------------------------------------------------------

    def build_clause(self) -> BuildClause | MoveClause | None:
        verb = self.verb(*BUILD_VERBS)
        if verb is None:
            return None
        count = 1
        if self.opt("a", "an", "the"):
            count = 1
        else:
            n = self.number()
            count = n if n is not None else 1
        listed = self.kind() == Kind.COLOR
        if verb == "build" and listed:
            # "build red, blue and green on the storage area": the colours bottom -> top
            spec = self.attempt(lambda: self.stack_body(None))
            if spec is not None and len(spec.colors) >= 2:
                return (self.any_order(spec) if listed else None) or self.built(spec)
        if verb == "stack":
            self.opt("the")
            self.opt("cubes")
            spec = self.stack_body(None)
            if spec is None:
                return None
            return (self.any_order(spec) if listed else None) or self.built(spec)
        size = None
        storage = False
        written: tuple[Color, ...] = ()
        every = False
        while True:
            if self.opt("mixed", "temporary", "intermediate", "new", "single", "colored"):
                continue
            if self.kind() == Kind.COLOR and not written:
                # "a red-green-blue stack": the colours bottom -> top as written;
                # "a red stack": one colour alone is every cube of that colour
                save = self.i
                colors: list[Color] = []
                while (c := self.color()) is not None:
                    colors.append(c)
                every = len(colors) == 1 and self.at("stack")
                if len(colors) < 2 and not every:
                    self.i = save
                    return None
                written = tuple(colors)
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
        if not self.take("stack", "stacks"):  # "tower", "pile": lexicon synonyms
            return None
        if self.take("of"):
            # "a tower of three cubes", "a stack of two"
            n = self.number()
            if n is None:
                self.i -= 1
            else:
                size = n
                self.opt("cubes", "cube")
        if size is not None and not written:
            counted = self.attempt(lambda: self.stacks_of_any(count, size))
            if counted is not None:
                return counted
        if self.take(":"):
            specs = self.stack_specs(size)
            if specs is None:
                return None
            if count != len(specs):
                raise GrammarError(
                    f"the instruction announces {count} stack(s) but describes {len(specs)}",
                    self.peek(),
                )
            return BuildClause(specs, count=count)
        where = Place(PlaceKind.PLATE, plate=Plate.STORAGE) if storage else None
        spec = self.stack_body(where, written)
        if spec is None:
            return None
        spec.size = size
        if every:
            spec.plural = written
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
        self.build_trail(specs)
        if count > 1 and (count != len(specs) or any(x.counted for x in specs[1:])):
            # "build two mixed stacks on the red plane in order ...": one stack described;
            # "build two stacks ... and one stack ...": the count is the first item's
            raise GrammarError(
                f"the instruction announces {count} stacks but describes "
                f"{len(specs)} ({'a count for each' if len(specs) > 1 else 'one'})",
                self.peek(),
            )
        return BuildClause(specs, count=count if count > 1 else None)

    def built(self, spec: StackSpec) -> BuildClause:
        self.build_trail([spec])
        return BuildClause([spec])

    def any_order(self, spec: StackSpec) -> MoveClause | None:
        """ "stack red, green and blue on the storage area in any order": one cube of each
        listed colour onto the plate, the order left open (not after a plural colour)."""
        if spec.plural or not self.expression("in_any_order"):
            return None
        items = [
            Transfer(Cubes(f"one {c.value} cube", count=1, colors=(c,)), dest=spec.place)
            for c in spec.colors
        ]
        return MoveClause("stack", items)

    def on_top_clause(self) -> BuildClause | None:
        """One stack named by its parts, top first, or with its top or bottom added:
        "stack green on red on the blue plate", "put blue on top of red on the green plate",
        "put the greens on top of the reds on the red plate", "on the red plate, put a blue
        cube on top of a green cube", "put the red cubes on the green plane with a blue cube
        on top", "on the red plate, stack the blues with a green at the bottom". A part is
        one cube ("green", "a green cube") or every cube of a colour ("the greens", "the
        green cubes"); the place is a plate, written last or fronted ("on the red plate, ...")."""
        where = None
        if self.take("on", "onto"):
            where = self.place("dst")
            if where is None or where.kind != PlaceKind.PLATE or not self.take(","):
                return None
        if self.verb(*ON_TOP_VERBS) is None:
            return None
        first = self.stack_part()
        if first is None:
            return None
        parts = [first]  # top first
        while True:
            if self.seq("on", "top", "of"):
                part = self.stack_part()
                if part is None:
                    return None
                parts.append(part)
                continue
            save = self.i
            if self.take("on", "onto"):
                part = self.attempt(self.stack_part)
                if part is not None:
                    parts.append(part)
                    continue
            self.i = save
            break
        if where is None:
            if not self.take("on", "onto", "in", "at"):
                return None
            where = self.place("dst")
            if where is None or where.kind != PlaceKind.PLATE:
                return None
        if self.take("with"):
            part = self.stack_part()
            if part is None:
                return None
            if self.seq("on", "top") or self.seq("at", "the", "top"):
                parts.insert(0, part)
            elif self.seq("at|on", "the", "bottom"):
                parts.append(part)
            else:
                return None
        if len(parts) < 2:
            return None
        every = [c for c, all_of in parts if all_of]
        if any(sum(1 for c, _ in parts if c == col) > 1 for col in every):
            return None  # "the reds on top of a red": how many is not said
        order = tuple(c for c, _ in reversed(parts))
        return BuildClause([StackSpec(where, order, plural=tuple(every))])

    def stack_part(self) -> tuple[Color, bool] | None:
        """A part of :meth:`on_top_clause`: (colour, every cube of it?). "green", "a green
        cube", "one green": one cube; "the greens", "greens", "the green cubes", "all the
        green cubes": every cube of that colour; not "the green cube" (which one?)."""
        one = self.opt("a", "an", "one")
        quantified = not one and self.opt("all")
        the = not one and self.opt("the")
        tok = self.peek()
        c = self.color()
        if tok is None or c is None:
            return None
        noun = self.peek()
        if noun is not None and noun.noun in ("plane", "stack", "area", "zone"):
            return None  # "the red plate" is a place
        if tok.text.endswith("s"):
            return None if one else (c, True)
        head = self.noun("cube")
        if head is not None and head.plural:
            return (c, True) if the or quantified else None
        if one or not (the or quantified):
            return (c, False)
        return None

    def stack_source(self) -> Place | None:
        """ "using the cubes in the right zone", "from the cubes on the storage plate"."""
        if not self.take("using", "from"):
            return None
        self.opt("the")
        if not self.take("cubes"):
            return None
        if not self.take("in", "on", "at", "from"):
            return None
        where = self.place("src")
        if where is None or where.kind not in (PlaceKind.ZONE, PlaceKind.PLATE, PlaceKind.SURFACE):
            return None
        return where

    def stack_specs(self, size: int | None = None) -> list[StackSpec] | None:
        specs: list[StackSpec] = []
        while True:
            spec = self.attempt(self.stack_item)
            if spec is None and size is not None:
                spec = self.attempt(lambda: self.stack_of_one_color(size))
            if spec is None:
                return specs or None
            specs.append(spec)
            start = self.i
            if not self.take(",", ";", "and"):
                break
            while self.take(",", ";", "and"):
                pass
            if not (
                self.at("one", "the", "another", "a", "then")
                or self.kind() in (Kind.ORDINAL, Kind.COLOR)
            ):
                self.i = start
                break
        self.build_trail()
        return specs

    def stacks_of_any(self, count: int, size: int) -> MoveClause | BuildClause | None:
        """ "build two stacks of two cubes: one on the red plate and one on the blue plate",
        "build one stack of four on the storage area": ``size`` cubes of any colour onto each
        plate (the compiler chooses which); the places also as "on the storage area and the
        red plate", "one on each colour plate", "one per plate except the storage area".
        What each holds may follow: ", each with red at the bottom, green in the middle and
        blue on top" (that stack on each), ", each with one red cube and one blue cube" (those
        cubes, in any order), ", each with cubes of its own colour"."""
        self.opt("each")  # "3 stacks of 2 cubes each"
        self.take(":") or self.take(",")
        places = self.stack_places()
        if not places:
            return None
        source = None
        if self.take("from", "using"):
            self.opt("the")
            self.take("cubes", "cube")
            if self.take("in", "from", "on"):
                pass
            source = self.place("src")
            if source is None:
                return None
        holds = self.attempt(lambda: self.each_holds(size)) if source is None else None
        nxt = self.peek()
        if nxt is not None and nxt.text not in (".", ";"):
            # only when nothing about colours or order follows ("..., red on the bottom")
            ends = nxt.text in (",", "and") and (self.kind(1) == Kind.VERB or self.at("then", k=1))
            if not ends and nxt.text != "then":
                return None
        if len(places) != count:
            raise GrammarError(
                f"the instruction announces {count} stack(s) of {size} but names "
                f"{len(places)} place(s)",
                self.peek(),
            )
        if holds is not None:
            kind, colors = holds
            if kind == "order":
                return BuildClause([StackSpec(where, colors) for where in places], count=count)
            if kind == "own":
                if any(where.plate not in COLOR_PLATES for where in places):
                    return None
                own = {plate_for(c): c for c in Color}
                items = [
                    Transfer(
                        Cubes(f"{size} cubes", count=size, colors=(own[where.plate],)), dest=where
                    )  # type: ignore[index]
                    for where in places
                ]
                return MoveClause("stack", items)
            items = [
                Transfer(Cubes(f"one {c.value} cube", count=1, colors=(c,)), dest=where)
                for where in places
                for c in colors
            ]
            return MoveClause("stack", items)
        items = [
            Transfer(Cubes(f"{size} cubes", count=size, source=source), dest=where)
            for where in places
        ]
        return MoveClause("stack", items)

    def stack_places(self) -> list[Place]:
        """The plates of :meth:`stacks_of_any`, one stack on each."""
        places: list[Place] = []
        if self.seq("one", "on", "each") or self.seq("one", "on", "every"):
            self.opt("color")
            return (
                [Place(PlaceKind.PLATE, plate=p) for p in COLOR_PLATES]
                if self.noun("plane")
                else []
            )
        if self.seq("one", "per") and self.noun("plane"):
            plates = list(Plate)
            if self.take("except", "excluding"):
                where = self.place("src")
                if where is None or where.kind != PlaceKind.PLATE:
                    return []
                plates.remove(where.plate)  # type: ignore[arg-type]
            return [Place(PlaceKind.PLATE, plate=p) for p in plates]
        while True:
            self.opt("and")
            self.opt("one")
            if not (self.take("on", "onto", "in", "at") or places and self.at("the")):
                break
            where = self.place("dst")
            if where is None:
                return []
            if where.kind == PlaceKind.PLATE:
                places.append(where)
            elif where.kind == PlaceKind.STACKS and where.plates:
                places.extend(Place(PlaceKind.PLATE, plate=plate) for plate in where.plates)
            else:
                return []
            save = self.i
            if not self.take(",", "and"):
                break
            if not self.at("one", "on", "and", "the"):
                self.i = save
                break
        return places

    def each_holds(self, size: int) -> tuple[str, tuple[Color, ...]] | None:
        """ ", each with ...": ("order", bottom -> top), ("cubes", colours in any order) or
        ("own", ()) for "cubes of its own colour"; the count must be ``size``."""
        if not (self.seq(",", "each", "with") or self.seq("each", "with")):
            return None
        if (
            self.seq("cubes", "of", "its|their")
            and (self.opt("own") or True)
            and self.take("color")
        ):
            return "own", ()
        positions = self.attempt(self.stack_positions)
        if positions:
            return ("order", positions) if len(positions) == size else None
        colors: list[Color] = []
        while True:
            if not self.opt("one", "a", "an"):
                return None
            c = self.color()
            if c is None:
                return None
            self.noun("cube")
            colors.append(c)
            if not self.take("and", ","):
                break
            self.opt("and")
        return ("cubes", tuple(colors)) if len(colors) == size else None

    def stack_of_one_color(self, size: int) -> StackSpec | None:
        """ "(two stacks of two:) greens on the red plate": ``size`` cubes of one colour."""
        self.opt("the")
        tok = self.peek()
        if tok is None or tok.kind != Kind.COLOR or not tok.text.endswith("s"):
            return None
        self.i += 1
        if not self.take("on", "onto", "in", "at"):
            return None
        where = self.place("dst")
        if where is None or where.kind != PlaceKind.PLATE:
            return None
        return StackSpec(where, (tok.value,) * size, size=size)  # type: ignore[arg-type]

    def stack_item(self) -> StackSpec | None:
        """ "first stack on red plane with red then green then blue", "one on green plane in
        order green, blue", "(then) a red-green one on the storage area"."""
        self.opt("then")
        self.opt("the")
        counted = self.at("one", "another", "a")
        if self.kind() == Kind.ORDINAL or counted:
            self.i += 1
        if counted is False:
            counted = self.opt("a", "an")
        while self.opt("mixed", "temporary"):
            pass
        written: tuple[Color, ...] = ()
        if self.kind() == Kind.COLOR and self.kind(1) == Kind.COLOR:
            # "a red-green one", "a blue-blue one": its colours bottom -> top
            colors: list[Color] = []
            while (c := self.color()) is not None:
                colors.append(c)
            if not self.at("one", "stack"):
                return None
            written = tuple(colors)
        self.take("stack", "one")
        spec = self.stack_body(None, written)
        if spec is not None:
            spec.counted = counted
        return spec

    def stack_body(self, where: Place | None, colors: tuple[Color, ...] = ()) -> StackSpec | None:
        self.plural = ()  # set by stack_order below, for this stack only
        for _ in range(3):
            if colors and where is not None:
                break
            if where is not None and not colors and self.at(","):
                # "on the blue plate, red on the bottom, then green, then blue"
                save = self.i
                self.i += 1
                got = self.attempt(self.stack_positions)
                if got:
                    colors = got
                    continue
                self.i = save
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
        plural, self.plural = getattr(self, "plural", ()), ()
        return StackSpec(where, colors, plural=plural)

    def stack_order(self) -> tuple[Color, ...]:
        """ "in order red, green, blue", "in this order from bottom to top: ...", "with red then green".

        One listed colour is one cube; a plural colour noun ("a stack of blues", "with the
        reds at the bottom") or "of the red cubes" is every cube of that colour:
        :attr:`plural` records it, and the program builder counts them in the scene."""
        start = self.i
        self.every: tuple[Color, ...] = ()
        colors = self._stack_order()
        nouns = tuple(
            tok.value  # type: ignore[misc]
            for k, tok in enumerate(self.t[start : self.i], start)
            if tok.kind == Kind.COLOR
            and tok.text.endswith("s")
            and self.t[k - 1].kind != Kind.NUMBER  # "two reds" are two
        )
        self.plural = self.every + nouns
        return colors

    def _stack_order(self) -> tuple[Color, ...]:
        start = self.i
        reverse = False
        if self.take("with") or self.take(":"):
            # "with red then green", ": red at the bottom, then blue"
            positions = self.attempt(self.stack_positions)
            if positions:
                return positions
            # ": first a red cube, second a blue cube, third a green cube" (placed in turn)
            marked = self.attempt(self.marked_colors)
            if marked:
                return marked
            # ": from the bottom, red, green, blue", ": from the top, blue, green, red"
            end = "bottom" if self.seq("from", "the", "bottom", ",") else None
            end = end or ("top" if self.seq("from", "the", "top", ",") else None)
            if end is not None:
                colors = self.color_list(allow_then=True)
                if len(colors) >= 2:
                    return colors if end == "bottom" else tuple(reversed(colors))
            colors = self.color_list(allow_then=True)
            if colors:
                return colors
            self.i = start
            return ()
        if self.take("of"):
            # "a stack of red, green and blue on the storage plate"; "a stack of the red
            # (and green) cubes": every cube of those colours, bottom -> top as written
            the = self.opt("the")
            colors = self.color_list(allow_then=True)
            if colors and the and not self.t[self.i - 1].text.endswith("s"):
                head = self.noun("cube")
                if head is None or not head.plural:
                    self.i = start
                    return ()
                self.every = colors
                return colors
            if colors:
                return colors
            self.i = start
            return ()
        if self.kind() == Kind.COLOR:
            positions = self.attempt(self.stack_positions)
            if positions:
                return positions
            # "red then green on the green plane"
            colors = self.color_list(allow_then=True)
            if len(colors) >= 2 and self.at("on", "onto", "in", "at"):
                return colors
            self.i = start
            return ()
        if self.seq("from", "the", "bottom", "up") or self.seq("bottom", "up"):
            self.opt(":")
            colors = self.color_list(allow_then=True)
            if colors:
                return colors
            self.i = start
            return ()
        if self.seq("from", "the", "top", "down") or self.seq("top", "down"):
            self.opt(":")
            colors = self.color_list(allow_then=True)
            if colors:
                return tuple(reversed(colors))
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
        # "..., bottom first" / "..., top first": which end the list starts with
        if (
            self.seq("from", "bottom", "to", "top")
            or self.seq("bottom", "to", "top")
            or self.seq(",", "bottom", "first")
        ):
            pass
        elif (
            self.seq("from", "top", "to", "bottom")
            or self.seq("top", "to", "bottom")
            or self.seq(",", "top", "first")
        ):
            reverse = not reverse
        return tuple(reversed(colors)) if reverse else colors

    def stack_positions(self) -> tuple[Color, ...] | None:
        """ "blue at the bottom, red in the middle and green on top",
        "red at the bottom, then green, then blue on top", the ends in either order
        ("the greens at the top and the reds at the bottom"), a count ("green on the bottom
        and two reds above it")."""
        bottom: tuple[Color, ...] = ()
        middle: list[Color] = []
        top: tuple[Color, ...] = ()
        then = False
        begin = sep = self.i
        while True:
            item = self.i
            then = self.opt("then")
            self.opt("the", "a", "an")
            n = self.number()
            tok = self.peek()
            c = self.color()
            place = None
            if c is not None and (n is None or n == 1 or tok and tok.text.endswith("s")):
                self.noun("cube")
                if self.seq("at", "the", "bottom") or self.seq("on", "the", "bottom"):
                    place = "bottom" if not bottom else None
                elif self.seq("in", "the", "middle") or self.seq("in", "between"):
                    place = "middle"
                elif self.seq("on", "top") or self.seq("at", "the", "top"):
                    place = "top" if not top else None
                elif self.seq("above|over", "it|them") or self.seq("on", "top", "of", "it|them"):
                    place = "top" if bottom and not top else None
                elif then and bottom and not top:
                    place = "middle"
            if place is None:
                if item == begin:
                    return None
                self.i = sep  # the list ended before the separator
                break
            got = (c,) * (n or 1)
            if place == "bottom":
                bottom = got  # type: ignore[assignment]
            elif place == "top":
                top = got  # type: ignore[assignment]
            else:
                middle.extend(got)  # type: ignore[arg-type]
            sep = self.i
            if not self.take(",", "and"):
                break
            self.opt("and")
        if not top and then and middle:
            top = (middle.pop(),)  # "..., then green": the last one named is the top
        if not bottom or not top:
            return None
        return (*bottom, *middle, *top)

    def build_trail(self, specs: list[StackSpec] | None = None) -> None:
        """What may follow a stack: "using one cube per colour", "first", "in that order",
        "from the bottom up"; for one stack, where its cubes come from ("using the cubes in
        the right zone", "from the cubes on the storage plate")."""
        while True:
            start = self.i
            self.opt(",")
            if self.take("using") and self.attempt(self.one_per_color_words):
                continue
            self.i = start
            self.opt(",")
            if specs is not None and len(specs) == 1 and specs[0].source is None:
                where = self.attempt(self.stack_source)
                if where is not None:
                    specs[0].source = where
                    continue
            self.i = start
            self.opt(",")
            if self.opt("first"):
                continue
            # "..., in that order", "(listed) from bottom to top": the order as written
            if self.seq("in", "that|this|the", "order") or self.seq("from", "bottom", "to", "top"):
                continue
            if self.seq("from", "the", "bottom", "up") or self.seq("bottom", "to", "top"):
                continue
            self.i = start
            return
