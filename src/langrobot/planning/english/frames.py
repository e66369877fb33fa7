"""What the grammar makes of an instruction: one frame per clause, before references are resolved.

Frames are the parse, not the task: they say which cubes a clause names, from
where, to where, and with which order words, in the sentence's own terms
("it", "the remaining cubes", "each stack"). :mod:`langrobot.planning.understand`
resolves them against each other and against the scene into a task program.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from enum import StrEnum
from typing import Any

from langrobot.planning.program.goals import GoalOrder
from langrobot.world.locations import Color, Plate, Zone


class PlaceKind(StrEnum):
    """What kind of place a phrase names."""

    PLATE = "plate"
    """One plate (``plate``); as a source, the top of its stack."""
    ZONE = "zone"
    """One surface zone (``zone``)."""
    SURFACE = "surface"
    """Any surface zone ("surface", "the table", "random surface" as a source)."""
    STACKS = "stacks"
    """The red, green and blue plate stacks (``plates`` narrows them: "the blue and red stacks")."""
    EACH = "each"
    """"each (stack)" / "each": one per plate of an antecedent list of stacks."""
    RANDOM = "random"
    """A random free surface spot (destination)."""
    MATCHING = "matching"
    """Each cube's own colour plate (destination: "matching planes", "their planes")."""
    MISMATCHED = "mismatched"
    """A plate of another colour than the cube's own (destination: "a plate of a different
    colour", "the wrong plates", "a plate that is not its own colour"): a goal."""
    ON_CUBE = "on_cube"
    """On top of an exposed cube of ``color`` (destination)."""
    ORIGIN = "origin"
    """Back where the cube came from ("put it back" with no place named)."""
    BUILT = "built"
    """"that mixed stack", "the stack": the stack an earlier clause built (as a source)."""
    REF = "ref"
    """"onto it", "on top of it": where the cube(s) of the latest clause were put (destination)."""
    LAST = "last"
    """"on top" with nothing after it: on the stack the latest clause built or placed onto."""
    ELSEWHERE = "elsewhere"
    """"except the ones in the right zone": anywhere but ``zone`` or ``plate`` (as a source)."""
    UNDER = "under"
    """"the blue cube that was under it": where the latest clause took its cube from (source)."""
    BESIDE = "beside"
    """"the green cube that was next to it": the zone the latest clause took its cube from."""


@dataclass(frozen=True)
class Place:
    """A location phrase."""

    kind: PlaceKind
    """The kind of place."""
    plate: Plate | None = None
    """The plate, for ``PLATE``."""
    zone: Zone | None = None
    """The zone, for ``ZONE``."""
    color: Color | None = None
    """The colour, for ``ON_CUBE``."""
    plates: tuple[Plate, ...] = ()
    """The stacks named, for ``STACKS``/``EACH`` ("all three stacks", "the blue and red stacks")."""
    zones: tuple[Zone, ...] = ()
    """Several zones, for ``ZONE`` ("the left and right zones"; then ``zone`` is None)."""
    definite: bool = False
    """For ``ON_CUBE``: "the red cube" (one cube, which the text must single out), not
    "a red cube" (any exposed red cube)."""

    def describe(self) -> str:
        """A short English name for messages."""
        if self.kind == PlaceKind.PLATE and self.plate is not None:
            return self.plate.value
        if self.kind == PlaceKind.ZONE and self.zone is not None:
            return f"{self.zone.value} zone"
        if self.zones:
            return " and ".join(z.value for z in self.zones) + " zones"
        if self.kind == PlaceKind.ON_CUBE and self.color is not None:
            return f"the {self.color.value} cube"
        if self.plates:
            return " and ".join(p.value for p in self.plates)
        if self.kind == PlaceKind.MISMATCHED:
            return "a plate of another colour"
        return self.kind.value


class RefKind(StrEnum):
    """How a cube phrase points back to cubes named earlier."""

    IT = "it"
    """"it", "the same cube", "that same cube", "it again" (one cube)."""
    THEM = "them"
    """"them", "those cubes", "those storage cubes", "all three", "each picked cube"."""
    COLOR = "color"
    """A bare colour used as a noun ("return blue to blue plane"), or "the green cube" with an antecedent."""
    STACK = "stack"
    """"that mixed stack", "it" after a build: the cubes of the stack built last."""


