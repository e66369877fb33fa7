"""Program building for clauses that state an end state: clear, swap, hold only, restore,
a stack stated bottom to top, every cube on its own plate.

A mixin of :class:`~langrobot.planning.building.builder.ProgramBuilder`. Each clause
becomes one ``goal`` step (docs/goals.md), and the goal solver orders its moves:

- "clear the red plate" (with nothing said of where its cubes go): the plate ends empty;
  its cubes go to free surface zones, and no other place changes;
- "swap the stacks on P and Q": P ends with Q's stack and Q with P's (by colour, a plate's
  stack in its order, a zone's cubes in any order);
- "make P hold only red cubes": every cube left on P is red;
- "the green plane should hold red, green and blue from the bottom up": exactly that stack;
- "make sure the red cube is on the blue plate": every cube of that colour there (as many
  as the cell has; "the red cube" must be its one red cube);
- "every cube should end up on the plate of its colour" (alone, not after a sort): every
  cube on its own colour's plate;
- "restore the starting layout", "put everything back where it was": every place holds
  what it held before the oldest move of the cell's history (the start of the cell
  session), by colour.

Cubes are named by colour: two cubes of one colour are interchangeable, so the solver may
use either.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import replace

from langrobot.planning.building.state import BuilderState
from langrobot.planning.building.terms import refuse
from langrobot.planning.english.frames import GoalClause, GoalKind, MoveClause, PlaceKind
from langrobot.planning.program import GoalStep
from langrobot.planning.program.goals import (
    ColorCountGoal,
    ContentsGoal,
    GoalCondition,
    GoalOrder,
    OnlyColorsGoal,
    SortedGoal,
    StackGoal,
)
from langrobot.world.locations import ALL_LOCATIONS, Color, Location, Plate, Zone
from langrobot.world.state import WorldState


class GoalRules(BuilderState):
    """Goal clauses (mixed into the program builder, which defines the state and ``_add``)."""

    def goal(self, c: GoalClause) -> None:
        """A goal clause -> one goal step."""
        if c.order == GoalOrder.TOP_FIRST and (c.kind == GoalKind.RESTORE or not c.places):
            raise refuse("'top cube first': of which stack? Name the plate whose top goes first")
        if c.order == GoalOrder.TOP_FIRST and not isinstance(c.places[0], Plate):
            raise refuse(
                f"'top cube first': the {c.places[0].value} zone has cubes side by side, "
                "not a stack with a top"
            )
        if c.kind == GoalKind.ONLY:
            conditions: list[GoalCondition] = [OnlyColorsGoal(p, c.colors) for p in c.places]
        elif c.kind == GoalKind.SWAP:
            conditions = self._swapped(*c.places)
        elif c.kind == GoalKind.CLEAR:
            conditions = [ContentsGoal(p, ()) for p in c.places]
        elif c.kind == GoalKind.STACK:
            conditions = [self._stacked(c)]
        elif c.kind == GoalKind.PLACED:
            conditions = self._colours_placed(c)
        elif c.kind == GoalKind.ONLY_OWN:
            conditions = [OnlyColorsGoal(p, (_colour_of(p),)) for p in c.places]
        elif c.kind == GoalKind.SORTED:
            conditions = [SortedGoal()]
        else:
            conditions = self._restored()
        last = self.steps[-1] if self.steps else None
        if c.stated and self.stated_step and isinstance(last, GoalStep) and c.order is None:
            # "the storage area should be empty and the red cubes should be on the red
            # plate": statements in a row describe one end state, so one goal step holds
            # them all (and a contradiction between them is refused, not planned in stages)
            merged = replace(last, conditions=(*last.conditions, *conditions))
            self.steps[-1] = self.protect(merged)
        else:
            self._add(GoalStep(tuple(conditions), order=c.order), None)
        self.drop_kept_counts()
        self.stated_step = c.stated
        self.last_dest = None

    def cleared(self, c: MoveClause) -> bool:
        """A clear clause that nothing after it puts down ("clear the red plate", then a
        clause that is no put): the place ends empty, as a goal step. False when the
        clause is no such clear."""
        if c.verb not in ("clear", "empty", "unload") or len(c.items) != 1:
            return False
        where = c.items[0].source
        if where is None or c.items[0].dest is not None:
            return False
        places: tuple[Plate | Zone, ...] = ()
        if where.kind == PlaceKind.PLATE and where.plate is not None:
            places = (where.plate,)
        elif where.kind == PlaceKind.STACKS:
            places = where.plates
        elif where.kind == PlaceKind.ZONE:
            places = where.zones or ((where.zone,) if where.zone is not None else ())
        if not places:
            return False
        self._add(GoalStep(tuple(ContentsGoal(p, ()) for p in places)), None)
        self.last_dest = None
        return True

    def _swapped(self, first: Plate | Zone, second: Plate | Zone) -> list[GoalCondition]:
        """Each place ends with what the other holds now (written before anything else moves)."""
        if self.steps:
            raise refuse(
                "a swap of whole places is planned from the scene as it is; say it before "
                "the other moves, or in an instruction of its own"
            )
        a, b = self._colors_at(first), self._colors_at(second)
        if _same(first, a, b) and _same(second, b, a):
            raise refuse(
                f"the {first.value} and the {second.value} hold the same cubes: swapping "
                "them changes nothing"
            )
        return [_holds(first, b), _holds(second, a)]

    def _stacked(self, c: GoalClause) -> GoalCondition:
        """One plate holds exactly this stack, bottom first."""
        if len(c.places) != 1:
            raise refuse("a stack stated bottom to top stands on one plate; name one plate")
        where = c.places[0]
        if not isinstance(where, Plate):
            raise refuse(
                f"the {where.value} zone has cubes side by side, not a stack with a bottom "
                "and a top"
            )
        return StackGoal(where, tuple(col.value for col in c.colors))

    def _colours_placed(self, c: GoalClause) -> list[GoalCondition]:
        """Every cube of each colour at the place: as many of that colour there as the cell
        has. "The red cube" must be the cell's one red cube."""
        out: list[GoalCondition] = []
        for col in c.colors:
            total = self.color_total((col,))
            if total == 0:
                raise refuse(f"there is no {col.value} cube in the cell")
            if not c.every and total != 1:
                raise refuse(
                    f"'the {col.value} cube' is ambiguous: the scene has {total} such cubes; "
                    f"say which one (by zone or stack), or say 'the {col.value} cubes'"
                )
            out.append(ColorCountGoal(c.places[0], total, col))
        return out

    def sorted_stated(self) -> None:
        """ "Every cube should end up on the plate of its colour" with no step to restate:
        the goal that every cube lies on its own colour's plate."""
        if self.protections or self.constraints or self.goals:
            raise refuse(
                "'every cube on the plate of its colour' together with other conditions is "
                "not supported as a goal yet; say 'sort the cubes' with them"
            )
        self._add(GoalStep((SortedGoal(),)), None)
        self.last_dest = None

    def _colors_at(self, loc: Plate | Zone) -> tuple[str, ...]:
        return tuple(self.state.color_of(c).value for c in self.state.stack(loc))

    def _restored(self) -> list[GoalCondition]:
        """Every place as it was before the history's first move."""
        moves = self.history.moves if self.history is not None else ()
        start = starting_layout(self.state, moves)
        if not moves and not self.steps:
            raise refuse(
                "no earlier instruction on this cell moved a cube: the cubes are still where "
                "they were at the start"
            )
        return [_holds(loc, colors) for loc, colors in start.items()]  # type: ignore[arg-type]


