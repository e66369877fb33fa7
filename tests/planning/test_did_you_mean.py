"""Did you mean? An instruction that is not understood gets the closest understood
instructions as choices, each planned and validated before it is offered (docs/asking.md)."""

from __future__ import annotations

import yaml

from langrobot.errors import NotUnderstoodError
from langrobot.eval.suite import load_suite
from langrobot.planning.asking import MAX_SUGGESTIONS, MAX_TRIED, ask_did_you_mean
from langrobot.planning.rules import RulesPlanner
from langrobot.planning.understand import understand
from langrobot.planning.words.closest import UNDERSTOOD_FILE, closest, pool
from langrobot.planning.words.lexicon import normalize, tokenize
from langrobot.planning.words.likeness import (
    likeness,
    meaning,
    overlap,
    readable,
    slots,
    substituted,
    template,
)
from langrobot.plans.validator import validate_plan
from langrobot.runtime import QuestionKind, RefusalKind
from langrobot.world.scene import DEFAULT_SCENE
from langrobot.world.state import WorldState

NOT_UNDERSTOOD = "yeet the blue cube from the right zone over onto the blue plate"


def test_places_colours_and_counts_are_slots_in_order():
    got = [
        (s.kind, s.text) for s in slots("Move two red cubes from the left zone to the blue plate")
    ]
    assert got == [
        ("count", "two"),
        ("color", "red"),
        ("zone", "left zone"),
        ("plate", "blue plate"),
    ]
    assert template("Move two red cubes to the blue plate") == template(
        "move three green cubes to the storage area"
    )


def test_the_instructions_values_are_written_into_the_wording():
    wording = "Move one blue cube to the red plane, then one green cube to the green plane."
    got = substituted(
        wording, "put one red block on the storage area and another on the blue plate"
    )
    # the k-th slot of a kind takes the k-th value of that kind; slots beyond keep their own
    assert got == "Move one red cube to the storage area, then one green cube to the blue plate."


def test_the_pool_holds_no_sentence_of_set_c():
    held_out = {normalize(t.text) for t in load_suite("generalisation_c").tasks}
    assert not held_out & {normalize(w) for w, _ in pool()}
    listed = yaml.safe_load(UNDERSTOOD_FILE.read_text(encoding="utf-8"))["understood"]
    sources = {
        normalize(t.text)
        for name in ("thesis", "paraphrases", "corpus", "generalisation_a", "generalisation_b")
        for t in load_suite(name).tasks
    }
    assert listed and all(normalize(w) in sources for w in listed)


def test_a_not_understood_instruction_is_asked_did_you_mean():
    planner = RulesPlanner()
    result = planner.plan(NOT_UNDERSTOOD)
    assert result.refused and result.refusal_kind is RefusalKind.NOT_UNDERSTOOD
    assert "warning" in result.plan and "children" not in result.plan  # nothing to run
    q = result.question
    assert q is not None and q.kind is QuestionKind.DID_YOU_MEAN
    assert 1 <= len(q.choices) <= MAX_SUGGESTIONS
    state = WorldState.from_scene(DEFAULT_SCENE)
    effects = set()
    for choice in q.choices:  # every suggestion plans and validates, with the effect shown
        assert choice.label == choice.instruction
        picked = planner.plan(choice.instruction)
        assert not picked.refused, choice
        assert validate_plan(picked.plan, state, planner.registry).ok
        assert len(choice.effect) == len(picked.validation["predicted_moves"]) > 0
        effects.add(choice.effect)
    assert len(effects) == len(q.choices)  # no two suggestions move the same cubes
    lines = q.describe()
    assert lines[-1] == "  0. none of these (the refusal stands)"
    assert "  1. " + q.choices[0].label + " (--choose 1)" in lines


def test_a_suggestion_that_does_not_plan_is_never_offered():
    planner = RulesPlanner()
    impossible = planner.plan("move five red cubes to the red plane")
    assert impossible.refused
    assert closest(NOT_UNDERSTOOD, 8)  # there are close wordings ...
    assert ask_did_you_mean(NOT_UNDERSTOOD, lambda wording: impossible) is None  # ... none plans


def test_words_close_to_nothing_get_no_question():
    result = RulesPlanner().plan("recite a poem about the weather in spring")
    assert result.refused and result.question is None


# --- the instruction's own understood words (words/mending.py, words/likeness.py) -------