@dataclass(frozen=True)
class Ref:
    """A back reference."""

    kind: RefKind
    """How it points back."""
    color: Color | None = None
    """For ``COLOR`` (and "the green cube" among "them"): the colour it picks out."""
    count: int | None = None
    """A number the antecedent must have ("those two cubes", "all three", "both")."""
    past: bool = False
    """Points at the cell's move history, not at an earlier clause ("the cubes you moved
    last time", "undo that"): ``IT`` is the latest move, ``THEM`` the latest instruction."""
    recent: bool = False
    """With ``past``, said as the latest ("the cube you just moved", "the last cube you
    moved"): after an earlier clause of the same instruction, that clause's cubes may be
    meant as well, so the builder refuses rather than guess."""
    first: bool = False
    """With ``past`` and ``IT``, said as the first ("the one you moved first"): the first
    move of the latest instruction, read only where the history holds one instruction."""


@dataclass(frozen=True)
class Located:
    """A cube phrase that ends with where its cubes lie ("a red cube in the bottom zone"),
    and those words read again as a transfer's prepositional phrases: after put, place and
    set, where nothing else says where the cubes go, they are where they go."""

    text: str
    """The words of the phrase before the place ("a red cube")."""
    pieces: tuple[tuple[str, int, Any], ...]
    """The prepositional phrases read from where the place starts (those after the phrase
    too), as the pieces of ``transfer_actions``."""
    reading_end: int
    """The token where that reading ends."""
    phrase_end: int
    """The token where the cube phrase ends."""


@dataclass(frozen=True)
class ExceptedAt:
    """An exception that says where its cubes are: "except the green cube in the right
    zone" (the cubes of ``colors`` at ``where`` only)."""

    text: str
    """The exception's words, for messages."""
    colors: tuple[Color, ...]
    where: Place


@dataclass(frozen=True)
class Cubes:
    """A phrase naming cubes: how many, which colours, from where, or a reference."""

    text: str
    """The words of the phrase, for messages."""
    count: int | None = None
    """How many; None means all that match."""
    colors: tuple[Color, ...] = ()
    """Colours it is limited to (empty: any)."""
    exclude: tuple[Color, ...] = ()
    """Colours it excludes ("non-red cubes")."""
    exclude_at: ExceptedAt | None = None
    """An exception that says where its cubes are: "the cubes except the green cube in the
    right zone" read as every cube but the green ones there (its colours are in
    ``exclude`` too, so that the phrase reads as limited; ``colors`` keeps them). The
    builder says it in the task program's terms on the scene, or refuses
    (``building/exceptions.py``)."""
    per_color: bool = False
    """``count`` cubes of each colour in ``colors`` (or of every colour): "one cube of each color"."""
    source: Place | None = None
    """A place written into the phrase ("right-zone cubes", "the storage cubes", "surface cubes")."""
    top: bool = False
    """"top cube": the top of a stack."""
    remaining: bool = False
    """"the remaining cubes", "all cubes not yet sorted", "any cubes still on the surface"."""
    exact: bool = False
    """The count must be every matching cube ("both", "all three"): the scene is checked."""
    ref: Ref | None = None
    """Set when the phrase points back instead of selecting."""
    definite: bool = False
    """Written with "the" (a candidate for a reference when it has no place)."""
    anaphoric: bool = False
    """"the one in the left zone", "the green one": the head noun (and colour, if none is
    written) come from the cube phrase before it."""
    unsorted: bool = False
    """"all cubes not yet sorted": the cubes not on their own plate (a sort's default)."""
    split: tuple[tuple[int, Place | None], ...] = ()
    """A parenthesis splitting the phrase by source: "two green cubes (one from center and one
    from right)" -> ((1, center), (1, right))."""
    place_last: bool = field(default=False, compare=False, repr=False)
    """``source`` is written at the phrase's end ("the blue cube in the center"): after the
    last item of a list it may be where the items before it are too
    (``understand._readings``). How the words were written, not what they mean."""
    located: Located | None = field(default=None, compare=False, repr=False)
    """The phrase's place read again as where its cubes go (how a parse read the words,
    not what they mean: it takes no part in comparing phrases)."""

    def with_(self, **changes: object) -> Cubes:
        """A copy with some fields changed."""
        return replace(self, **changes)


