"""Judging one run record: the checker's verdict as one of five outcomes.

Success is judged from the record's ground truth by the checker, never from the
tree's status alone. The outcomes, worst last:

- ``correct``: the checker accepts the record (for a task that asks for a
  refusal: refused, with a reason that names the problem);
- ``asked``: the planner asked a question that the task did not answer, and one of
  its choices would have done what the text asks (the checker accepts that choice's
  predicted record); nothing moved;
- ``refused``: the planner refused or the validator rejected the plan where the
  task asked for something to be done (a question none of whose choices is the
  intended meaning counts here); nothing moved;
- ``failed``: the plan ran and the tree ended in FAILURE (or was stopped or
  interrupted); the robot said so;
- ``wrong``: the tree ended in SUCCESS but the ground truth is not what the text
  asked. The run claimed success it did not have: the worst outcome.

A task without an expectation is ``unjudged``: run and recorded, not judged.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from enum import StrEnum
from typing import Any

from langrobot.eval.checker import check
from langrobot.eval.expect import Expectation


class Outcome(StrEnum):
    """How one run ended, judged against its task's expectation."""

    CORRECT = "correct"
    """The checker accepts the record."""
    ASKED = "asked"
    """Nothing moved: the planner asked a question (unanswered), and one of its choices
    is what the text asks for."""
    REFUSED = "refused"
    """Refused or rejected before anything moved, though the task asked for a plan
    (or refused with a reason that does not name the problem)."""
    FAILED = "failed"
    """Executed, and the tree reported FAILURE (or was stopped or interrupted)."""
    WRONG = "wrong"
    """Executed to SUCCESS, but not what the text asked (or executed what should have
    been refused)."""
    UNJUDGED = "unjudged"
    """The task has no expectation: recorded, not judged."""


class Phase(StrEnum):
    """Where a run that is not correct went wrong (the thesis's split of failure reasons)."""

    PLANNING = "planning"
    """The plan: refused where it should not be, or a plan that does another task."""
    EXECUTION = "execution"
    """The robot: the tree failed while running."""


JUDGED = (Outcome.CORRECT, Outcome.ASKED, Outcome.REFUSED, Outcome.FAILED, Outcome.WRONG)
"""The outcomes that count towards a success rate."""


@dataclass(frozen=True)
class Verdict:
    """The judgement of one record."""

    outcome: Outcome
    failures: list[str] = field(default_factory=list)
    """Each unmet expectation, as the checker words it (or why the run failed)."""
    phase: Phase | None = None
    """Planning or execution, for outcomes other than correct and unjudged."""
    reason: str | None = None
    """A short category for the failure-reasons table: ``planner refused``, ``rejected
    by the validator``, ``the LLM could not be used`` (server unreachable, bad key), a wrong ``final`` state, ``order`` or ``move count``, or the
    execution's ``failure_reason``."""

    def to_json(self) -> dict[str, Any]:
        return {
            "outcome": self.outcome.value,
            "phase": self.phase.value if self.phase else None,
            "reason": self.reason,
            "failures": list(self.failures),
        }


_ORDER_KINDS = (
    "before",
    "first",
    "last",
    "sequence",
    "consecutive",
    "no_repeat",
    "count",
    "same_cube",
    "nth",
)


def wrong_reason(failure: str) -> str:
    """The expectation a checker sentence is about, as a reason category."""
    head = failure.split(":", 1)[0].strip()
    if head.startswith("final"):
        return "wrong final state"
    if "should be unchanged" in head:
        return "moved cubes it should not"
    if failure.startswith(("expected exactly", "expected at least", "expected at most")):
        return "wrong number of moves"
    if head.split(" ", 1)[0] in _ORDER_KINDS:
        return "wrong order"
    if failure.startswith("expected a refusal"):
        return "executed instead of refusing"
    return "other"


def _refused_reason(record: Mapping[str, Any]) -> str:
    planning = record.get("planning")
    if isinstance(planning, Mapping) and planning.get("error"):
        return "the LLM could not be used"
    plan = record.get("plan")
    if isinstance(plan, Mapping) and "warning" in plan:
        return "planner refused"
    return "rejected by the validator"


ASKED_REASON = "asked a question"
"""The reason of an ``asked`` verdict."""


def judge(
    expect: Expectation | None,
    record: Mapping[str, Any],
    choice_records: Sequence[Mapping[str, Any]] = (),
) -> Verdict:
    """The outcome of ``record`` (a run record) against ``expect`` (None: not judged).

    ``choice_records`` are the predicted records of the choices of the question the
    record's refusal carries (:mod:`.asking`): when the checker accepts one of them, the
    refusal is ``asked``, not ``refused``."""
    status = record.get("status")
    if expect is None:
        return Verdict(Outcome.UNJUDGED)
    result = check(expect, record)
    execution = record.get("execution") or {}
    if status == "rejected":
        if result.ok:
            return Verdict(Outcome.CORRECT)
        if any(check(expect, choice).ok for choice in choice_records):
            return Verdict(Outcome.ASKED, list(result.failures), Phase.PLANNING, ASKED_REASON)
        return Verdict(
            Outcome.REFUSED, list(result.failures), Phase.PLANNING, _refused_reason(record)
        )
    if status == "succeeded":
        if result.ok:
            return Verdict(Outcome.CORRECT)
        failures = list(result.failures)
        return Verdict(Outcome.WRONG, failures, Phase.PLANNING, wrong_reason(failures[0]))
    # failed, stopped, interrupted (or a status this version does not know): the robot
    # did not claim success
    reason = str(execution.get("failure_reason") or f"status {status!r}")
    where = execution.get("failed_behaviour")
    why = f"execution failed: {reason}" + (f" in {where}" if where else "")
    message = record.get("message")
    failures = [why + (f" ({message})" if message else "")]
    return Verdict(Outcome.FAILED, failures, Phase.EXECUTION, reason)
