"""Camera frames for dashboards: the executor publishes JPEG images to Redis while someone watches.

A watcher (a dashboard) sets ``P camera:watch`` with a short TTL and refreshes
it while it shows the camera. The executor's :class:`FrameFeed` looks at that
key at most every ``watch_poll_s`` (one ``EXISTS``) and, only while it is set,
renders every view of its :class:`FrameSource` at most ``max_hz`` times per wall
second, after a tick, into ``P camera:<view>``, and once more when the run ends
(so an idle dashboard shows how the cell was left). A run nobody watches pays one
``EXISTS`` every half second and renders nothing.

Frames are rendered in the thread that ticks the tree (the cell's OpenGL
context belongs to it); a :class:`FrameSource` never steps the simulation.
"""

from __future__ import annotations

import base64
import contextlib
import logging
import time
from collections.abc import Callable
from typing import Protocol

import cv2
import numpy as np

from langrobot.bus import messages as m
from langrobot.bus.connection import CONNECTION_ERRORS, Connection
from langrobot.runtime import JSON, ExecutionHooks, PlanExecutor, PlanResult

log = logging.getLogger(__name__)

WATCH_TTL_S = 5.0
"""How long one :func:`watch_camera` call keeps the frames coming."""
DEFAULT_MAX_HZ = 12.0
"""Default bound on frames per wall second (all views together count as one frame): above
10, so a run paced at real time (a tick every 0.1 s of wall) publishes after every tick,
and at x2 or x10 still about 10 frames a second."""


class FrameSource(Protocol):
    """Renders pictures of a cell for people (``langrobot.cell.views.CellViews``)."""

    views: tuple[str, ...]
    """The names of the views it renders (``overhead``, ``perspective``)."""

    def render(self, view: str) -> np.ndarray:
        """An (H, W, 3) uint8 RGB image of ``view`` as the cell is now."""
        ...

    def time(self) -> float:
        """The cell's simulated time."""
        ...

    def close(self) -> None:
        """Free the renderers (from the thread that rendered)."""
        ...


def chain_hooks(*hooks: ExecutionHooks | None) -> ExecutionHooks:
    """One :class:`ExecutionHooks` calling each of ``hooks`` in turn (``None`` skipped);
    it stops when any of them asks to."""
    present = [h for h in hooks if h is not None]

    def on_event(event: JSON) -> None:
        for h in present:
            h.on_event(event)

    def on_tick(tick: JSON) -> None:
        for h in present:
            h.on_tick(tick)

    def should_stop() -> bool:
        return any(h.should_stop() for h in present)

    def wants_snapshot() -> bool:
        return any(h.wants_snapshot() for h in present)

    pacing = [h for h in present if h.paces]
    extra = {"pace": pacing[0].pace} if pacing else {}  # the first that paces sets the pace
    return ExecutionHooks(
        on_event=on_event,
        on_tick=on_tick,
        should_stop=should_stop,
        wants_snapshot=wants_snapshot,
        **extra,
    )


def encode_jpeg(rgb: np.ndarray, quality: int = 80) -> bytes:
    ok, buf = cv2.imencode(
        ".jpg", cv2.cvtColor(rgb, cv2.COLOR_RGB2BGR), [cv2.IMWRITE_JPEG_QUALITY, quality]
    )
    if not ok:  # pragma: no cover - OpenCV always encodes a uint8 image
        raise ValueError("JPEG encoding failed")
    return buf.tobytes()


