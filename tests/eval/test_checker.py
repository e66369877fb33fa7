"""The checker: every expectation kind passes on a record that meets it and fails,
with a readable message, on one that does not."""

from __future__ import annotations

import pytest
from eval_helpers import record

from langrobot.eval.checker import check, min_adjacent_repeats
from langrobot.eval.expect import SuiteError, parse_expectation
from langrobot.world.scene import DEFAULT_SCENE

SORT_MOVES = [
    ("red-1", "center", "red plane"),
    ("green-2", "right", "green plane"),
    ("blue-1", "center", "blue plane"),
    ("red-2", "center", "red plane"),
    ("green-1", "center", "green plane"),
    ("blue-2", "right", "blue plane"),
]
SORTED = {
    "red plane": ["red", "red"],
    "green plane": ["green", "green"],
    "blue plane": ["blue", "blue"],
}


def sorted_record(moves=None):
    return record(SORTED, SORT_MOVES if moves is None else moves)


def failures(expect: dict, rec: dict) -> list[str]:
    result = check(expect, rec)
    assert result.ok == (not result.failures)
    return result.failures


# --- final state ---------------------------------------------------------------------


def test_final_plates_are_ordered_bottom_to_top():
    rec = record({"red plane": ["red", "green", "blue"]}, [])
    assert failures({"final": {"red plane": ["red", "green", "blue"]}}, rec) == []
    (msg,) = failures({"final": {"red plane": ["red", "blue", "green"]}}, rec)
    assert "red plane" in msg and "[red, blue, green]" in msg and "got [red, green, blue]" in msg


def test_final_zones_are_multisets():
    rec = record({"center": ["green", "red", "red"]}, [])
    assert failures({"final": {"center": ["red", "green", "red"]}}, rec) == []
    (msg,) = failures({"final": {"center": ["red", "green"]}}, rec)
    assert msg.startswith("final center:")


def test_final_accepts_location_synonyms():
    rec = record({"storage area": ["blue"]}, [])
    assert failures({"final": {"storage plane": ["blue"]}}, rec) == []


def test_surface_is_the_multiset_over_all_zones():
    rec = record({"left": ["red"], "top": ["blue"], "center": ["green"]}, [])
    assert failures({"final": {"surface": ["blue", "green", "red"]}}, rec) == []
    (msg,) = failures({"final": {"surface": ["blue", "blue", "red"]}}, rec)
    assert "surface" in msg and "[blue, green, red]" in msg


def test_unchanged_compares_with_the_records_scene():
    rec = record(
        {"center": ["red", "red", "green", "blue"], "red plane": ["green"], "right": ["blue"]}, []
    )
    rec["scene"] = DEFAULT_SCENE.to_dict()
    assert failures({"unchanged": ["center"]}, rec) == []
    (msg,) = failures({"unchanged": ["center", "right"]}, rec)
    assert "right should be unchanged" in msg and "started [green, blue]" in msg


def test_unchanged_without_a_scene_says_so():
    (msg,) = failures({"unchanged": ["left"]}, record({}, []))
    assert "no 'scene'" in msg


# --- move count ----------------------------------------------------------------------


def test_moves_exact_and_range():
    rec = sorted_record()
    assert failures({"moves": 6}, rec) == []
    assert failures({"moves": 7}, rec) == ["expected exactly 7 moves, got 6"]
    assert failures({"moves": {"min": 2, "max": 6}}, rec) == []
    assert failures({"moves": {"max": 5}}, rec) == ["expected at most 5 moves, got 6"]
    assert failures({"moves": {"min": 7}}, rec) == ["expected at least 7 moves, got 6"]


def test_a_landing_the_rebuild_put_right_at_once_is_one_move():
    # the release missed: blue-2 came to rest loose beside the plate, and the rebuild
    # recovery put it on the blue plane by the very next move (T55 at 10 mm of noise)
    landed = [
        *SORT_MOVES[:5],
        ("blue-2", "right", "loose"),
        ("blue-2", "loose", "blue plane"),
    ]
    rec = sorted_record(landed)
    assert failures({"moves": 6}, rec) == []
    last = {"order": [{"last": [{"cube": "blue-2", "from": "right", "to": "blue plane"}]}]}
    assert failures(last, rec) == []


def test_a_loose_cube_moved_again_only_later_counts_as_it_is():
    moves = [
        ("blue-2", "right", "loose"),
        *SORT_MOVES[:5],
        ("blue-2", "loose", "blue plane"),
    ]
    rec = sorted_record(moves)
    assert failures({"moves": 6}, rec) == ["expected exactly 6 moves, got 7"]
    left_loose = record(
        {**SORTED, "blue plane": ["blue"]}, [*SORT_MOVES[:5], ("blue-2", "right", "loose")]
    )
    assert failures({"moves": 6}, left_loose) == []  # the final state is what fails it
    assert failures({"final": SORTED}, left_loose) == [
        "final blue plane (bottom -> top): expected [blue, blue], got [blue]"
    ]


# --- order constraints ---------------------------------------------------------------