class OrderWord(StrEnum):
    """Order words that qualify a whole clause."""

    IN_THAT_ORDER = "in_that_order"
    """"in that order", "one after another", "respectively" (the order written)."""
    REVERSE = "reverse"
    """"in reverse order" (the reverse of the order the cubes were brought there)."""
    COLORS = "colors"
    """"in order blue, green, red" (by colour)."""


@dataclass
class Transfer:
    """One item of a move-like clause: cubes, and where from / to."""

    cubes: Cubes
    """Which cubes."""
    source: Place | None = None
    """From where ("from the right zone", "from each stack")."""
    dest: Place | None = None
    """To where (None: written later in the sentence, or not at all)."""
    rank: int | None = None
    """"return blue first and red second": the position written for this item."""
    over: Color | None = None
    """"on the blue plane, on top of the green one": the colour of the cube it lands on."""
    shared_source: bool = False
    """The source was written once, after a later item ("one green cube and one blue cube
    from the center"): this item may or may not share it (two readings)."""


@dataclass
class MoveClause:
    """Move cubes (move/place/put/stage/unstack/remove/return/pick ... and place)."""

    verb: str
    """The verb lemma as written (``return`` and ``unstack`` change the defaults)."""
    items: list[Transfer]
    """The items, in the order written."""
    order: OrderWord | None = None
    """An order word qualifying the clause."""
    order_colors: tuple[Color, ...] = ()
    """For ``OrderWord.COLORS``."""
    immediately: bool = False
    """"and immediately move it ...": nothing else may come between."""
    pick_only: bool = False
    """A pick with no destination ("pick it again from random surface", "unstack one cube
    from each stack and place ..."): the next clause must say where the cubes go."""
    put_only: bool = False
    """A put of cubes already picked ("place it back on red plane", "place each picked cube ...")."""
    recap: bool = False
    """Written as "after staging all three, ...": names earlier moves, moves nothing new."""
    each: tuple[Plate, ...] = ()
    """The stacks "each" stands for, when the clause names them ("clear the blue and red stacks by ...")."""
    clears: Place | None = None
    """"clear the right zone: ...": the place must end empty (a goal)."""
    implicit_dest: bool = False
    """No destination written and none can follow: in a sorting instruction, the matching plates."""


@dataclass
class SortClause:
    """Sort cubes onto their colour plates (all of them, or those a phrase names)."""

    cubes: Cubes
    """Which cubes ("all cubes", "the remaining center cubes", "both red cubes")."""
    dest: Place | None = None
    """A destination written ("to matching planes", "to red plane"); must agree with sorting."""
    plan: list[Clause] = field(default_factory=list)
    """Clauses that spell out how the sorting goes ("Sort all cubes by color: place two red ...",
    "..., starting with both center red cubes, then complete ...")."""
    recap: bool = False
    """Written as "after sorting, ..." / "after full sorting, ...": a step only if not done yet."""
    last: bool = False
    """"... but do the greens last": these cubes after all others of the sorting."""
    plate_order: tuple[Color, ...] = ()
    """"sort all cubes by color in the order blue, red, green": plates filled in this order."""
    first: bool = False
    """Written with "first" (", the blue ones first")."""
    elliptic: bool = False
    """Written without a verb (", the blue ones first", ", then green"): only a part of the
    sorting or moving before it."""
    starting: bool = False
    """Written as "starting / beginning with X" after another clause: orders the cubes of
    the step before it and never moves a cube of its own (before a whole sort it is the
    part sorted first)."""
    stack_end: bool = False
    """Written as "X at the bottom" (``first``) or "X on top" (``last``) after a move onto
    one plate: orders that move's cubes, and only where they build one stack."""


@dataclass
class StackSpec:
    """One stack to build."""

    place: Place
    """Where (a plate)."""
    colors: tuple[Color, ...]
    """Bottom -> top."""
    size: int | None = None
    """A size written ("a two-cube stack"); checked against ``colors``."""
    counted: bool = False
    """Written with its own "one"/"a"/"another" ("... and one mixed stack on the blue plane")."""
    plural: tuple[Color, ...] = ()
    """Colours written as plural nouns ("with the reds at the bottom"): every cube of each."""
    source: Place | None = None
    """Where its cubes come from ("using the cubes in the right zone"); None: the surface."""


