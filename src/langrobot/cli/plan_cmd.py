"""``langrobot plan "INSTRUCTION"``: show the task program, the skill plan, the verdict and the prediction.

Nothing moves: the plan is only dry-run on the world model.
"""

from __future__ import annotations

import argparse
import json
import sys

from langrobot.cli.answering import (
    AnsweringPlanner,
    add_answer_arguments,
    answered_lines,
    question_lines,
    terminal_prompt,
)
from langrobot.cli.common import (
    ExitCode,
    Output,
    add_parser,
    add_scene_arguments,
    corrections_lines,
    scene_from_args,
)
from langrobot.cli.planner_args import add_planner_arguments, planner_choice
from langrobot.errors import PlanError
from langrobot.pipeline import PlannerKind
from langrobot.plans.limits import check_instruction
from langrobot.runtime import RefusalKind
from langrobot.world.scene import SceneSpec
from langrobot.world.state import WorldState


def register(sub: argparse._SubParsersAction) -> None:
    p = add_parser(sub, "plan", help="plan an instruction and check it, without moving anything")
    p.add_argument("instruction", help='what the robot should do, e.g. "sort all cubes by colour"')
    add_scene_arguments(p)
    p.add_argument("--json", action="store_true", help="print one JSON object instead of text")
    p.add_argument(
        "--tree",
        metavar="FILE",
        help="draw the plan's Behaviour Tree to FILE.svg or FILE.png (top-down), or FILE.dot (Graphviz text)",
    )
    p.add_argument(
        "--picture",
        metavar="FILE.png",
        help="render the predicted final state (the cell with every cube where the plan puts it)",
    )
    add_planner_arguments(p)
    add_answer_arguments(p)
    p.add_argument(
        "--show-prompt",
        action="store_true",
        help="with --planner llm or auto: print the exact request the model would get "
        "(messages, output constraint) and its size, and send nothing",
    )
    p.set_defaults(handler=run)


def show_prompt(args: argparse.Namespace, planner: object, state: WorldState) -> int:
    """Print the first request's body as it would be sent; nothing is sent."""
    from langrobot.planning.llm import AutoPlanner, LLMPlanner

    llm = planner.llm if isinstance(planner, AutoPlanner) else planner
    if not isinstance(llm, LLMPlanner):
        Output("plan").error("--show-prompt needs --planner llm or auto (the rules send no prompt)")
        return ExitCode.USAGE
    prompt = llm.prompt(args.instruction, state.to_dict())
    body = llm.request_body(prompt, state.to_dict())
    if args.json:
        Output("plan", json_mode=True).result(
            {"request": body, "prompt_chars": prompt.chars, "host": llm.config.host}
        )
        return ExitCode.OK
    print(f"request to {llm.config.host} (model {llm.config.model}), mode {llm.config.mode.value}:")
    for message in body["messages"]:
        print(f"--- {message['role']} ({len(message['content'])} chars)")
        print(message["content"])
    fmt = body.get("response_format")
    if fmt is not None:
        size = len(json.dumps(fmt))
        print(f"--- response_format: {fmt['type']} ({size} chars; --json prints the whole request)")
    params = {k: v for k, v in body.items() if k not in ("messages", "response_format")}
    print(f"--- parameters: {params}")
    print(
        f"prompt size: {prompt.chars} characters in {len(body['messages'])} messages "
        "(tokens are reported by the server once it answers: langrobot plan --planner llm)"
    )
    return ExitCode.OK