def test_before():
    rec = sorted_record()
    assert (
        failures({"order": [{"before": [{"from": "center", "index": 1}, {"from": "right"}]}]}, rec)
        == []
    )
    (msg,) = failures({"order": [{"before": [{"to": "red plane"}, {"to": "green plane"}]}]}, rec)
    assert "move 4 (red-2 center -> red plane)" in msg
    assert "move 2 (green-2 right -> green plane)" in msg


def test_before_needs_both_sides_to_occur():
    (msg,) = failures(
        {"order": [{"before": [{"to": "storage area"}, {"to": "red plane"}]}]}, sorted_record()
    )
    assert msg == "before: no move matches {to: storage area}"


def test_selector_lists_and_groups():
    rec = sorted_record()
    ok = {
        "order": [
            {
                "count": {"color": ["green", "blue"], "from": "surface", "to": "any plate"},
                "equals": 4,
            }
        ]
    }
    assert failures(ok, rec) == []
    bad = {"order": [{"count": {"from": "any plate"}, "equals": 1}]}
    assert failures(bad, rec) == ["count: expected 1 moves matching {from: any plate}, got 0"]


def test_selector_index_counts_from_either_end():
    rec = sorted_record()
    assert failures({"order": [{"nth": 4, "move": {"to": "red plane", "index": -1}}]}, rec) == []
    assert failures({"order": [{"nth": 1, "move": {"to": "red plane", "index": 1}}]}, rec) == []
    (msg,) = failures({"order": [{"nth": 1, "move": {"to": "red plane", "index": 2}}]}, rec)
    assert msg.startswith("nth 1: move 1 (red-1")


def test_first_in_order_and_any_order():
    rec = sorted_record()
    assert failures({"order": [{"first": [{"color": "red"}, {"color": "green"}]}]}, rec) == []
    (msg,) = failures({"order": [{"first": [{"color": "green"}, {"color": "red"}]}]}, rec)
    assert msg.startswith("first: move 1 (red-1 center -> red plane) should match {color: green}")
    three = [{"color": "blue"}, {"color": "red"}, {"color": "green"}]
    assert failures({"order": [{"first": three, "any_order": True}]}, rec) == []
    (msg,) = failures({"order": [{"first": three[:2], "any_order": True}]}, rec)
    assert "in any order" in msg


def test_any_order_gives_each_selector_its_own_move():
    rec = sorted_record()
    # both selectors could take move 1, but only one of them can have it
    two_reds = [{"color": "red"}, {"color": "red"}]
    assert failures({"order": [{"first": two_reds, "any_order": True}]}, rec) != []
    either = [{"color": ["red", "green"]}, {"color": "red"}]
    assert failures({"order": [{"first": either, "any_order": True}]}, rec) == []
    indexed = [{"from": "right", "index": 1}, {"to": "red plane"}]
    assert failures({"order": [{"first": indexed, "any_order": True}]}, rec) == []


def test_last():
    rec = sorted_record()
    assert (
        failures(
            {"order": [{"last": [{"color": "green"}, {"from": "right", "to": "blue plane"}]}]}, rec
        )
        == []
    )
    (msg,) = failures({"order": [{"last": [{"color": "red"}]}]}, rec)
    assert msg.startswith("last: move 6 (blue-2 right -> blue plane) should match {color: red}")
    (msg,) = failures({"order": [{"last": [{}] * 7}]}, rec)
    assert msg == "last: needs 7 moves, the record has 6"


def test_sequence_is_exactly_the_matching_moves_in_order():
    rec = sorted_record()
    seq = [{"from": "right", "to": "green plane"}, {"from": "right", "to": "blue plane"}]
    assert failures({"order": [{"sequence": seq}]}, rec) == []
    (msg,) = failures({"order": [{"sequence": seq[::-1]}]}, rec)
    assert "should match {from: right, to: blue plane}" in msg
    (msg,) = failures({"order": [{"sequence": [{"from": "right"}]}]}, rec)
    assert "expected 1 moves matching" in msg and "move 2" in msg and "move 6" in msg


def test_consecutive_with_not_first_and_not_last():
    moves = [
        SORT_MOVES[0],
        SORT_MOVES[1],
        SORT_MOVES[5],
        SORT_MOVES[2],
        SORT_MOVES[3],
        SORT_MOVES[4],
    ]
    rec = sorted_record(moves)
    spec = {"order": [{"consecutive": {"from": "right"}, "not_first": True, "not_last": True}]}
    assert failures(spec, rec) == []
    gap, at_end = failures(spec, sorted_record())
    assert "one run" in gap and "move 3 (blue-1" in gap
    assert "should not end with the last move" in at_end
    last = sorted_record(SORT_MOVES[:1] + SORT_MOVES[2:5] + [SORT_MOVES[1], SORT_MOVES[5]])
    assert failures(spec, last) == [
        "consecutive: the run of {from: right} should not end with the last move"
    ]