def _colour_of(plate: Plate | Zone) -> Color:
    """The colour of a colour plate."""
    return Color(plate.value.split()[0])


def _same(loc: Plate | Zone, now: Sequence[str], then: Sequence[str]) -> bool:
    """Whether a place holding ``now`` already holds ``then`` (a plate: in this order)."""
    return list(now) == list(then) if isinstance(loc, Plate) else sorted(now) == sorted(then)


def _holds(loc: Plate | Zone, colors: Sequence[str]) -> GoalCondition:
    """The place holds exactly these colours: a plate's stack in this order (bottom first),
    a zone's cubes in any order; none: it is empty."""
    if isinstance(loc, Plate) and colors:
        return StackGoal(loc, tuple(colors))
    return ContentsGoal(loc, tuple(colors))


def starting_layout(state: WorldState, moves: Sequence[object]) -> dict[Location, list[str]]:
    """The colours at every place before the first of ``moves`` (history moves, oldest
    first), found by undoing them from ``state`` one by one, the latest first.

    A move that cannot be undone (its cube is not where the move put it, or on top there;
    an entry that left a cube in no known place) means that the history does not describe
    this scene: a refusal.
    """
    layout: dict[Location, list[str]] = {loc: list(state.stack(loc)) for loc in ALL_LOCATIONS}
    if state.held is not None and state.held_from is not None:
        layout[state.held_from].append(state.held)  # it was picked from there
    for move in reversed(list(moves)):
        cube, src, dst = move.cube, move.source, move.destination  # type: ignore[attr-defined]
        if src is None or dst is None:
            raise refuse(
                f"the move history says {cube} was once in no known place, so the layout at "
                "the start cannot be worked out from it"
            )
        here = layout.get(dst, [])
        on_top = bool(here) and here[-1] == cube
        if not (on_top if isinstance(dst, Plate) else cube in here):
            raise refuse(
                f"the move history says {cube} was moved to the {dst.value}, but it is not "
                "there now; the history no longer describes this scene (the cell was reset, "
                "or something else moved it), so the starting layout is not known"
            )
        here.remove(cube)
        layout[src].append(cube)
    return {loc: [state.color_of(c).value for c in cubes] for loc, cubes in layout.items()}