@dataclass
class BuildClause:
    """Build one or more stacks in a colour order, one cube per listed colour."""

    stacks: list[StackSpec]
    """The stacks, in the order written."""
    count: int | None = None
    """"Build two mixed stacks:" — checked against ``stacks``."""


class NoteKind(StrEnum):
    """Clauses that restate what the plan does anyway, or forbid more."""

    STOP = "stop"
    """"stop", "end the plan", "leave all other cubes untouched", "do not perform any unstacking"."""
    ONE_PER_COLOR = "one_per_color"
    """"use one cube per color only": what building a stack means here."""
    SURFACE_ONLY = "surface_only"
    """"use only surface cubes to build": stacks are built from surface cubes."""
    GOAL_PER_PLATE = "goal_per_plate"
    """"finishing with two cubes on each matching color plane": checked on the result."""
    RESTATE = "restate"
    """"while keeping final counts correct": says what sorting does anyway."""
    SORTED = "sorted"
    """"every cube should end up on the plate of its colour": after a sort, it says what the
    sort does anyway; alone, it is the goal that every cube lies on its own plate."""
    KEEP = "keep"
    """"do not touch the storage stack", "the blue ones stay put": those cubes must not move."""
    NOTHING = "nothing"
    """"do not move any cube", "do not move anything": no cube may move at all (with any
    step that moves one, a contradiction)."""


@dataclass
class NoteClause:
    """A clause that adds a check or forbids further moves; it moves nothing itself."""

    kind: NoteKind
    """Which note."""
    count: int | None = None
    """For ``GOAL_PER_PLATE``."""
    cubes: Cubes | None = None
    """For ``KEEP``: the cubes that stay."""
    place: Place | None = None
    """For ``KEEP``: the place whose cubes stay."""
    text: str = ""
    """The note's words, for messages."""
    on_table: bool = False
    """For ``KEEP`` of cubes: written "leave them on the table", so they must be there."""


class PickWord(StrEnum):
    """Which of the matching placements a phrase means."""

    ALL = "all"
    """"all green placements", "any blue placement", "right-zone cubes"."""
    FIRST = "first"
    """"at least one cube from the right zone" (the first such transfer)."""
    LAST = "last"
    """"the final placement on each plane"."""
    NTH = "nth"
    """"the second red placement" (``n``)."""


@dataclass(frozen=True)
class MoveSel:
    """A phrase naming some of the placements a plan makes (for order constraints)."""

    colors: tuple[Color, ...] = ()
    """Placements of cubes of these colours."""
    source: Place | None = None
    """Placements of cubes taken from here."""
    dest: Place | None = None
    """Placements onto here (``EACH`` with ``plates``: one constraint per plate)."""
    pick: PickWord = PickWord.ALL
    """All of them, or the first, last or n-th."""
    n: int | None = None
    """For ``NTH``."""


@dataclass
class OrderClause:
    """ "X before Y": every placement of ``earlier`` precedes every placement of ``later``."""

    earlier: MoveSel
    """What comes first."""
    later: MoveSel
    """What comes after."""
    per_color: bool = False
    """"for each color take the center cube before the right-zone one": one constraint per colour."""


@dataclass
class DescribeClause:
    """ "The red plane holds the wrong cubes": names cubes for a later "them"; moves nothing."""

    place: Place
    """Where the cubes are."""
    cubes: Cubes
    """Which of the cubes there (``wrong``: those not of the plate's colour)."""
    wrong: bool = False
    """"the wrong cubes": the cubes that are not of the plate's colour."""


class PatternKind(StrEnum):
    """A shape the sequence of placements must have."""

    ALTERNATE = "alternate"
    """"alternate destination planes as much as possible"."""
    MIDDLE = "middle"
    """"handle all right-zone cubes consecutively in the middle of the sequence, not at the end"."""
    CONSECUTIVE = "consecutive"
    """"handle all right-zone cubes consecutively"."""


