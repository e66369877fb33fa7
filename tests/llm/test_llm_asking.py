"""The LLM planner may ask: a question whose choices are programs, each compiled and
validated like an answer, against a real chat-completions server on loopback."""

from __future__ import annotations

from llm_helpers import config_for

from langrobot.planning.choosing import plan_choice
from langrobot.planning.llm import LLMMode, LLMPlanner
from langrobot.runtime import QuestionKind
from langrobot.world.scene import DEFAULT_SCENE
from langrobot.world.state import WorldState
from llm_server import answer_json


def _move(source: str, to: str = "blue plane") -> dict:
    return {"steps": [{"op": "move", "cubes": {"colors": ["green"], "from": [source]}, "to": to}]}


QUESTION = {
    "question": "which green cube?",
    "choices": [
        {"label": "the one in the center", "program": _move("center")},
        {"label": "the one on the right", "program": _move("right")},
    ],
}
INSTRUCTION = "put the green cube on the blue plane"


def test_the_prompt_and_the_schema_offer_the_question(server):
    server.script = [answer_json({"warning": "instruction unclear or invalid: test"})]
    LLMPlanner(config_for(server)).plan(INSTRUCTION)
    (req,) = server.chat_requests
    schema = req.response_format["json_schema"]["schema"]
    assert {"question", "choices", "steps", "warning"} <= set(schema["properties"])
    assert "program" in schema["$defs"]
    assert '"question": string, "choices": [' in req.system  # the language, from the schema
    assert "you may ask instead of refusing" in req.system
    assert "Put the green cube on the blue plane" in req.system  # the example


def test_a_question_of_the_model_is_asked_and_the_chosen_program_runs(server, make_executor):
    server.script = [answer_json(QUESTION)]
    planner = LLMPlanner(config_for(server))
    scene_map = WorldState.from_scene(DEFAULT_SCENE).to_dict()
    result = planner.plan(INSTRUCTION, scene_map)
    assert result.refused and result.plan["warning"].endswith("which green cube?")
    question = result.question
    assert question is not None and question.kind is QuestionKind.WHICH_READING
    assert [c.label for c in question.choices] == ["the one in the center", "the one on the right"]
    assert [c.effect for c in question.choices] == [
        ("move green-1 from the center zone to the blue plane",),
        ("move green-2 from the right zone to the blue plane",),
    ]
    assert len(server.chat_requests) == 1

    chosen = plan_choice(planner, DEFAULT_SCENE, question, 2, scene_map)
    assert len(server.chat_requests) == 1  # a chosen program is compiled, not asked again
    assert chosen.validation["ok"] and chosen.program == _move("right")
    record = make_executor().execute(chosen.plan, instruction=INSTRUCTION, planning=chosen)
    assert record["status"] == "succeeded", record["message"]
    assert [(m["cube"], m["to"]) for m in record["moves"]] == [("green-2", "blue plane")]
    assert record["planning"]["asked"]["answer"] == 2


def test_a_choice_that_does_not_compile_is_sent_back_like_an_invalid_plan(server):
    bad = {
        "question": "which green cube?",
        "choices": [
            {"label": "the one in the center", "program": _move("center")},
            {"label": "the one on the left", "program": _move("left")},  # none there
        ],
    }
    server.script = [answer_json(bad), answer_json(_move("right"))]
    result = LLMPlanner(config_for(server)).plan(INSTRUCTION)
    assert not result.refused and result.question is None
    assert result.program == _move("right")
    first, second = result.planning["log"]
    assert len(first["errors"]) == 1
    assert first["errors"][0].startswith("choice 2 (the one on the left): ")
    assert second["errors"] == []
    feedback = server.chat_requests[1].messages[-1]["content"]
    assert "choice 2 (the one on the left)" in feedback


def test_choices_with_the_same_moves_or_too_few_are_rejected(server):
    same = {
        "question": "which?",
        "choices": [
            {"label": "a", "program": _move("right")},
            {"label": "b", "program": _move("right")},
        ],
    }
    one = {"question": "which?", "choices": [{"label": "a", "program": _move("right")}]}
    server.script = [answer_json(same), answer_json(one), answer_json(same)]
    result = LLMPlanner(config_for(server, attempts=3)).plan(INSTRUCTION)
    assert result.refused and result.question is None  # no valid answer: a plain refusal
    errors = [a["errors"] for a in result.planning["log"]]
    assert errors[0] == [
        "choices 1 and 2 predict the same moves; offer readings with different results"
    ]
    assert errors[1] == ['a question needs 2 to 9 "choices", each a program']
    assert "gave no valid plan in 3 attempt(s)" in result.plan["warning"]


def test_in_skills_mode_the_schema_offers_no_question(server):
    server.script = [answer_json({"warning": "instruction unclear or invalid: test"})]
    LLMPlanner(config_for(server, mode=LLMMode.SKILLS)).plan(INSTRUCTION)
    (req,) = server.chat_requests
    assert "question" not in req.response_format["json_schema"]["schema"]["properties"]