def run(args: argparse.Namespace) -> int:
    check_instruction(args.instruction)  # first; a bad one is an error (exit 2)
    if args.tree:
        from langrobot.bt.picture import picture_format

        picture_format(args.tree)  # a bad file name is a usage error before planning
    if args.picture and not args.picture.lower().endswith(".png"):
        raise PlanError(f"cannot write the picture to {args.picture!r}: use a .png file")
    scene = scene_from_args(args)
    choice = planner_choice(args)
    if not args.json and not args.show_prompt:
        # the first lines come before anything slow (the grammar, the SDK)
        print(f"planner: {choice.describe()}", flush=True)
        print(f"instruction: {args.instruction}", flush=True)
    planner = choice.build(scene, progress=True)
    state = WorldState.from_scene(scene)
    if args.show_prompt:
        return show_prompt(args, planner, state)
    answering = AnsweringPlanner(
        planner, scene, choose=args.choose, prompt=terminal_prompt if args.ask else None
    )
    result = answering.plan(args.instruction, state.to_dict())
    validation = result.validation or {}
    code = ExitCode.REJECTED if result.refused or not validation.get("ok", False) else ExitCode.OK
    if args.tree:
        _draw(args.tree, result.plan)
    if args.picture:
        _picture(args.picture, scene, state, result.plan, validation)
    if result.refused and result.refusal_kind is RefusalKind.UNAVAILABLE:
        code = ExitCode.UNAVAILABLE
    if args.json:
        out = {
            "instruction": args.instruction,
            "scene": scene.to_dict(),
            "planner": result.planner,
            "planning": result.planning,
            "program": result.program,
            "plan": result.plan,
            "validation": validation,
            "refusal_kind": result.refusal_kind.value if result.refusal_kind else None,
        }
        Output("plan", json_mode=True).result(out)
        return code
    name = result.planner.get("name")
    if choice.kind is PlannerKind.AUTO:
        print(
            f"planned by: {name} (offline, no LLM)"
            if name == "rules"
            else f"planned by: {name} {result.planner.get('model') or ''} "
            f"at {result.planner.get('host')}"
        )
    for line in corrections_lines(result.planning) + answered_lines(result.planning):
        print(line)
    if name == "llm":
        print_llm_planning(result.planning)
    if result.refused:
        print(f"refused: {result.plan['warning']}")
        for line in question_lines(result.planning):
            print(line)
        return code
    if result.program is not None:
        print("task program:")
        print(json.dumps(result.program, indent=2))
    print("skill plan:")
    for i, step in enumerate(result.plan["children"], start=1):
        params = ", ".join(f"{k}={v!r}" for k, v in step.items() if k != "behaviour")
        print(f"  {i:3d}. {step['behaviour']}({params})")
    if validation.get("ok"):
        print("validation: ok")
    else:
        for err in validation.get("errors", []):
            where = f"step {err['step']} {err['behaviour']}: " if err.get("step") else ""
            print(f"validation: {where}{err['message']}")
    if "predicted_final" in validation:
        print("predicted final state:")
        for loc, colors in validation["predicted_final"].items():
            print(f"  {loc:13s} {', '.join(colors) if colors else '-'}")
        print(f"predicted moves: {len(validation.get('predicted_moves', []))}")
    print(f"planning time: {result.planning.get('seconds', 0.0) * 1000:.1f} ms")
    return code


def _picture(path: str, scene: SceneSpec, state: WorldState, plan: dict, validation: dict) -> None:
    """Write the picture of the predicted final state (only for a checked plan)."""
    if not validation.get("ok"):
        print("picture: none drawn (the plan is not valid)", file=sys.stderr)
        return
    from PIL import Image

    from langrobot.cell.prediction import predicted_picture
    from langrobot.plans.validator import validate_plan

    predicted = validate_plan(plan, state).predicted
    assert predicted is not None  # a valid plan has a dry run
    Image.fromarray(predicted_picture(scene, predicted)).save(path, format="PNG")
    print(f"picture: {path} (the predicted final state)", file=sys.stderr)


def _draw(path: str, plan: dict) -> None:
    """Write the tree picture; what was written (and any install hint) goes to stderr."""
    from langrobot.bt.picture import write_tree

    if "warning" in plan:
        print("tree: none drawn (the instruction was refused)", file=sys.stderr)
        return
    written, hint = write_tree(plan, path)
    print(f"tree: {written}", file=sys.stderr)
    if hint:
        print(f"note: {hint}", file=sys.stderr)


def print_llm_planning(planning: dict) -> None:
    """The LLM attempts: output mode, tokens, problems sent back."""
    chars = planning.get("prompt_chars")
    print(
        f"prompt: {chars} characters; {planning.get('attempts')} attempt(s), "
        f"{planning.get('prompt_tokens')} prompt + {planning.get('completion_tokens')} "
        f"completion tokens (as the server reported), mode {planning.get('mode')}, "
        f"output {planning.get('output')}"
    )
    if planning.get("rules_refusal"):
        print(f"offline planner: {planning['rules_refusal']}")
    for i, attempt in enumerate(planning.get("log") or [], start=1):
        cached = ", from the cache" if attempt.get("cached") else ""
        print(
            f"  attempt {i}: {attempt.get('answer_chars')} characters, "
            f"{attempt.get('prompt_tokens')} + {attempt.get('completion_tokens')} tokens, "
            f"{attempt.get('seconds', 0):.2f} s{cached}"
        )
        for problem in attempt.get("errors") or []:
            print(f"    sent back: {problem}")