@dataclass
class PatternClause:
    """A shape of the placement sequence."""

    kind: PatternKind
    """Which shape."""
    moves: MoveSel = field(default_factory=MoveSel)
    """The placements it is about."""


@dataclass
class HeldClause:
    """ "Place the cube you are holding on the storage area", "put down the cube you hold":
    the cube already on the suction cup goes somewhere (program step ``place_held``)."""

    dest: Place | None = None
    """Where (None: "put down" with no place: back where it was picked up)."""


class Composite(StrEnum):
    """Operations made of several picks and places."""

    SWAP_TOPS = "swap_tops"
    """"swap the top cubes of the red plate and the storage area"."""
    REVERSE = "reverse"
    """"reverse the stack on the storage area": the same cubes, the other way up."""
    MOVE_STACK = "move_stack"
    """"move the whole stack from the storage area to the blue plate (keeping its order)"."""
    SWAP_CUBES = "swap_cubes"
    """"swap the green cube in the center with the blue cube in the right zone"."""
    MOVE_STACK_REVERSED = "move_stack_reversed"
    """"... reversing its order", "upside down": each top cube straight onto the other plate."""


@dataclass
class CompositeClause:
    """A composite operation on whole stacks (the builder spells it out in picks and places)."""

    kind: Composite
    """Which operation."""
    plates: tuple[Plate, ...]
    """The plates it works on, as written (two for a swap or a move, one for a reverse)."""
    cubes: tuple[Cubes, ...] = ()
    """For ``SWAP_CUBES``: the two cubes, each with the place it is at."""
    built_before: bool = False
    """ "Move that stack to P" with no stack built before it in the instruction: the stack
    the latest instruction built (from the move history) comes first, before ``plates``."""


class GoalKind(StrEnum):
    """Clauses that state an end state for the goal solver to order."""

    CLEAR = "clear"
    """"clear the red plate one at a time" (a clear with an order; a plain "clear the red
    plate" is a clear frame, which the builder makes a goal when nothing puts its cubes)."""
    SWAP = "swap"
    """"swap the stacks on the red plate and the storage area": each place ends with what
    the other held (by colour; a plate's stack in its order)."""
    ONLY = "only"
    """"make the red plane hold only red cubes": every cube there of these colours."""
    RESTORE = "restore"
    """"restore the starting layout", "put everything back where it was": the layout before
    the oldest move of the cell's history (the start of the cell session)."""
    STACK = "stack"
    """"the green plane should hold red, green and blue from the bottom up": the plate holds
    exactly this stack (``colors``, bottom first)."""
    ONLY_OWN = "only_own"
    """"each plate should hold only cubes of its own colour" (one reading): no colour plate
    holds a cube of another colour."""
    SORTED = "sorted"
    """The same words (the other reading), or "every cube on its own plate": every cube on
    the plate of its colour."""
    PLACED = "placed"
    """"make sure the red cube is on the blue plate", "the red cubes should end up in
    storage": every cube of ``colors`` at the one place (``every`` False: "the red cube",
    the one cube of its colour)."""


@dataclass
class GoalClause:
    """An end state the clause states; the goal solver finds the moves."""

    kind: GoalKind
    """Which end state."""
    places: tuple[Plate | Zone, ...] = ()
    """The places it is about (two for a swap, one for ``ONLY``, none for ``RESTORE``)."""
    colors: tuple[Color, ...] = ()
    """For ``ONLY``: the colours allowed there; for ``STACK``: the stack, bottom first."""
    order: GoalOrder | None = None
    """An order the user states for it ("one at a time", "top cube first")."""
    every: bool = True
    """For ``PLACED``: written in the plural ("the red cubes"); False: "the red cube"."""
    stated: bool = False
    """Said as how the cell should end up ("the storage area should be empty"), not as an
    operation: statements one after the other describe one end state together."""


@dataclass
class SameClause:
    """ "Do the same for the blue cubes": the clause before it again, for these cubes
    (``building.repeat.expand_same`` spells it out before the program is built)."""

    cubes: Cubes


Clause = (
    GoalClause
    | CompositeClause
    | HeldClause
    | MoveClause
    | SortClause
    | BuildClause
    | NoteClause
    | OrderClause
    | PatternClause
    | DescribeClause
    | SameClause
)
"""One clause of an instruction."""
