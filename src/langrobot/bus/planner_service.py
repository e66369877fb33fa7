"""The planner service: consumes instructions, calls the planner, publishes plans."""

from __future__ import annotations

import logging
import os
import time
from collections.abc import Callable

from langrobot.bus import messages as m
from langrobot.bus import questions
from langrobot.bus.connection import Connection
from langrobot.bus.history import planner_history
from langrobot.bus.keys import PLANNER_GROUP
from langrobot.bus.service import JOB_TTL_S, MAX_DELIVERIES, Service, ensure_groups, executor_idle
from langrobot.errors import LangrobotError, PlanningError
from langrobot.planning.choosing import plan_choice, plan_typed
from langrobot.plans.limits import InputLimitError, check_instruction, displayable
from langrobot.runtime import JSON, InstructionPlanner, PlanResult, Question

log = logging.getLogger(__name__)


class PlannerService(Service):
    """Consumes instructions, calls the planner, publishes plans (refusals too).

    By default an instruction is planned only when the executor has finished every
    plan before it, so that the planner sees the scene as that instruction will find
    it; ``plan_ahead=True`` plans as soon as instructions arrive.
    """

    def __init__(
        self,
        conn: Connection,
        planner: InstructionPlanner,
        *,
        name: str = "planner",
        block_ms: int = 1000,
        plan_ahead: bool = False,
        claim_idle_ms: int = 60_000,
        select: Callable[[str], InstructionPlanner] | None = None,
    ) -> None:
        super().__init__(conn, name, block_ms)
        self.planner = planner
        self.select = select
        """Gives the planner a job asks for by name (``submit --planner``); it may raise
        a ``LangrobotError`` saying why that planner is not available. None: jobs that
        ask for a planner by name are refused."""
        self.plan_ahead = plan_ahead
        self.claim_idle_ms = claim_idle_ms
        self._setup = False
        self._last_claim = 0.0

    def setup(self) -> None:
        ensure_groups(self.conn)
        self._setup = True
        self._recover = True

    def run_once(self, block_ms: int | None = None) -> int:
        """Plan at most one instruction; returns how many were handled (0 or 1)."""
        block = self.block_ms if block_ms is None else block_ms
        if not self._setup or self._recover:
            self.setup()
        k, c = self.conn.keys, self.conn.client
        c.set(k.planner_alive(self.name), str(os.getpid()), px=max(3 * block, 5000))
        now = time.monotonic()
        if now - self._last_claim > self.claim_idle_ms / 2000:
            self._last_claim = now
            self._claim_all(k.instructions, PLANNER_GROUP, self.claim_idle_ms)
        entries = self._read(k.instructions, PLANNER_GROUP, block, claim_from_others=False)
        handled = 0
        for entry_id, fields in entries:
            if self.handle(entry_id, fields):
                handled += 1
            else:  # it waits for the executor: read it again once a record is stored
                self._wait_for_record(block)
        return handled

    def _wait_for_record(self, block_ms: int) -> None:
        """Block until a run record is stored (or ``block_ms``), then re-check."""
        k, c = self.conn.keys, self.conn.client
        last = c.xrevrange(k.records, count=1)
        last_id = last[0][0] if last else "0-0"
        if executor_idle(self.conn) or block_ms <= 0:
            return
        c.xread({k.records: last_id}, count=1, block=block_ms)

    def handle(self, entry_id: str, fields: dict[str, str]) -> bool:
        """Plan one queued job (or forward a queued plan); False when it must wait
        for the executor (the entry stays pending and is read again first)."""
        k, c = self.conn.keys, self.conn.client
        job_id = fields.get("id") or m.new_id()
        held_before = fields.get("kind") is None and c.exists(k.question(job_id))
        if held_before or c.exists(k.plan(job_id)):  # planned before a crash, not acknowledged
            pipe = c.pipeline(transaction=True)
            self._done(pipe, k.instructions, PLANNER_GROUP, entry_id)
            pipe.execute()
            return True
        if fields.get("kind") == m.Source.PLAN.value:
            # a plan queued with submit --plan or published on json_commands: forwarded
            # as it is, in submission order; the executor parses and validates it
            source = (
                m.Source.JSON_COMMANDS
                if fields.get("source") == m.Source.JSON_COMMANDS.value
                else m.Source.PLAN
            )
            self._publish(entry_id, job_id, source, fields.get("data") or "{}", None)
            return True
        if fields.get("kind") == m.PLANNED:
            # planned and previewed by a dashboard or shell: forwarded in submission order;
            # the executor validates it again on the cell as it is then
            self._publish(entry_id, job_id, m.Source.INSTRUCTION, fields.get("data") or "{}", None)
            return True
        if not self.plan_ahead and not executor_idle(self.conn):
            # a job before this one is still queued or running: plan on the scene it leaves
            self._recover = True
            return False
        attempts = self._attempt(k.instructions, entry_id)
        instruction = fields.get("instruction", "")
        asked = questions.held(self.conn, job_id) if fields.get("kind") == m.ANSWER else None
        if asked is not None:
            instruction = str(asked.get("instruction") or "")
        dead: str | None = None
        if attempts > MAX_DELIVERIES:
            dead = (
                f"the planner stopped {attempts - 1} times while planning this instruction; "
                f"it was moved to the dead-letter stream {k.dead!r} and is not planned again"
            )
            result = self._refusal(dead, 0.0)
        elif fields.get("kind") == m.ANSWER:
            result = self._answered(asked, fields.get("answer"))
        else:
            try:
                instruction = check_instruction(instruction)
            except InputLimitError as exc:
                result = self._refusal(str(exc), 0.0)
                instruction = displayable(instruction)  # echoed in the record, readable
            else:
                result = self._plan(
                    fields.get("planner") or None,
                    lambda planner, scene, history: planner.plan(instruction, scene, history),
                )
        if len(instruction) > 4000:  # an over-long instruction is not copied everywhere
            instruction = instruction[:4000] + "..."
        if fields.get("ask") and dead is None and result.refused and result.question is not None:
            self._hold(entry_id, job_id, instruction, result, fields.get("planner") or None)
            return True
        payload = {"instruction": instruction, **m.result_to_json(result)}
        self._publish(
            entry_id,
            job_id,
            m.Source.INSTRUCTION,
            m.dumps(payload),
            result,
            dead=(dead, fields) if dead else None,
        )
        return True

    def _hold(
        self,
        entry_id: str,
        job_id: str,
        instruction: str,
        result: PlanResult,
        planner: str | None,
    ) -> None:
        """Hold the job on its question (nothing goes to the executor) and acknowledge
        the instruction: one transaction."""
        k, c = self.conn.keys, self.conn.client
        pipe = c.pipeline(transaction=True)
        questions.hold(pipe, k, job_id, instruction, result, planner)
        self._done(pipe, k.instructions, PLANNER_GROUP, entry_id)
        pipe.execute()
        log.info("%s: job %s asks a question", self.name, job_id)

    def _answered(self, asked: JSON | None, given_text: str | None) -> PlanResult:
        """The plan of an answer: the chosen choice (or typed instruction) re-planned."""
        try:
            given = m.loads(given_text)
            reply = given["answer"]
            question = Question.from_dict(asked["question"]) if asked else None
        except (ValueError, KeyError, TypeError):
            return self._refusal("the answer cannot be read", 0.0)
        if question is None:
            return self._refusal("the question this answer is for is gone (expired)", 0.0)
        requested = asked.get("planner") if asked else None
        if isinstance(reply, int) and not isinstance(reply, bool):
            return self._plan(
                requested,
                lambda planner, scene, history: plan_choice(
                    planner, None, question, reply, scene, history
                ),
            )
        return self._plan(
            requested,
            lambda planner, scene, history: plan_typed(
                planner, question, str(reply), scene, history
            ),
        )

    def _publish(
        self,
        entry_id: str,
        job_id: str,
        source: m.Source,
        data: str,
        result: PlanResult | None,
        dead: tuple[str, dict[str, str]] | None = None,
    ) -> None:
        """Publish the plan, store ``P plan:<id>`` and acknowledge the job: one transaction."""
        k, c = self.conn.keys, self.conn.client
        pipe = c.pipeline(transaction=True)
        pipe.set(k.plan(job_id), data, ex=JOB_TTL_S)
        pipe.xadd(k.plans, {"id": job_id, "source": source.value, "data": data})
        job = {"status": m.JobStatus.PLANNED.value, "planned_at": f"{time.time():.6f}"}
        if result is not None:
            job["refused"] = int(result.refused)
        pipe.hset(k.job(job_id), mapping=job)
        if dead is not None:
            self._dead_letter(pipe, k.instructions, entry_id, dead[1], dead[0])
        self._done(pipe, k.instructions, PLANNER_GROUP, entry_id)
        pipe.execute()
        what = "forwarded" if result is None else ("refused" if result.refused else "ok")
        log.info("%s: planned %s (%s)", self.name, job_id, what)

    def _refusal(self, reason: str, seconds: float) -> PlanResult:
        return PlanResult.refusal(reason, planner=type(self.planner).__name__, seconds=seconds)

    def _plan(
        self,
        requested: str | None,
        call: Callable[[InstructionPlanner, JSON | None, list[JSON]], PlanResult],
    ) -> PlanResult:
        """``call(planner, scene map, history)`` with the service's planner (or the one the
        job asks for), on the scene and history as they are now; never raises."""
        c, k = self.conn.client, self.conn.keys
        scene = m.loads(c.get(k.scene))
        history = planner_history(self.conn)
        t0 = time.perf_counter()
        planner = self.planner
        try:
            if requested is not None:
                if self.select is None:
                    raise PlanningError(
                        f"the job asks for the {requested!r} planner, but planner service "
                        f"{self.name!r} serves only its own; start it with --planner {requested}"
                    )
                planner = self.select(requested)
            result = call(planner, scene, history)
            if not isinstance(result, PlanResult):
                raise TypeError(f"planner returned {type(result).__name__}, not PlanResult")
            return result
        except PlanningError as exc:
            reason = str(exc)
        except LangrobotError as exc:  # the requested planner is not available here
            reason = f"planner {requested!r} is not available: {exc}"
        except Exception as exc:  # a planner bug must not kill the service
            log.exception("%s: planner raised", self.name)
            reason = f"the planner failed: {type(exc).__name__}: {exc}"
        return self._refusal(reason, time.perf_counter() - t0)
