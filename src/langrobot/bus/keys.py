"""The Redis key layout (docs/redis.md "Key layout"). Every key starts with the prefix."""

from __future__ import annotations

from dataclasses import dataclass

PLANNER_GROUP = "planners"
"""Consumer group on the instructions stream."""
EXECUTOR_GROUP = "executors"
"""Consumer group on the plans stream."""
JSON_COMMANDS = "json_commands"
"""The thesis's pub/sub channel for plan JSON (not prefixed, as in the thesis)."""


@dataclass(frozen=True)
class Keys:
    """Names of every key and channel of one cell (see docs/redis.md)."""

    prefix: str = "langrobot:"
    """Prepended to every key name."""

    def _k(self, name: str) -> str:
        return f"{self.prefix}{name}"

    # streams (durable work, consumer groups)
    @property
    def instructions(self) -> str:
        return self._k("instructions")

    @property
    def plans(self) -> str:
        return self._k("plans")

    @property
    def events(self) -> str:
        return self._k("events")

    @property
    def records(self) -> str:
        return self._k("records")

    def moves(self, session: str) -> str:
        """The move history of one cell session (``langrobot.bus.history``)."""
        return self._k(f"moves:{session}")

    @property
    def moves_before_sessions(self) -> str:
        """The one history every cell shared before cell sessions; deleted when one starts."""
        return self._k("moves")

    @property
    def cell_session(self) -> str:
        """String: the id of the current cell session (whose history planners see)."""
        return self._k("cell_session")

    @property
    def dead(self) -> str:
        """Dead-letter stream: messages that crashed a consumer too often (not retried)."""
        return self._k("dead")

    @property
    def attempts(self) -> str:
        """Hash ``<stream>|<entry id>`` -> how often a consumer started handling the entry."""
        return self._k("attempts")

    # per job (one instruction or one published plan)
    def job(self, job_id: str) -> str:
        return self._k(f"job:{job_id}")

    def plan(self, job_id: str) -> str:
        return self._k(f"plan:{job_id}")

    def record(self, job_id: str) -> str:
        return self._k(f"record:{job_id}")

    def running(self, job_id: str) -> str:
        return self._k(f"running:{job_id}")

    def reply(self, job_id: str) -> str:
        return self._k(f"reply:{job_id}")

    def stop(self, job_id: str) -> str:
        return self._k(f"stop:{job_id}")

    def question(self, job_id: str) -> str:
        """String (JSON): the question a job waits on (``langrobot.bus.questions``)."""
        return self._k(f"question:{job_id}")

    @property
    def asking(self) -> str:
        """Sorted set: the jobs that wait for an answer, scored by when they asked."""
        return self._k("asking")

    def answer(self, job_id: str) -> str:
        """String (JSON), set once (``SET NX``): the answer that won."""
        return self._k(f"answer:{job_id}")

    # the cell's live state
    @property
    def scene(self) -> str:
        return self._k("scene")

    @property
    def blackboard(self) -> str:
        return self._k("blackboard")

    @property
    def tree(self) -> str:
        return self._k("tree")

    @property
    def current(self) -> str:
        return self._k("current")

    @property
    def pace(self) -> str:
        """String: the cell's pace ``{"speed", "paused"}`` (``langrobot.runtime.Pace``)."""
        return self._k("pace")

    # camera frames for dashboards (see docs/redis.md "Camera frames")
    def camera(self, view: str) -> str:
        return self._k(f"camera:{view}")

    @property
    def camera_info(self) -> str:
        """Hash: view -> the latest frame's metadata (without the image), cheap to poll."""
        return self._k("camera:info")

    @property
    def camera_watch(self) -> str:
        """Set (with a short TTL) while someone watches the camera; frames are rendered only then."""
        return self._k("camera:watch")

    def preview(self, preview_id: str) -> str:
        return self._k(f"preview:{preview_id}")

    # services
    @property
    def executor_lock(self) -> str:
        return self._k("executor:lock")

    def planner_alive(self, name: str) -> str:
        return self._k(f"planner:alive:{name}")

    @property
    def json_channel(self) -> str:
        """The plan channel of this cell: the thesis's bare ``json_commands`` for the
        default prefix, ``<prefix>json_commands`` for any other (so that cells sharing
        a server do not all execute one published plan)."""
        return JSON_COMMANDS if self.prefix == "langrobot:" else self._k(JSON_COMMANDS)

    @property
    def notify(self) -> str:
        """Pub/sub channel: ``{"type": "record", "id": ...}`` etc. (notifications only)."""
        return self._k("notify")
