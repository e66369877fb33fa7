"""``--planner auto``: the offline planner first, the model only for words it did not understand.

An instruction the offline planner understood is never sent: its plan is used, and
its refusal of an impossible task ("three red cubes" when there are two, a rule
change) is final. Only a refusal of kind ``not_understood`` goes to the LLM planner.
"""

from __future__ import annotations

from langrobot.runtime import JSON, InstructionPlanner, PlanResult, RefusalKind


class AutoPlanner:
    """Rules, then the LLM when the rules did not understand the words."""

    def __init__(self, rules: InstructionPlanner, llm: InstructionPlanner) -> None:
        self.rules = rules
        self.llm = llm

    def plan(
        self,
        instruction: str,
        scene_map: JSON | None = None,
        history: list[JSON] | None = None,
    ) -> PlanResult:
        first = self.rules.plan(instruction, scene_map, history)
        if not first.refused or first.refusal_kind is not RefusalKind.NOT_UNDERSTOOD:
            first.planner = {**first.planner, "auto": True}
            return first
        second = self.llm.plan(instruction, scene_map, history)
        second.planner = {**second.planner, "auto": True}
        second.planning = {
            **second.planning,
            "seconds": round(
                float(first.planning.get("seconds", 0)) + float(second.planning.get("seconds", 0)),
                6,
            ),
            "rules_refusal": first.plan.get("warning"),
        }
        return second
