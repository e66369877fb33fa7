"""The constraint checker on hand-made transfer sequences: final verdicts and partial pruning."""

from __future__ import annotations

from langrobot.planning.compiling.constraints import ConstraintChecker, Outline, matches
from langrobot.planning.program import (
    AlternateConstraint,
    ContiguousConstraint,
    MoveSet,
    OrderConstraint,
    Pick,
    Position,
    Source,
    StartsWithConstraint,
    constraint_from_dict,
)
from langrobot.world.locations import Color, Location, Plate, Zone, parse_location

R, G, B = Color.RED, Color.GREEN, Color.BLUE


def t(code: str, step: str | None = None, k: int = 1) -> Outline:
    """'r:center>red plane' -> the outline of transfer k (cube id 'red-k')."""
    color, rest = code.split(":")
    src, dst = rest.split(">")
    col = {"r": R, "g": G, "b": B}[color]
    source: Location = parse_location(src)
    return Outline(f"{col.value}-{k}", col, source, parse_location(dst), (step,) if step else ())


def seq(*codes: str) -> list[Outline]:
    return [t(code, k=k) for k, code in enumerate(codes, start=1)]


def check(c, *codes: str) -> tuple[bool, bool]:
    """(no partial violation at any prefix, final verdict ok)."""
    checker = ConstraintChecker([c])
    s = seq(*codes)
    partial_ok = all(checker.partial(s[: k + 1], {}) is None for k in range(len(s)))
    return partial_ok, checker.final(s, {}) is None


SORT_OK = (
    "g:center>green plane",
    "b:center>blue plane",
    "r:center>red plane",
    "r:center>red plane",
)


def test_order_all_before_all():
    c = OrderConstraint((MoveSet(colors=(G,)), MoveSet(colors=(B,))))
    assert check(c, *SORT_OK) == (True, True)
    assert check(c, "b:center>blue plane", "g:center>green plane") == (False, False)


def test_order_with_nth_and_last_selections():
    # all blue before the second red
    c = OrderConstraint((MoveSet(colors=(B,)), MoveSet(colors=(R,), pick=Pick.NTH, n=2)))
    assert check(c, "r:center>red plane", "b:center>blue plane", "r:center>red plane") == (
        True,
        True,
    )
    assert check(c, "r:center>red plane", "r:center>red plane", "b:center>blue plane") == (
        False,
        False,
    )
    # the first right-zone transfer before the last placement on the red plane
    c = OrderConstraint(
        (
            MoveSet(sources=(Source.RIGHT,), pick=Pick.FIRST),
            MoveSet(to=(Plate.RED,), pick=Pick.LAST),
        )
    )
    ok = ("r:center>red plane", "g:right>green plane", "r:center>red plane")
    bad = ("r:center>red plane", "r:center>red plane", "g:right>green plane")
    assert check(c, *ok)[1] and not check(c, *bad)[1]
    # "last" is only known at the end: the partial check does not prune the bad prefix early
    assert check(c, *bad)[0]


def test_order_is_strict_for_a_transfer_in_both_groups():
    c = OrderConstraint(
        (
            MoveSet(sources=(Source.RIGHT,), pick=Pick.FIRST),
            MoveSet(to=(Plate.BLUE,), pick=Pick.LAST),
        )
    )
    verdict = ConstraintChecker([c]).final(seq("b:right>blue plane"), {})
    assert verdict is not None and "in both groups" in verdict.message


def test_order_partial_uses_the_steps_certain_future():
    c = OrderConstraint((MoveSet(colors=(G,)), MoveSet(colors=(B,))))
    checker = ConstraintChecker([c])
    done = seq("b:center>blue plane")
    future = [t("g:right>green plane")]
    assert checker.partial(done, {}) is None
    assert checker.partial(done, {}, future) is not None


def test_starts_with_ordered_and_unordered():
    pats = (MoveSet(colors=(R,), to=(Plate.RED,)), MoveSet(colors=(G,), to=(Plate.GREEN,)))
    ordered = StartsWithConstraint(pats, ordered=True)
    loose = StartsWithConstraint(pats, ordered=False)
    gr = ("g:center>green plane", "r:center>red plane", "b:center>blue plane")
    assert check(ordered, *gr) == (False, False)
    assert check(loose, *gr) == (True, True)
    assert check(loose, "g:center>green plane", "b:center>blue plane") == (False, False)
    too_short = ConstraintChecker([ordered]).final(seq("r:center>red plane"), {})
    assert too_short is not None and "only 1 transfers" in too_short.message


def test_contiguous_positions():
    right = MoveSet(sources=(Source.RIGHT,))
    middle = ContiguousConstraint(right, Position.MIDDLE)
    assert check(
        middle,
        "r:center>red plane",
        "g:right>green plane",
        "b:right>blue plane",
        "r:center>red plane",
    ) == (True, True)
    assert check(middle, "g:right>green plane", "r:center>red plane") == (False, False)
    assert check(middle, "r:center>red plane", "g:right>green plane")[1] is False  # at the end
    broken = ("g:right>green plane", "r:center>red plane", "b:right>blue plane")
    assert check(ContiguousConstraint(right), *broken) == (False, False)
    start = ContiguousConstraint(right, Position.START)
    assert check(start, "g:right>green plane", "b:right>blue plane", "r:center>red plane") == (
        True,
        True,
    )
    assert check(start, "r:center>red plane", "g:right>green plane") == (False, False)
    end = ContiguousConstraint(right, Position.END)
    assert check(end, "r:center>red plane", "g:right>green plane") == (True, True)
    assert check(end, "g:right>green plane", "r:center>red plane") == (False, False)


def test_alternate_counts_repeats_and_relaxes():
    c = AlternateConstraint()
    two = ("r:center>red plane", "r:center>red plane", "g:center>green plane")
    assert check(c, *two) == (False, False)
    assert ConstraintChecker([c], alternate_repeats=1).final(seq(*two), {}) is None
    strict = AlternateConstraint(strict=True)
    assert ConstraintChecker([strict], alternate_repeats=1).final(seq(*two), {}) is not None


def test_within_scopes_positions_to_one_step():
    c = StartsWithConstraint((MoveSet(colors=(B,)),), within="later")
    checker = ConstraintChecker([c])
    s = [
        t("r:center>red plane"),
        t("b:center>blue plane", "later"),
        t("g:center>green plane", "later"),
    ]
    assert checker.final(s, {}) is None
    s2 = [t("b:center>blue plane"), t("g:center>green plane", "later")]
    assert checker.final(s2, {}) is not None


def test_move_set_filters_and_refs():
    o = Outline("green-2", G, Zone.RIGHT, Plate.STORAGE, ("s1",))
    assert matches(
        MoveSet(colors=(G,), sources=(Source.SURFACE,), to=(Plate.STORAGE,), step="s1"), o, {}
    )
    assert not matches(MoveSet(sources=(Source.PLATES,)), o, {})
    assert matches(MoveSet(ref="it"), o, {"it": ("green-2",)})
    assert not matches(MoveSet(ref="it"), o, {"it": ("green-1",)})


def test_violation_messages_name_the_constraint_and_transfers():
    c = constraint_from_dict(
        {"kind": "order", "groups": [{"colors": ["green"]}, {"colors": ["blue"]}]}
    )
    v = ConstraintChecker([c]).final(seq("b:center>blue plane", "g:right>green plane"), {})
    assert v is not None and v.index == 1
    assert v.message.startswith(
        "constraint 1 (order: all green transfers before all blue transfers) is broken"
    )
    assert "green-2 right -> green plane" in v.message