def _stuck_word(text: str) -> str:
    refusal = understand(text, WorldState.from_scene(DEFAULT_SCENE)).refusal
    assert isinstance(refusal, NotUnderstoodError) and refusal.stuck_at is not None
    return tokenize(text)[refusal.stuck_at].text


def test_a_not_understood_refusal_says_where_the_planner_stopped():
    assert _stuck_word("Put the red cubes on the blue plate, then zorp the greens.") == "zorp"
    # the grammar stops at "for": "arrange" is a word it knows, "arrange for ... to be
    # moved" no rule it has
    text = "Could you kindly arrange for the two blue cubes to be moved onto the storage area?"
    assert _stuck_word(text) == "for"


def _choices(text: str) -> dict[str, tuple[str, ...]]:
    result = RulesPlanner().plan(text)
    assert result.refused and result.refusal_kind is RefusalKind.NOT_UNDERSTOOD
    assert result.question is not None
    return {c.instruction: c.effect for c in result.question.choices}


def test_the_understood_clauses_before_the_stop_are_offered():
    got = _choices("Put all the red cubes on the blue plate and then whistle a tune.")
    both_reds = (
        "move red-2 from the center zone to the blue plane",
        "move red-1 from the center zone to the blue plane",
    )
    assert both_reds in got.values()


def test_an_unknown_word_is_left_out_and_the_rest_kept():
    got = _choices(
        "Put both green cubes on the red plate, then zorp the blue cubes onto the storage area."
    )
    kept = "Put both green cubes on the red plate, then the blue cubes onto the storage area."
    assert got[kept] == (
        "move green-1 from the center zone to the red plane",
        "move green-2 from the right zone to the red plane",
        "move blue-1 from the center zone to the storage area",
        "move blue-2 from the right zone to the storage area",
    )


def test_a_wording_still_not_understood_is_mended_again_where_it_stops():
    text = (
        "Make a pile on the red plate with the two green cubes, "
        "then put the pile's top cube on the table."
    )
    planner = RulesPlanner()
    # leaving out the unknown word is not enough: the grammar has no "make a pile ... with"
    first = planner.plan(
        "Make a pile on the red plate with the two green cubes, then put the top cube on the table."
    )
    assert first.refused and first.refusal_kind is RefusalKind.NOT_UNDERSTOOD
    got = _choices(text)
    mended = [i for i, effect in got.items() if len(effect) == 3]
    assert mended, got
    effect = got[mended[0]]
    assert effect[0].endswith("to the red plane") and effect[1].endswith("to the red plane")
    assert "from the red plane" in effect[2]  # the top cube comes off the stack again


def test_mending_keeps_the_bound_and_plans_only_words_it_knows():
    text = "Put all the red cubes on the blue plate and then whistle a tune."
    planner = RulesPlanner()
    stuck = understand(text, WorldState.from_scene(DEFAULT_SCENE)).refusal.stuck_at
    planned: list[str] = []

    def plan(wording: str):
        planned.append(wording)
        return planner.plan(wording)

    def where(wording: str):
        refusal = understand(wording, WorldState.from_scene(DEFAULT_SCENE)).refusal
        return getattr(refusal, "stuck_at", None)

    question = ask_did_you_mean(text, plan, stuck, where)
    assert question is not None
    assert 0 < len(planned) <= MAX_TRIED
    assert len({normalize(w) for w in planned}) == len(planned)  # none planned twice
    assert all(readable(w) for w in planned)  # "whistle" is never in a wording planned


def test_task_words_are_read_by_meaning():
    # synonyms and inflections are one task word: "blocks" is "cube", "sorted" is "sort"
    assert meaning("the green blocks sorted onto the red plate") == meaning(
        "sort the green cubes on the red plane"
    )
    assert overlap(meaning("move the red cube"), meaning("move the red cube")) == 100
    assert overlap(meaning("move the red cube"), meaning("stack the green ones")) == 0


def test_a_wording_with_the_instructions_task_words_ranks_higher():
    text = "zorp the green cubes onto the blue plate first"
    mine, said = template(text), meaning(text)
    same_words = "Put the green cubes on the blue plate first."
    other_words = "Sort the cubes by colour, the right-hand zone first."
    assert likeness(text, mine, same_words, template(same_words), said) > likeness(
        text, mine, other_words, template(other_words), said
    )