class FrameFeed:
    """Publishes camera frames of ``source`` to ``conn`` while someone watches.

    Args:
        conn: the bus.
        source: what renders the views.
        max_hz: at most this many frames (every view once) per wall second.
        watch_poll_s: look at ``P camera:watch`` at most this often.
        quality: JPEG quality.
        clock: wall clock (monotonic seconds); tests pass their own.
    """

    def __init__(
        self,
        conn: Connection,
        source: FrameSource,
        *,
        max_hz: float = DEFAULT_MAX_HZ,
        watch_poll_s: float = 0.5,
        quality: int = 80,
        clock: Callable[[], float] = time.monotonic,
    ) -> None:
        if max_hz <= 0:
            raise ValueError(f"max_hz must be positive, got {max_hz}")
        self.conn = conn
        self.source = source
        self.min_interval = 1.0 / max_hz
        self.watch_poll_s = watch_poll_s
        self.quality = quality
        self.clock = clock
        self.published = 0
        """How many frames (all views) this feed has published."""
        self._last_frame = -float("inf")
        self._last_poll = -float("inf")
        self._watched = False

    def watched(self, *, fresh: bool = False) -> bool:
        """Whether a watcher's key is set (looked up at most every ``watch_poll_s``, or now
        with ``fresh``)."""
        now = self.clock()
        if fresh or now - self._last_poll >= self.watch_poll_s:
            self._last_poll = now
            try:
                self._watched = bool(self.conn.client.exists(self.conn.keys.camera_watch))
            except CONNECTION_ERRORS:
                self._watched = False
        return self._watched

    def on_tick(self, tick: JSON | None = None) -> None:
        """After a tick: publish a frame if someone watches and the rate allows."""
        if not self.watched():
            return
        if self.clock() - self._last_frame < self.min_interval:
            return
        self.publish(tick=(tick or {}).get("tick"))

    def publish(self, tick: int | None = None) -> None:
        """Render every view now and store it (whether or not anyone watches)."""
        self._last_frame = self.clock()
        self.published += 1
        k, c = self.conn.keys, self.conn.client
        try:
            sim_time = round(float(self.source.time()), 3)
            pipe = c.pipeline(transaction=False)
            for view in self.source.views:
                jpeg = encode_jpeg(self.source.render(view), self.quality)
                meta = {
                    "view": view,
                    "seq": self.published,
                    "tick": tick,
                    "sim_time": sim_time,
                    "wall_time": round(time.time(), 3),
                }
                jpeg_text = base64.b64encode(jpeg).decode("ascii")
                pipe.set(k.camera(view), m.dumps({**meta, "jpeg": jpeg_text}))
                pipe.hset(k.camera_info, view, m.dumps(meta))
            pipe.execute()
        except CONNECTION_ERRORS as exc:
            log.debug("camera frame not published: %s", exc)
        except Exception:  # a picture must never break a run
            log.exception("camera frame rendering failed")

    def hooks(self) -> ExecutionHooks:  # a frame needs the tick's number only
        return ExecutionHooks(on_tick=self.on_tick, wants_snapshot=lambda: False)


class WatchedExecutor:
    """A :class:`PlanExecutor` that publishes camera frames of its runs (see :class:`FrameFeed`).

    ``inner`` is the executor it wraps; everything else is passed through.
    """

    def __init__(self, inner: PlanExecutor, feed: FrameFeed) -> None:
        self.inner = inner
        self.feed = feed

    def execute(
        self,
        plan: JSON,
        *,
        instruction: str | None = None,
        planning: PlanResult | None = None,
        hooks: ExecutionHooks | None = None,
    ) -> JSON:
        try:
            return self.inner.execute(
                plan,
                instruction=instruction,
                planning=planning,
                hooks=chain_hooks(hooks, self.feed.hooks()),
            )
        finally:
            if self.feed.watched(fresh=True):  # how the run left the cell, for the watchers
                self.feed.publish()

    def scene_map(self) -> JSON:
        return self.inner.scene_map()


def watch_camera(conn: Connection, ttl_s: float = WATCH_TTL_S) -> None:
    """Ask the executor for camera frames for the next ``ttl_s`` seconds."""
    conn.client.set(conn.keys.camera_watch, f"{time.time():.3f}", px=int(ttl_s * 1000))


def camera_info(conn: Connection) -> dict[str, JSON]:
    """View -> the latest frame's metadata (``seq``, ``tick``, ``sim_time``, ...)."""
    out = {}
    for view, text in conn.client.hgetall(conn.keys.camera_info).items():
        with contextlib.suppress(ValueError):
            meta = m.loads(text)
            if isinstance(meta, dict):
                out[view] = meta
    return out


def camera_frame(conn: Connection, view: str) -> tuple[JSON, bytes] | None:
    """The latest frame of ``view``: ``(meta, jpeg bytes)``, or None when there is none."""
    frame = m.loads(conn.client.get(conn.keys.camera(view)))
    if not isinstance(frame, dict) or "jpeg" not in frame:
        return None
    jpeg = base64.b64decode(frame.pop("jpeg"))
    return frame, jpeg
