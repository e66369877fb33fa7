"""Cube and transfer selections: which cubes a step works on, which transfers a constraint means."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from langrobot.errors import LangrobotError, choices
from langrobot.planning.program.vocabulary import (
    Pick,
    ProgramError,
    Source,
    drop_empty,
    json_field,
    object_keys,
    parse_colors,
    parse_enum,
    parse_label,
    parse_sources,
)
from langrobot.world.locations import Color, Plate, Zone, parse_location


@dataclass(frozen=True)
class CubeSet:
    """Which cubes a step works on. Empty fields do not restrict."""

    colors: tuple[Color, ...] = json_field(default=(), min_items=1)
    """Only cubes of these colours (empty: any colour)."""
    sources: tuple[Source, ...] = json_field(name="from", default=(), min_items=1)
    """Only cubes resting at one of these sources when taken (JSON ``from``; empty: anywhere)."""
    ref: str | None = None
    """Only the cubes bound to this label by an earlier step."""
    unmoved: bool = False
    """Only cubes that no earlier step of this program moved ("the cubes not yet touched")."""

    def to_dict(self) -> dict[str, Any]:
        out = drop_empty(
            {
                "colors": [c.value for c in self.colors],
                "from": [s.value for s in self.sources],
                "ref": self.ref,
            }
        )
        if self.unmoved:
            out["unmoved"] = True
        return out

    def describe(self) -> str:
        """Short human text: 'green cube from right of 'them''."""
        text = ("/".join(c.value for c in self.colors) + " cube") if self.colors else "cube"
        if self.sources:
            text += " from " + "/".join(s.value for s in self.sources)
        if self.ref:
            text += f" of {self.ref!r}"
        if self.unmoved:
            text += " not yet moved"
        return text

    @classmethod
    def from_dict(cls, data: Any, what: str = "cubes") -> CubeSet:
        data = object_keys(data or {}, {"colors", "from", "ref", "unmoved"}, what)
        return cls(
            colors=parse_colors(data.get("colors"), f"{what}.colors"),
            sources=parse_sources(data.get("from"), f"{what}.from"),
            ref=parse_label(data.get("ref"), f"{what}.ref"),
            unmoved=bool(data.get("unmoved", False)),
        )


@dataclass(frozen=True)
class MoveSet:
    """Which cube transfers a constraint talks about. Empty fields do not restrict."""

    colors: tuple[Color, ...] = json_field(default=(), min_items=1)
    """Transfers of cubes of these colours."""
    sources: tuple[Source, ...] = json_field(name="from", default=(), min_items=1)
    """Transfers that pick from one of these sources (JSON ``from``)."""
    to: tuple[Plate | Zone, ...] = json_field(default=(), min_items=1)
    """Transfers that end at one of these locations (JSON ``to``: plate or zone names)."""
    step: str | None = None
    """Transfers made by the step with this ``id``."""
    ref: str | None = None
    """Transfers of cubes bound to this label (at the end of the program)."""
    pick: Pick = Pick.ALL
    """All matching transfers, or only the first, the last or the n-th."""
    n: int | None = json_field(default=None, minimum=1)
    """For ``pick: nth``: which one (1-based)."""

    def to_dict(self) -> dict[str, Any]:
        out = drop_empty(
            {
                "colors": [c.value for c in self.colors],
                "from": [s.value for s in self.sources],
                "to": [t.value for t in self.to],
                "step": self.step,
                "ref": self.ref,
            }
        )
        if self.pick != Pick.ALL:
            out["pick"] = self.pick.value
        if self.n is not None:
            out["n"] = self.n
        return out

    @classmethod
    def from_dict(cls, data: Any, what: str = "moves") -> MoveSet:
        data = object_keys(data or {}, {"colors", "from", "to", "step", "ref", "pick", "n"}, what)
        to_raw = data.get("to")
        to_items = [] if to_raw is None else [to_raw] if isinstance(to_raw, str) else list(to_raw)
        to: list[Plate | Zone] = []
        for item in to_items:
            try:
                to.append(parse_location(item))
            except LangrobotError:
                raise ProgramError(
                    f"{what}.to: unknown location {item!r}; allowed: "
                    f"{choices([p.value for p in Plate] + [z.value for z in Zone])}"
                ) from None
        pick = parse_enum(Pick, data.get("pick", "all"), f"{what}.pick")
        n = data.get("n")
        if pick == Pick.NTH:
            if isinstance(n, bool) or not isinstance(n, int) or n < 1:
                raise ProgramError(f"{what}: pick 'nth' needs n, a positive integer; got {n!r}")
        elif n is not None:
            raise ProgramError(f"{what}: n is only used with pick 'nth' (pick is {pick.value!r})")
        return cls(
            colors=parse_colors(data.get("colors"), f"{what}.colors"),
            sources=parse_sources(data.get("from"), f"{what}.from"),
            to=tuple(to),
            step=parse_label(data.get("step"), f"{what}.step"),
            ref=parse_label(data.get("ref"), f"{what}.ref"),
            pick=pick,
            n=n,
        )

    def pattern(self) -> str:
        """The move set read as a pattern for one transfer: 'red transfer to red plane'."""
        return self.describe().removeprefix("all ").replace("transfers", "transfer")

    def describe(self) -> str:
        """Short human text: 'transfer no. 2 of the red transfers from center'."""
        parts = []
        if self.colors:
            parts.append("/".join(c.value for c in self.colors))
        parts.append("transfer" if self.pick in (Pick.FIRST, Pick.LAST) else "transfers")
        if self.sources:
            parts.append("from " + "/".join(s.value for s in self.sources))
        if self.to:
            parts.append("to " + "/".join(t.value for t in self.to))
        if self.step:
            parts.append(f"of step {self.step!r}")
        if self.ref:
            parts.append(f"of {self.ref!r}")
        head = {
            Pick.ALL: "all",
            Pick.FIRST: "the first",
            Pick.LAST: "the last",
            Pick.NTH: f"transfer no. {self.n} of the",  # "... of the red transfers"
        }[self.pick]
        return f"{head} {' '.join(parts)}"
