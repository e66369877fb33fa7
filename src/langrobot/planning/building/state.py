"""What the program builder holds while it reads one instruction, declared once.

The builder's rules are split by concept into mixins (moves, expansion, references,
constraints); each mixin reads and writes this state, and
:class:`~langrobot.planning.building.builder.ProgramBuilder` defines it as dataclass
fields. Declaring the attributes here, not in each mixin, keeps one list of them.
"""

from __future__ import annotations

from langrobot.planning.building.protect import Protection
from langrobot.planning.building.terms import Binding
from langrobot.planning.english.frames import Cubes, MoveClause, Place
from langrobot.planning.program import Constraint, CountGoal, Step, Target
from langrobot.planning.program.history import MoveHistory
from langrobot.world.state import WorldState


class BuilderState:
    """The attributes every builder mixin may use (defined by ``ProgramBuilder``)."""

    state: WorldState
    sorting: bool
    steps: list[Step]
    constraints: list[Constraint]
    goals: list[CountGoal]
    bindings: list[Binding]
    pending: MoveClause | None
    last_dest: Place | None
    last_sort: int | None
    last_cubes: Cubes | None
    last_sorting: bool
    marked_last: tuple[int, str] | None
    history: MoveHistory | None
    stopped: str | None
    sort_ids: int
    protections: list[Protection]
    forbidden: str | None
    sorted_said: bool
    stated_step: bool
    topped: tuple[int, Target, str] | None
