"""Did you mean? An instruction that is not understood gets the closest understood
instructions as choices, each planned and validated before it is offered (docs/asking.md)."""

from __future__ import annotations

import yaml

from langrobot.eval.suite import load_suite
from langrobot.planning.asking import MAX_SUGGESTIONS, ask_did_you_mean
from langrobot.planning.rules import RulesPlanner
from langrobot.planning.words.closest import UNDERSTOOD_FILE, closest, pool
from langrobot.planning.words.lexicon import normalize
from langrobot.planning.words.likeness import slots, substituted, template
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