def test_no_repeat_allows_only_unavoidable_repeats():
    assert failures({"order": [{"no_repeat": "to"}]}, sorted_record()) == []
    grouped = sorted_record([SORT_MOVES[i] for i in (0, 3, 1, 4, 2, 5)])
    (msg,) = failures({"order": [{"no_repeat": "to"}]}, grouped)
    assert "move 1" in msg and "move 2" in msg and "'red plane'" in msg and "with 0 exists" in msg
    # four reds and one green: two repeats cannot be avoided, and two are allowed
    reds = [("red-1", "center", "red plane"), ("green-1", "center", "green plane")]
    reds += [(f"red-{i}", "center", "red plane") for i in (2, 3, 4)]
    rec = record({"red plane": ["red"] * 4, "green plane": ["green"]}, reds)
    assert failures({"order": [{"no_repeat": "to"}]}, rec) == []


def test_min_adjacent_repeats():
    assert min_adjacent_repeats([]) == 0
    assert min_adjacent_repeats(list("aabbcc")) == 0
    assert min_adjacent_repeats(list("aaab")) == 1
    assert min_adjacent_repeats(list("aaaa")) == 3


def test_count_bounds():
    rec = sorted_record()
    assert failures({"order": [{"count": {"from": "right"}, "min": 1, "max": 2}]}, rec) == []
    assert failures({"order": [{"count": {"from": "right"}, "max": 1}]}, rec) == [
        "count: expected at most 1 moves matching {from: right}, got 2"
    ]


def test_same_cube():
    moves = SORT_MOVES + [("green-1", "green plane", "top"), ("green-1", "top", "green plane")]
    rec = sorted_record(moves)
    spec = {"order": [{"same_cube": [{"from": "green plane"}, {"to": "green plane", "index": -1}]}]}
    assert failures(spec, rec) == []
    other = sorted_record(
        SORT_MOVES + [("green-1", "green plane", "top"), ("green-2", "top", "green plane")]
    )
    (msg,) = failures(spec, other)
    assert "move different cubes" in msg
    (msg,) = failures({"order": [{"same_cube": [{"to": "green plane"}, {"from": "top"}]}]}, rec)
    assert msg == "same_cube: expected one move matching {to: green plane}, got 3"


# --- refusals ------------------------------------------------------------------------


def refusal_record(warning: str) -> dict:
    rec = record({"center": ["red"]}, [])
    rec["plan"] = {"warning": warning}
    return rec


def test_refusal_must_mention_a_keyword():
    spec = {"refused": True, "reason_contains": ["yellow", "colour"]}
    assert failures(spec, refusal_record("instruction unclear or invalid: no Yellow cube")) == []
    (msg,) = failures(spec, refusal_record("instruction unclear or invalid: bad"))
    assert "'yellow' or 'colour'" in msg


def test_refusal_expected_but_plan_given():
    (msg,) = failures({"refused": True, "reason_contains": "x"}, sorted_record())
    assert msg == "expected a refusal, but the plan has 6 moves"


def test_unexpected_refusal_is_reported_first():
    (msg,) = failures({"final": SORTED}, refusal_record("instruction unclear or invalid: hmm"))
    assert msg.startswith("the instruction was refused")


def test_predicted_keys_are_accepted():
    rec = sorted_record()
    predicted = {"predicted_final": rec["final"], "predicted_moves": rec["moves"]}
    assert failures({"final": SORTED, "moves": 6}, predicted) == []


# --- parsing errors --------------------------------------------------------------------


@pytest.mark.parametrize(
    ("spec", "words"),
    [
        ({"finale": {}}, ["unknown key", "'finale'", "'final'"]),
        ({"final": {"kitchen": []}}, ["unknown location 'kitchen'", "'surface'"]),
        ({"final": {"red plane": ["yellow"]}}, ["unknown cube colour 'yellow'"]),
        (
            {"order": [{"before": [{"colour": "red"}, {}]}]},
            ["order[0].before[0]", "'colour'", "'color'"],
        ),
        ({"order": [{"before": [{}]}]}, ["exactly 2 selectors"]),
        ({"order": [{"after": []}]}, ["exactly one of", "'before'"]),
        ({"order": [{"first": [{}], "not_last": True}]}, ["'not_last'", "'any_order'"]),
        ({"order": [{"count": {}}]}, ["'equals'"]),
        ({"order": [{"no_repeat": "cube"}]}, ["'cube'", "'to'"]),
        ({"order": [{"nth": 0, "move": {}}]}, ["must not be 0"]),
        ({"order": [{"first": [{"index": "x"}]}]}, ["index", "integer"]),
        ({"moves": -1}, ["at least 0"]),
        ({"refused": True}, ["reason_contains"]),
        ({"refused": True, "reason_contains": "x", "moves": 0}, ["remove ['moves']"]),
        ({"reason_contains": "x"}, ["only goes with 'refused: true'"]),
        ({"final": {"left": []}, "unchanged": ["left"]}, ["both 'final' and 'unchanged'"]),
    ],
)
def test_parse_errors_name_the_problem(spec, words):
    with pytest.raises(SuiteError) as info:
        parse_expectation(spec, "task X expect")
    text = str(info.value)
    assert text.startswith("task X expect")
    for w in words:
        assert w in text
