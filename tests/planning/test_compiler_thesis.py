"""The 88 thesis tasks (Appendices 3-6) as hand-written task programs, compiled on the default scene.

Each program is written by hand from the task text (these are test inputs, not
the parser's output). For each one the compiled plan must validate, every
TargetedSearch must select the intended cube, and the predicted final state and
move order must meet the task text. T60 is the one task whose text the world
model cannot meet (see its note): it must be refused with a reason.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import Any

import jsonschema
import pytest

from langrobot.planning.compiling.compiler import CompileResult, compile_program
from langrobot.planning.program import TaskProgram, program_schema
from langrobot.plans.validator import validate_plan
from langrobot.world.effects import apply_step
from langrobot.world.scene import DEFAULT_SCENE
from langrobot.world.state import WorldState

# --- program shorthands (they build the JSON form) ---------------------------------------


def sort(colors=None, frm=None, ref=None, **kw) -> dict[str, Any]:
    cubes = {k: v for k, v in {"colors": colors, "from": frm, "ref": ref}.items() if v}
    return {"op": "sort", **({"cubes": cubes} if cubes else {}), **kw}


def move(to, count=1, colors=None, frm=None, ref=None, **kw) -> dict[str, Any]:
    cubes = {k: v for k, v in {"colors": colors, "from": frm, "ref": ref}.items() if v}
    return {"op": "move", "count": count, "cubes": cubes, "to": to, **kw}


def stack(at, *order, **kw) -> dict[str, Any]:
    return {"op": "stack", "at": at, "order": list(order), **kw}


def unstack(*plates, to="random", **kw) -> dict[str, Any]:
    return {"op": "unstack", "from": list(plates), "to": to, **kw}


def ret(ref, to="matching", **kw) -> dict[str, Any]:
    return {"op": "return", "ref": ref, "to": to, **kw}


def group(*steps, ordered=False, **kw) -> dict[str, Any]:
    return {"op": "group", "steps": list(steps), "ordered": ordered, **kw}


def order(*groups) -> dict[str, Any]:
    return {"kind": "order", "groups": list(groups)}


def prog(*steps, constraints=(), goals=()) -> dict[str, Any]:
    return {"steps": list(steps), "constraints": list(constraints), "goals": list(goals)}


TWO_EACH = [{"at": f"{c} plane", "count": 2, "colors": [c]} for c in ("red", "green", "blue")]
SORTED = {
    "red plane": ["red", "red"],
    "green plane": ["green", "green"],
    "blue plane": ["blue", "blue"],
    "storage area": [],
    "left": [],
    "right": [],
    "top": [],
    "bottom": [],
    "center": [],
}
RP, GP, BP, ST = "red plane", "green plane", "blue plane", "storage area"

# --- views of a result ------------------------------------------------------------------------

Seq = list[tuple[str, str, str]]


def seq(r: CompileResult) -> Seq:
    """(colour, from, to) per transfer."""
    return [(t.color.value, t.source.value, t.destination.value) for t in r.transfers]


def plates(r: CompileResult) -> dict[str, list[str]]:
    f = r.predicted.final()
    return {k: f[k] for k in (RP, GP, BP, ST)}


def surface(r: CompileResult) -> list[str]:
    f = r.predicted.final()
    return sorted(c for z in ("left", "right", "top", "bottom", "center") for c in f[z])


def colors(s: Seq) -> str:
    return "".join(c[0] for c, _, _ in s)


def is_sorted(r: CompileResult) -> bool:
    return r.predicted.final() == SORTED


def first_index(s: Seq, pred: Callable[[tuple[str, str, str]], bool]) -> int:
    return next(i for i, m in enumerate(s) if pred(m))


def last_index(s: Seq, pred: Callable[[tuple[str, str, str]], bool]) -> int:
    return max(i for i, m in enumerate(s) if pred(m))


def sort_phase_ok(s: Seq) -> bool:
    """The first six transfers are the sort: two of each colour onto its plate, from center/right."""
    head = s[:6]
    return sorted(head) == sorted(
        [
            ("blue", "center", BP),
            ("blue", "right", BP),
            ("green", "center", GP),
            ("green", "right", GP),
            ("red", "center", RP),
            ("red", "center", RP),
        ]
    )


def stack_only(r: CompileResult, expected: dict[str, list[str]]) -> bool:
    """Only the listed stacks were built, each cube from the surface, one transfer per cube."""
    p = plates(r)
    want = {k: expected.get(k, []) for k in (RP, GP, BP, ST)}
    n = sum(len(v) for v in expected.values())
    return (
        p == want
        and len(r.transfers) == n
        and all(src in ("center", "right") for _, src, _ in seq(r))
    )


# --- the tasks --------------------------------------------------------------------------------

Check = Callable[[CompileResult], bool]

TASKS: dict[str, tuple[dict[str, Any], Check]] = {
    # ---- C1 colour sorting
    "T01": (
        prog(sort()),
        lambda r: (
            is_sorted(r)
            and sorted(src for c, src, _ in seq(r) if c == "red") == ["center", "center"]
            and sorted(src for c, src, _ in seq(r) if c == "green") == ["center", "right"]
            and sorted(src for c, src, _ in seq(r) if c == "blue") == ["center", "right"]
        ),
    ),
    "T06": (
        prog(sort(frm=["right"]), sort()),
        lambda r: is_sorted(r) and [src for _, src, _ in seq(r)[:2]] == ["right", "right"],
    ),
    "T07": (
        prog(
            sort(),
            constraints=[order({"colors": ["red"]}, {"colors": ["green"]}, {"colors": ["blue"]})],
        ),
        lambda r: is_sorted(r) and colors(seq(r)) == "rrggbb",
    ),
    "T11": (
        prog(sort(), constraints=[order({"from": ["center"]}, {"from": ["right"]})]),
        lambda r: is_sorted(r) and [src for _, src, _ in seq(r)] == ["center"] * 4 + ["right"] * 2,
    ),
    "T12": (
        # a comma list is not an order: the three moves open the sequence in any order
        prog(
            group(move(BP, colors=["blue"]), move(GP, colors=["green"]), move(RP, colors=["red"])),
            sort(),
        ),
        lambda r: is_sorted(r) and sorted(colors(seq(r))[:3]) == ["b", "g", "r"],
    ),
    "T31": (
        prog(sort(), constraints=[order({"from": ["right"]}, {"from": ["center"]})]),
        lambda r: is_sorted(r) and [src for _, src, _ in seq(r)] == ["right"] * 2 + ["center"] * 4,
    ),
    "T32": (
        prog(sort(), constraints=[order({"to": [BP]}, {"to": [GP]}, {"to": [RP]})]),
        lambda r: is_sorted(r) and [d for _, _, d in seq(r)] == [BP, BP, GP, GP, RP, RP],
    ),
    "T33": (
        prog(
            group(move(RP, colors=["red"]), move(GP, colors=["green"]), move(BP, colors=["blue"])),
            sort(),
        ),
        lambda r: is_sorted(r) and sorted(colors(seq(r))[:3]) == ["b", "g", "r"],
    ),
    "T34": (
        prog(sort(frm=["center"]), sort(frm=["right"])),
        lambda r: is_sorted(r) and [src for _, src, _ in seq(r)] == ["center"] * 4 + ["right"] * 2,
    ),
    "T35": (
        prog(sort(), constraints=[order({"to": [RP]}, {"to": [GP]}, {"to": [BP]})]),
        lambda r: is_sorted(r) and [d for _, _, d in seq(r)] == [RP, RP, GP, GP, BP, BP],
    ),
    "T36": (
        prog(move("matching", count="all", frm=["right"]), sort(frm=["center"])),
        lambda r: is_sorted(r) and [src for _, src, _ in seq(r)] == ["right"] * 2 + ["center"] * 4,
    ),
    "T37": (
        prog(sort(), constraints=[order({"colors": ["green", "blue"]}, {"colors": ["red"]})]),
        lambda r: is_sorted(r) and colors(seq(r))[4:] == "rr" and "r" not in colors(seq(r))[:4],
    ),
    "T49": (
        prog(
            sort(), constraints=[order({"from": ["center"]}, {"from": ["right"]})], goals=TWO_EACH
        ),
        lambda r: is_sorted(r) and [src for _, src, _ in seq(r)] == ["center"] * 4 + ["right"] * 2,
    ),
    "T50": (
        prog(sort(), constraints=[order({"to": [BP]}, {"to": [GP, RP]})]),
        lambda r: is_sorted(r) and [d for _, _, d in seq(r)][:2] == [BP, BP],
    ),
    "T51": (
        prog(
            sort(),
            constraints=[
                {
                    "kind": "starts_with",
                    "moves": [{"colors": ["red"]}, {"colors": ["green"]}, {"colors": ["blue"]}],
                    "ordered": False,
                }
            ],
            goals=TWO_EACH,
        ),
        lambda r: is_sorted(r) and sorted(colors(seq(r))[:3]) == ["b", "g", "r"],
    ),
    "T52": (
        prog(
            sort(),
            constraints=[
                order(
                    {"colors": ["green"]},
                    {"colors": ["blue"]},
                    {"colors": ["red"], "pick": "nth", "n": 2},
                )
            ],
        ),
        lambda r: (
            is_sorted(r)
            and last_index(seq(r), lambda m: m[0] == "green")
            < first_index(seq(r), lambda m: m[0] == "blue")
            and last_index(seq(r), lambda m: m[0] == "blue")
            < last_index(seq(r), lambda m: m[0] == "red")
        ),
    ),
    "T53": (
        prog(
            sort(),
            constraints=[
                order({"from": ["right"], "pick": "first"}, {"to": [p], "pick": "last"})
                for p in (RP, GP, BP)
            ],
        ),
        lambda r: (
            is_sorted(r)
            and all(
                first_index(seq(r), lambda m: m[1] == "right")
                < last_index(seq(r), lambda m, p=p: m[2] == p)
                for p in (RP, GP, BP)
            )
        ),
    ),
    "T54": (
        prog(
            sort(),
            constraints=[
                {
                    "kind": "starts_with",
                    "moves": [{"colors": ["red"], "to": [RP]}, {"colors": ["green"], "to": [GP]}],
                    "ordered": False,
                }
            ],
        ),
        lambda r: (
            is_sorted(r) and sorted(m[::2] for m in seq(r)[:2]) == [("green", GP), ("red", RP)]
        ),
    ),
    "T55": (
        prog(
            sort(),
            constraints=[
                {
                    "kind": "starts_with",
                    "moves": [
                        {"colors": ["red"], "from": ["center"]},
                        {"colors": ["red"], "from": ["center"]},
                    ],
                }
            ],
        ),
        lambda r: is_sorted(r) and seq(r)[:2] == [("red", "center", RP)] * 2,
    ),
    "T56": (
        prog(
            sort(),
            constraints=[
                {"kind": "contiguous", "moves": {"from": ["right"]}, "position": "middle"}
            ],
        ),
        lambda r: (
            is_sorted(r)
            and (srcs := [src for _, src, _ in seq(r)])[0] != "right"
            and srcs[-1] != "right"
            and "".join(s[0] for s in srcs).count("rr") == 1
        ),
    ),
    "T57": (
        prog(
            sort(),
            constraints=[
                order(
                    {"colors": ["red"], "pick": "first"},
                    {"colors": ["green"]},
                    {"colors": ["blue"]},
                    {"colors": ["red"], "pick": "nth", "n": 2},
                )
            ],
        ),
        lambda r: is_sorted(r) and colors(seq(r)) == "rggbbr",
    ),
    "T58": (
        prog(sort(), constraints=[{"kind": "alternate"}]),
        lambda r: (
            is_sorted(r) and all(a[2] != b[2] for a, b in zip(seq(r), seq(r)[1:], strict=False))
        ),
    ),
    # ---- C2 sort + stack manipulation
    "T02": (
        prog(sort(), unstack(RP, GP, BP)),
        lambda r: (
            sort_phase_ok(seq(r))
            and plates(r) == {RP: ["red"], GP: ["green"], BP: ["blue"], ST: []}
            and surface(r) == ["blue", "green", "red"]
            and [src for _, src, _ in seq(r)[6:]] == [RP, GP, BP]
        ),
    ),
    "T03": (
        prog(sort(), unstack(RP, to=GP)),
        lambda r: (
            sort_phase_ok(seq(r))
            and plates(r)
            == {RP: ["red"], GP: ["green", "green", "red"], BP: ["blue", "blue"], ST: []}
        ),
    ),
    "T08": (
        prog(sort(), move("random", colors=["green"], frm=[GP], bind="it"), ret("it", to=GP)),
        lambda r: (
            is_sorted(r)
            and len(r.transfers) == 8
            and r.transfers[6].cube == r.transfers[7].cube
            and seq(r)[6][1] == GP
            and seq(r)[7][2] == GP
        ),
    ),
    "T09": (
        prog(sort(), unstack(BP, RP, colors=["blue", "red"])),
        lambda r: (
            sort_phase_ok(seq(r))
            and [(c, src) for c, src, _ in seq(r)[6:]] == [("blue", BP), ("red", RP)]
            and surface(r) == ["blue", "red"]
        ),
    ),
    "T13": (
        prog(sort(), unstack(RP, GP, BP)),
        lambda r: (
            sort_phase_ok(seq(r))
            and plates(r) == {RP: ["red"], GP: ["green"], BP: ["blue"], ST: []}
        ),
    ),
    "T14": (
        prog(sort(), unstack(BP, GP, RP)),
        lambda r: (
            sort_phase_ok(seq(r))
            and [src for _, src, _ in seq(r)[6:]] == [BP, GP, RP]
            and len(surface(r)) == 3
        ),
    ),
    "T15": (
        # "one cube from each stack to red plane in order green, blue, red": the red stack's top
        # is by then the blue cube just placed; taking it and placing it back is the literal reading
        prog(sort(), unstack(GP, BP, RP, to=RP)),
        lambda r: (
            sort_phase_ok(seq(r))
            and [src for _, src, _ in seq(r)[6:]] == [GP, BP, RP]
            and plates(r)
            == {RP: ["red", "red", "green", "blue"], GP: ["green"], BP: ["blue"], ST: []}
        ),
    ),
    "T16": (
        prog(sort(), unstack(RP, to=ST, colors=["red"])),
        lambda r: (
            sort_phase_ok(seq(r))
            and plates(r) == {RP: ["red"], GP: ["green"] * 2, BP: ["blue"] * 2, ST: ["red"]}
        ),
    ),
    "T20": (
        prog(sort(), unstack(BP, to=ST, colors=["blue"], bind="it"), move(RP, ref="it")),
        lambda r: (
            sort_phase_ok(seq(r))
            and seq(r)[6:] == [("blue", BP, ST), ("blue", ST, RP)]
            and r.transfers[6].cube == r.transfers[7].cube
            and plates(r) == {RP: ["red", "red", "blue"], GP: ["green"] * 2, BP: ["blue"], ST: []}
        ),
    ),
    "T23": (
        prog(sort(), unstack(BP, GP, RP, to=ST)),
        lambda r: sort_phase_ok(seq(r)) and plates(r)[ST] == ["blue", "green", "red"],
    ),
    "T26": (
        prog(sort(), unstack(GP, to=ST, colors=["green"], bind="it"), ret("it")),
        lambda r: is_sorted(r) and seq(r)[6:] == [("green", GP, ST), ("green", ST, GP)],
    ),
    "T29": (
        prog(
            sort(),
            unstack(RP, to=ST, colors=["red"], bind="r"),
            unstack(BP, to=ST, colors=["blue"], bind="b"),
            ret("b"),
            ret("r"),
        ),
        lambda r: (
            is_sorted(r)
            and seq(r)[6:] == [("red", RP, ST), ("blue", BP, ST), ("blue", ST, BP), ("red", ST, RP)]
        ),
    ),
    "T59": (
        prog(sort(), unstack(BP, GP, colors=["blue", "green"])),
        lambda r: (
            sort_phase_ok(seq(r))
            and [(c, src) for c, src, _ in seq(r)[6:]] == [("blue", BP), ("green", GP)]
            and surface(r) == ["blue", "green"]
        ),
    ),
    "T61": (
        prog(sort(), unstack(RP, GP, BP)),
        lambda r: (
            sort_phase_ok(seq(r))
            and colors(seq(r)[6:]) == "rgb"
            and surface(r) == ["blue", "green", "red"]
        ),
    ),
    "T62": (
        prog(sort(), unstack(GP, to=ST, colors=["green"], bind="it"), ret("it")),
        lambda r: (
            is_sorted(r)
            and seq(r)[6:] == [("green", GP, ST), ("green", ST, GP)]
            and r.transfers[6].cube == r.transfers[7].cube
        ),
    ),
    "T63": (
        prog(sort(), unstack(BP, RP)),
        lambda r: (
            sort_phase_ok(seq(r))
            and plates(r) == {RP: ["red"], GP: ["green"] * 2, BP: ["blue"], ST: []}
        ),
    ),
    "T64": (
        prog(
            sort(), unstack(RP, to=ST, bind="r"), unstack(BP, to=ST, bind="b"), ret("b"), ret("r")
        ),
        lambda r: (
            is_sorted(r)
            and [(c, d) for c, _, d in seq(r)[6:]]
            == [("red", ST), ("blue", ST), ("blue", BP), ("red", RP)]
        ),
    ),
    "T65": (
        prog(sort(), unstack(BP, GP, RP, to=RP)),
        lambda r: (
            sort_phase_ok(seq(r))
            and [src for _, src, _ in seq(r)[6:]] == [BP, GP, RP]
            and plates(r)
            == {RP: ["red", "red", "blue", "green"], GP: ["green"], BP: ["blue"], ST: []}
        ),
    ),
    "T66": (
        prog(sort(), unstack(RP, colors=["red"], bind="it"), move(RP, ref="it")),
        lambda r: (
            is_sorted(r)
            and seq(r)[6][1:] == (RP, seq(r)[7][1])
            and seq(r)[7][2] == RP
            and r.transfers[6].cube == r.transfers[7].cube
        ),
    ),
    "T67": (
        prog(
            sort(),
            unstack(GP, BP, to=ST, colors=["green", "blue"], bind="both"),
            ret("both", order="reverse"),
        ),
        lambda r: (
            is_sorted(r)
            and [(c, d) for c, _, d in seq(r)[6:]]
            == [("green", ST), ("blue", ST), ("blue", BP), ("green", GP)]
        ),
    ),
    "T68": (
        prog(sort(), group(unstack(GP), unstack(RP), bind="both"), ret("both", colors=["green"])),
        lambda r: (
            sort_phase_ok(seq(r))
            and plates(r) == {RP: ["red"], GP: ["green"] * 2, BP: ["blue"] * 2, ST: []}
            and surface(r) == ["red"]
            and seq(r)[-1][::2] == ("green", GP)
        ),
    ),
    # ---- C3 mixed-stack construction
    "T04": (
        prog(stack(RP, "red", "green", "blue")),
        lambda r: stack_only(r, {RP: ["red", "green", "blue"]}),
    ),
    "T05": (
        prog(stack(RP, "red", "green", "blue"), stack(BP, "red", "green", "blue")),
        lambda r: stack_only(r, {RP: ["red", "green", "blue"], BP: ["red", "green", "blue"]}),
    ),
    "T17": (
        prog(stack(ST, "red", "blue", "green")),
        lambda r: stack_only(r, {ST: ["red", "blue", "green"]}),
    ),
    "T19": (
        prog(
            stack(ST, "green", "blue", bind="st"),
            ret("st", colors=["blue"]),
            ret("st", colors=["green"]),
        ),
        lambda r: (
            plates(r) == {RP: [], GP: ["green"], BP: ["blue"], ST: []}
            and [(c, d) for c, _, d in seq(r)]
            == [("green", ST), ("blue", ST), ("blue", BP), ("green", GP)]
            and len(surface(r)) == 4
        ),
    ),
    "T22": (
        prog(stack(GP, "green", "red", "blue")),
        lambda r: stack_only(r, {GP: ["green", "red", "blue"]}),
    ),
    "T27": (
        prog(stack(ST, "blue", "green", "red"), unstack(ST, to=RP, colors=["red"])),
        lambda r: (
            plates(r) == {RP: ["red"], GP: [], BP: [], ST: ["blue", "green"]}
            and len(r.transfers) == 4
        ),
    ),
    "T38": (
        prog(stack(BP, "blue", "red", "green")),
        lambda r: stack_only(r, {BP: ["blue", "red", "green"]}),
    ),
    "T39": (
        prog(stack(ST, "green", "red", "blue")),
        lambda r: stack_only(r, {ST: ["green", "red", "blue"]}),
    ),
    "T40": (
        prog(stack(ST, "red", "blue", "green"), stack(GP, "green", "blue")),
        lambda r: stack_only(r, {ST: ["red", "blue", "green"], GP: ["green", "blue"]}),
    ),
    "T41": (
        prog(stack(BP, "red", "green", "blue")),
        lambda r: stack_only(r, {BP: ["red", "green", "blue"]}),
    ),
    "T42": (prog(stack(ST, "blue", "green")), lambda r: stack_only(r, {ST: ["blue", "green"]})),
    "T43": (
        prog(stack(RP, "green", "blue", "red")),
        lambda r: stack_only(r, {RP: ["green", "blue", "red"]}),
    ),
    "T69": (
        prog(stack(RP, "blue", "green", "red")),
        lambda r: stack_only(r, {RP: ["blue", "green", "red"]}),
    ),
    "T70": (
        prog(stack(ST, "red", "green", "blue")),
        lambda r: stack_only(r, {ST: ["red", "green", "blue"]}),
    ),
    "T71": (
        prog(stack(BP, "green", "red", "blue")),
        lambda r: stack_only(r, {BP: ["green", "red", "blue"]}),
    ),
    "T72": (
        prog(stack(RP, "red", "blue", "green"), stack(ST, "green", "blue")),
        lambda r: stack_only(r, {RP: ["red", "blue", "green"], ST: ["green", "blue"]}),
    ),
    "T73": (prog(stack(ST, "blue", "red")), lambda r: stack_only(r, {ST: ["blue", "red"]})),
    "T74": (
        prog(stack(GP, "blue", "green", "red")),
        lambda r: stack_only(r, {GP: ["blue", "green", "red"]}),
    ),
    "T75": (
        prog(stack(ST, "green", "blue", "red")),
        lambda r: stack_only(r, {ST: ["green", "blue", "red"]}),
    ),
    "T76": (
        prog(stack(BP, "blue", "red"), stack(GP, "green", "blue")),
        lambda r: stack_only(r, {BP: ["blue", "red"], GP: ["green", "blue"]}),
    ),
    "T77": (
        prog(stack(RP, "red", "green", "blue")),
        lambda r: stack_only(r, {RP: ["red", "green", "blue"]}),
    ),
    "T78": (
        prog(stack(ST, "blue", "green", "red"), stack(BP, "red", "blue")),
        lambda r: stack_only(r, {ST: ["blue", "green", "red"], BP: ["red", "blue"]}),
    ),
    # ---- C4 storage-mediated
    "T10": (
        prog(stack(ST, "blue", "red", "green", bind="st"), ret("st")),
        lambda r: (
            [(c, d) for c, _, d in seq(r)]
            == [("blue", ST), ("red", ST), ("green", ST), ("green", GP), ("red", RP), ("blue", BP)]
            and plates(r) == {RP: ["red"], GP: ["green"], BP: ["blue"], ST: []}
        ),
    ),
    "T18": (
        prog(move(ST, count="all", frm=["right"], bind="them"), ret("them"), sort(frm=["center"])),
        lambda r: (
            is_sorted(r)
            and [(src, d) for _, src, d in seq(r)[:2]] == [("right", ST)] * 2
            and [src for _, src, _ in seq(r)[2:4]] == [ST, ST]
        ),
    ),
    "T21": (
        prog(
            group(move(ST, colors=["red"]), move(ST, colors=["green"]), ordered=True, bind="them"),
            ret("them"),
            sort(),
        ),
        lambda r: (
            is_sorted(r)
            and [(c, d) for c, _, d in seq(r)[:4]]
            == [("red", ST), ("green", ST), ("green", GP), ("red", RP)]
        ),
    ),
    "T24": (
        prog(
            stack(ST, "red", "green", "blue"), unstack(ST, count=3, colors=["blue", "green", "red"])
        ),
        lambda r: (
            colors(seq(r)[3:]) == "bgr"
            and all(src == ST for _, src, _ in seq(r)[3:])
            and len(surface(r)) == 6
        ),
    ),
    "T25": (
        prog(move(ST, count="all", frm=["right"], bind="them"), ret("them"), sort(frm=["center"])),
        lambda r: (
            is_sorted(r)
            and [d for _, _, d in seq(r)[:2]] == [ST, ST]
            and [src for _, src, _ in seq(r)[4:]] == ["center"] * 4
        ),
    ),
    "T28": (
        prog(
            group(
                move(ST, colors=["blue"], frm=["center"]),
                move(ST, colors=["green"], frm=["right"]),
                move(ST, colors=["red"], frm=["center"]),
                ordered=True,
                bind="them",
            ),
            ret("them", order="reverse"),
        ),
        lambda r: (
            seq(r)
            == [
                ("blue", "center", ST),
                ("green", "right", ST),
                ("red", "center", ST),
                ("red", ST, RP),
                ("green", ST, GP),
                ("blue", ST, BP),
            ]
        ),
    ),
    "T30": (
        prog(
            stack(ST, "green", "blue", bind="st"),
            ret("st", colors=["blue"]),
            ret("st", colors=["green"]),
            sort(),
        ),
        lambda r: (
            is_sorted(r)
            and [(c, d) for c, _, d in seq(r)[:4]]
            == [("green", ST), ("blue", ST), ("blue", BP), ("green", GP)]
        ),
    ),
    "T44": (
        prog(
            move(ST, colors=["red"], frm=["center"], bind="r"),
            move(ST, colors=["blue"], frm=["right"], bind="b"),
            ret("b"),
            ret("r"),
            sort(),
        ),
        lambda r: (
            is_sorted(r)
            and seq(r)[:4]
            == [("red", "center", ST), ("blue", "right", ST), ("blue", ST, BP), ("red", ST, RP)]
        ),
    ),
    "T45": (
        prog(
            group(
                move(ST, colors=["green"], frm=["center"]),
                move(ST, colors=["blue"], frm=["center"]),
                bind="them",
            ),
            ret("them"),
            sort(),
        ),
        lambda r: (
            is_sorted(r)
            and sorted(seq(r)[:2]) == [("blue", "center", ST), ("green", "center", ST)]
            and [src for _, src, _ in seq(r)[2:4]] == [ST, ST]
        ),
    ),
    "T46": (
        prog(
            stack(ST, "red", "green", bind="st"),
            ret("st", colors=["green"]),
            ret("st", colors=["red"]),
            sort(),
        ),
        lambda r: (
            is_sorted(r)
            and [(c, d) for c, _, d in seq(r)[:4]]
            == [("red", ST), ("green", ST), ("green", GP), ("red", RP)]
        ),
    ),
    "T47": (
        prog(
            move(ST, count=2, colors=["blue"], bind="them"),
            move(BP, count="all", ref="them"),
            sort(colors=["red", "green"]),
        ),
        lambda r: (
            is_sorted(r)
            and [(c, d) for c, _, d in seq(r)[:4]]
            == [("blue", ST), ("blue", ST), ("blue", BP), ("blue", BP)]
        ),
    ),
    "T48": (
        prog(
            group(move(ST, colors=["red"]), move(ST, colors=["green"]), ordered=True, bind="them"),
            ret("them", order="reverse"),
            sort(),
        ),
        lambda r: (
            is_sorted(r)
            and [(c, d) for c, _, d in seq(r)[:4]]
            == [("red", ST), ("green", ST), ("green", GP), ("red", RP)]
        ),
    ),
    "T79": (
        prog(
            group(move(ST, colors=["red"]), move(ST, colors=["blue"]), bind="them"),
            group(ret("them", colors=["red"]), ret("them", colors=["blue"])),
            sort(),
        ),
        lambda r: (
            is_sorted(r)
            and [(c, d) for c, _, d in seq(r)[:4]]
            == [("red", ST), ("blue", ST), ("blue", BP), ("red", RP)]
        ),
    ),
    "T80": (
        prog(
            group(
                move(ST, colors=["green"], frm=["center"]),
                move(ST, colors=["blue"], frm=["right"]),
                ordered=True,
                bind="them",
            ),
            ret("them", order="reverse"),
            sort(),
        ),
        lambda r: (
            is_sorted(r)
            and seq(r)[:4]
            == [("green", "center", ST), ("blue", "right", ST), ("blue", ST, BP), ("green", ST, GP)]
        ),
    ),
    "T81": (
        prog(move(ST, count="all", frm=["right"], bind="them"), ret("them"), sort(frm=["center"])),
        lambda r: (
            is_sorted(r)
            and [(src, d) for _, src, d in seq(r)[:2]] == [("right", ST)] * 2
            and [src for _, src, _ in seq(r)[4:]] == ["center"] * 4
        ),
    ),
    "T82": (
        prog(
            group(
                move(ST, colors=["red"]),
                move(ST, colors=["green"]),
                move(ST, colors=["blue"]),
                ordered=True,
                bind="them",
            ),
            ret("them", colors=["blue"]),
            ret("them", colors=["green"]),
            ret("them", colors=["red"]),
        ),
        lambda r: (
            [(c, d) for c, _, d in seq(r)]
            == [("red", ST), ("green", ST), ("blue", ST), ("blue", BP), ("green", GP), ("red", RP)]
        ),
    ),
    "T83": (
        prog(
            move(ST, colors=["blue"], bind="b"),
            move(BP, ref="b"),
            move(ST, colors=["green"], bind="g"),
            move(GP, ref="g"),
            sort(),
        ),
        lambda r: (
            is_sorted(r)
            and [(c, d) for c, _, d in seq(r)[:4]]
            == [("blue", ST), ("blue", BP), ("green", ST), ("green", GP)]
        ),
    ),
    "T84": (
        prog(
            group(move(ST, colors=["red"]), move(ST, colors=["green"]), bind="them"),
            ret("them", colors=["green"]),
            ret("them", colors=["red"]),
            sort(),
        ),
        lambda r: (
            is_sorted(r)
            and [(c, d) for c, _, d in seq(r)[:4]]
            == [("red", ST), ("green", ST), ("green", GP), ("red", RP)]
        ),
    ),
    "T85": (
        prog(
            group(move(ST, colors=["green"]), move(ST, colors=["blue"]), ordered=True, bind="both"),
            ret("both"),
            sort(colors=["red"]),
        ),
        lambda r: (
            [(c, d) for c, _, d in seq(r)]
            == [("green", ST), ("blue", ST), ("blue", BP), ("green", GP), ("red", RP), ("red", RP)]
            and surface(r) == ["blue", "green"]
        ),
    ),
    "T86": (
        prog(
            group(
                move(ST, colors=["red"], frm=["center"]),
                move(ST, colors=["blue"], frm=["center"]),
                bind="them",
            ),
            ret("them", colors=["blue"]),
            ret("them", colors=["red"]),
            sort(),
        ),
        lambda r: (
            is_sorted(r)
            and seq(r)[:4]
            == [("red", "center", ST), ("blue", "center", ST), ("blue", ST, BP), ("red", ST, RP)]
        ),
    ),
    "T87": (
        prog(
            group(
                move(ST, colors=["green"], frm=["right"]),
                move(ST, colors=["red"], frm=["center"]),
                bind="them",
            ),
            ret("them"),
            sort(),
        ),
        lambda r: (
            is_sorted(r)
            and sorted(seq(r)[:2]) == [("green", "right", ST), ("red", "center", ST)]
            and [src for _, src, _ in seq(r)[2:4]] == [ST, ST]
        ),
    ),
    "T88": (
        prog(
            group(move(ST, colors=["blue"]), move(ST, colors=["green"]), bind="them"),
            ret("them"),
            sort(frm=["surface"]),
        ),
        lambda r: (
            is_sorted(r)
            and sorted(c for c, _, d in seq(r)[:2]) == ["blue", "green"]
            and all(d == ST for _, _, d in seq(r)[:2])
        ),
    ),
}

# The fewest transfers each text needs, counted from the text: a sort of the default scene
# is 6; "move one top cube from each stack" adds 3; a stack adds one per colour; staging
# a cube and returning it adds 2 (T15 and T65 count the red stack's take-and-put-back).
FEWEST_TRANSFERS: dict[str, int] = {
    "T01": 6,
    "T02": 9,
    "T03": 7,
    "T04": 3,
    "T05": 6,
    "T06": 6,
    "T07": 6,
    "T08": 8,
    "T09": 8,
    "T10": 6,
    "T11": 6,
    "T12": 6,
    "T13": 9,
    "T14": 9,
    "T15": 9,
    "T16": 7,
    "T17": 3,
    "T18": 8,
    "T19": 4,
    "T20": 8,
    "T21": 8,
    "T22": 3,
    "T23": 9,
    "T24": 6,
    "T25": 8,
    "T26": 8,
    "T27": 4,
    "T28": 6,
    "T29": 10,
    "T30": 8,
    "T31": 6,
    "T32": 6,
    "T33": 6,
    "T34": 6,
    "T35": 6,
    "T36": 6,
    "T37": 6,
    "T38": 3,
    "T39": 3,
    "T40": 5,
    "T41": 3,
    "T42": 2,
    "T43": 3,
    "T44": 8,
    "T45": 8,
    "T46": 8,
    "T47": 8,
    "T48": 8,
    "T49": 6,
    "T50": 6,
    "T51": 6,
    "T52": 6,
    "T53": 6,
    "T54": 6,
    "T55": 6,
    "T56": 6,
    "T57": 6,
    "T58": 6,
    "T59": 8,
    "T61": 9,
    "T62": 8,
    "T63": 8,
    "T64": 10,
    "T65": 9,
    "T66": 8,
    "T67": 10,
    "T68": 9,
    "T69": 3,
    "T70": 3,
    "T71": 3,
    "T72": 5,
    "T73": 2,
    "T74": 3,
    "T75": 3,
    "T76": 4,
    "T77": 3,
    "T78": 5,
    "T79": 8,
    "T80": 8,
    "T81": 8,
    "T82": 6,
    "T83": 8,
    "T84": 8,
    "T85": 6,
    "T86": 8,
    "T87": 8,
    "T88": 8,
}

# T60: "move one top red cube from red stack to green plane, then move one top green cube from
# green stack to blue plane". After the first move the green stack's top is the red cube, so no
# green cube is on top of the green stack: the world model cannot do the text; it must be refused.
T60 = prog(sort(), unstack(RP, to=GP, colors=["red"]), unstack(GP, to=BP, colors=["green"]))

SCHEMA = jsonschema.Draft202012Validator(program_schema())
THESIS_IDS = sorted([*TASKS, "T60"], key=lambda t: int(t[1:]))


def initial() -> WorldState:
    return WorldState.from_scene(DEFAULT_SCENE)


def replay(result: CompileResult, state: WorldState) -> None:
    """Every TargetedSearch selects the intended cube; the dry run ends in the predicted state."""
    sim = state.copy()
    steps = result.plan["children"]
    apply_step(sim, steps[0])
    for k, t in enumerate(result.transfers):
        assert apply_step(sim, steps[1 + 3 * k]) == t.cube
        apply_step(sim, steps[2 + 3 * k])
        apply_step(sim, steps[3 + 3 * k])
    assert sim.final() == result.predicted.final()


def test_all_88_thesis_tasks_are_covered():
    assert len(THESIS_IDS) == 88 and len(set(THESIS_IDS)) == 88
    assert set(FEWEST_TRANSFERS) == set(TASKS)
    assert THESIS_IDS[0] == "T01" and THESIS_IDS[-1] == "T88"


@pytest.mark.parametrize("task_id", sorted(TASKS, key=lambda t: int(t[1:])))
def test_thesis_task_compiles_and_meets_its_text(task_id):
    data, check = TASKS[task_id]
    state = initial()
    program = TaskProgram.from_dict(data)
    assert TaskProgram.from_dict(program.to_dict()) == program
    SCHEMA.validate(program.to_dict())
    result = compile_program(program, state)
    assert result.ok, result.reason
    verdict = validate_plan(result.plan, state)
    assert verdict.ok, verdict.message
    assert verdict.predicted.final() == result.predicted.final()
    replay(result, state)
    assert len(result.transfers) == FEWEST_TRANSFERS[task_id], seq(result)
    assert check(result), (task_id, seq(result), result.predicted.final())


def test_t60_is_refused_because_the_green_stack_top_is_red():
    result = compile_program(TaskProgram.from_dict(T60), initial())
    assert not result.ok
    assert "top of the green plane is red" in result.reason
    assert result.plan["warning"].startswith("instruction unclear or invalid: step 3")


def test_planning_time_over_the_thesis_tasks():
    programs = [TaskProgram.from_dict(d) for d, _ in TASKS.values()] + [TaskProgram.from_dict(T60)]
    state = initial()
    compile_program(programs[0], state)  # warm the registry and schema caches
    times = []
    for program in programs:
        # CPU time, so that other work on a busy machine does not count
        started = time.process_time()
        compile_program(program, state)
        times.append(time.process_time() - started)
    times.sort()
    p95 = times[int(0.95 * (len(times) - 1))]
    assert p95 < 0.05, f"95th percentile {p95 * 1000:.1f} ms"
