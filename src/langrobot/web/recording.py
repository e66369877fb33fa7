"""Recordings of runs: one view of the cell, sampled in simulated time, to MP4 or GIF.

A :class:`Recorder` takes a frame whenever the simulated clock passes the next
multiple of ``1 / fps`` (checked after every tree tick), so the video plays at
the speed the arm moved, whatever the wall time. A tick that jumps over several
frame times repeats its image for each of them. A recording from simulated time
``t0`` to ``t1`` therefore has exactly ``floor((t1 - t0) * fps) + 1`` frames.

MP4 is written with imageio and the ffmpeg binary that ``imageio-ffmpeg`` ships
(H.264, yuv420p: plays in every browser); GIF with Pillow (frames are quantised
to a palette as they come, so a long run stays small in memory). Nothing is
rendered unless a recording was asked for.

Every frame carries an overlay along its bottom edge: the simulated time and the
step the tree is running (``t = 12.3 s   step 4 PlaceCube(red plane)``), so a
shared clip says what the arm is doing.
"""

from __future__ import annotations

import logging
import math
import re
import time
from pathlib import Path
from typing import Literal

import cv2
import numpy as np

from langrobot.bus.frames import FrameSource, chain_hooks
from langrobot.errors import LangrobotError
from langrobot.record import conform
from langrobot.runtime import JSON, ExecutionHooks, PlanExecutor, PlanResult

log = logging.getLogger(__name__)

RecordingFormat = Literal["mp4", "gif"]
FORMATS: tuple[RecordingFormat, ...] = ("mp4", "gif")
DEFAULT_FPS = 10.0
"""Frames per simulated second: one per 0.1 s tick of arm motion."""


class RecordingError(LangrobotError):
    """A recording cannot be written (unknown format, missing encoder, bad path)."""


def recording_format(path: str | Path) -> RecordingFormat:
    """``mp4`` or ``gif`` from a file name, or :class:`RecordingError` naming the choices."""
    suffix = Path(path).suffix.lower().lstrip(".")
    if suffix not in FORMATS:
        raise RecordingError(f"cannot record to {str(path)!r}: the file must end in .mp4 or .gif")
    return suffix  # type: ignore[return-value]


class _GifWriter:
    def __init__(self, path: Path, fps: float) -> None:
        self.path = path
        self.duration_ms = max(20, round(1000 / fps / 10) * 10)  # GIF delays are in 1/100 s
        self.frames: list = []
        self._palette = None

    def append(self, rgb: np.ndarray) -> None:
        from PIL import Image

        image = Image.fromarray(rgb)
        if self._palette is None:  # one palette for the whole GIF: unchanged pixels stay equal
            self._palette = image.quantize(colors=128, dither=Image.Dither.NONE)
            self.frames.append(self._palette)
            return
        self.frames.append(image.quantize(palette=self._palette, dither=Image.Dither.NONE))

    def close(self) -> None:
        if not self.frames:
            return
        first, rest = self.frames[0], self.frames[1:]
        first.save(
            self.path,
            save_all=True,
            append_images=rest,
            duration=self.duration_ms,
            loop=0,
            optimize=False,
            disposal=1,
        )
        self.frames = []


class _Mp4Writer:
    def __init__(self, path: Path, fps: float) -> None:
        try:
            import imageio.v2 as imageio
            import imageio_ffmpeg  # noqa: F401 - provides the ffmpeg binary
        except ImportError:  # pragma: no cover - both are dependencies
            raise RecordingError(
                "MP4 recording needs imageio and imageio-ffmpeg: pip install imageio imageio-ffmpeg "
                "(or record to a .gif)"
            ) from None
        self._writer = imageio.get_writer(
            str(path),
            fps=fps,
            codec="libx264",
            pixelformat="yuv420p",
            quality=6,
            macro_block_size=8,
            ffmpeg_log_level="error",
        )

    def append(self, rgb: np.ndarray) -> None:
        self._writer.append_data(rgb)

    def close(self) -> None:
        self._writer.close()


def running_step(tick: JSON | None) -> str | None:
    """The step a tick's tree is running, labelled with its values (``4 PlaceCube(red plane)``)."""
    nodes = (tick or {}).get("nodes") or []
    for node in nodes[1:]:  # the root is always running while a step is
        if isinstance(node, dict) and node.get("status") == "RUNNING":
            return re.sub(r"\b[a-z_]+=", "", str(node.get("name", "")))
    return None


def overlay(rgb: np.ndarray, text: str) -> np.ndarray:
    """``rgb`` with ``text`` in white on a dark band along its bottom edge (a copy)."""
    out = np.ascontiguousarray(rgb).copy()
    h, w = out.shape[:2]
    scale = max(0.35, h / 600)
    thick = 1 if h < 400 else 2
    (_, th), base = cv2.getTextSize(text, cv2.FONT_HERSHEY_SIMPLEX, scale, thick)
    band = th + base + max(6, h // 60)
    out[h - band :] = (out[h - band :].astype(np.uint16) * 2 // 7).astype(np.uint8)
    cv2.putText(
        out,
        text,
        (max(4, w // 80), h - base - max(3, h // 120)),
        cv2.FONT_HERSHEY_SIMPLEX,
        scale,
        (255, 255, 255),
        thick,
        cv2.LINE_AA,
    )
    return out


class Recorder:
    """Records ``view`` of ``source`` into ``path`` while a plan executes.

    Call :meth:`start` before the run, :meth:`hooks` as (part of) its hooks, and
    :meth:`close` after it. ``frames`` counts the frames written.
    """

    def __init__(
        self,
        path: str | Path,
        source: FrameSource,
        *,
        view: str = "perspective",
        fps: float = DEFAULT_FPS,
    ) -> None:
        if fps <= 0:
            raise RecordingError(f"the recording's frame rate must be positive, got {fps:g}")
        if view not in source.views:
            raise RecordingError(
                f"unknown view {view!r} to record; the views are: {', '.join(source.views)}"
            )
        self.path = Path(path)
        self.format = recording_format(self.path)
        if not self.path.parent.is_dir():
            raise RecordingError(f"cannot record to {str(path)!r}: no such directory")
        self.source = source
        self.view = view
        self.fps = float(fps)
        self.frames = 0
        self.render_seconds = 0.0
        """Wall time spent rendering and encoding (for the docs' cost figure)."""
        self._writer: _GifWriter | _Mp4Writer | None = None
        self._t0 = 0.0
        self.step: str | None = None
        """The running step, as the overlay names it (from the last tick)."""

    def start(self) -> None:
        """Open the file and take the first frame (simulated time ``t0``)."""
        self._writer = (
            _GifWriter(self.path, self.fps)
            if self.format == "gif"
            else _Mp4Writer(self.path, self.fps)
        )
        self._t0 = self.source.time()
        self._write(1)

    def _write(self, copies: int) -> None:
        assert self._writer is not None
        t = time.perf_counter()
        sim = self.source.time() - self._t0
        caption = f"t = {sim:5.1f} s" + (f"   step {self.step}" if self.step else "")
        rgb = overlay(self.source.render(self.view), caption)
        for _ in range(copies):
            self._writer.append(rgb)
        self.frames += copies
        self.render_seconds += time.perf_counter() - t

    def due(self) -> int:
        """How many frames the simulated clock has passed since the last one written."""
        elapsed = self.source.time() - self._t0
        return math.floor(elapsed * self.fps + 1e-6) + 1 - self.frames

    def on_tick(self, tick: JSON | None = None) -> None:
        if self._writer is None:
            return
        if tick is not None and "nodes" in tick:  # a tick without them changed no status
            self.step = running_step(tick)
        n = self.due()
        if n > 0:
            self._write(n)

    def hooks(self) -> ExecutionHooks:
        # frames follow the simulated clock; the running step changes only on a tick that
        # comes with its snapshot, so the writer asks for no other
        return ExecutionHooks(on_tick=self.on_tick, wants_snapshot=lambda: False)

    def close(self) -> JSON:
        """Finish the file; returns ``{"file", "format", "view", "fps", "frames"}``."""
        if self._writer is not None:
            self.on_tick()  # the last partial tick
            self._writer.close()
            self._writer = None
        return {
            "file": str(self.path),
            "format": self.format,
            "view": self.view,
            "fps": self.fps,
            "frames": self.frames,
        }


class RecordingExecutor:
    """A :class:`PlanExecutor` that records each execution that moves the arm.

    Either ``path`` (every execution overwrites that one file: ``langrobot run
    --record``) or ``directory`` (one file per execution, named by time, in
    ``format``: the dashboard's in-process executor). The run record gets a
    ``recording`` field (see :meth:`Recorder.close`); a rejected plan records nothing.
    """

    def __init__(
        self,
        inner: PlanExecutor,
        source: FrameSource,
        *,
        path: str | Path | None = None,
        directory: str | Path | None = None,
        format: RecordingFormat = "mp4",
        view: str = "perspective",
        fps: float = DEFAULT_FPS,
    ) -> None:
        if (path is None) == (directory is None):
            raise ValueError("give exactly one of path and directory")
        self.inner = inner
        self.source = source
        self.path = Path(path) if path is not None else None
        if self.path is not None:
            recording_format(self.path)
        self.directory = Path(directory) if directory is not None else None
        self.format = format
        self.view = view
        self.fps = fps
        self.last: JSON | None = None
        """The ``recording`` field of the last execution (None when nothing was recorded)."""

    def _next_path(self) -> Path:
        if self.path is not None:
            return self.path
        assert self.directory is not None
        self.directory.mkdir(parents=True, exist_ok=True)
        stamp = time.strftime("%Y%m%d-%H%M%S")
        n = 0
        while True:
            candidate = self.directory / f"run-{stamp}-{n}.{self.format}"
            if not candidate.exists():
                return candidate
            n += 1

    def execute(
        self,
        plan: JSON,
        *,
        instruction: str | None = None,
        planning: PlanResult | None = None,
        hooks: ExecutionHooks | None = None,
    ) -> JSON:
        recorder = Recorder(self._next_path(), self.source, view=self.view, fps=self.fps)
        recorder.start()
        try:
            record = self.inner.execute(
                plan,
                instruction=instruction,
                planning=planning,
                hooks=chain_hooks(hooks, recorder.hooks()),
            )
        finally:
            info = recorder.close()
        if record.get("status") == "rejected":
            recorder.path.unlink(missing_ok=True)
            self.last = None
            return record
        record = dict(record)
        record["recording"] = info
        self.last = info
        return conform(record)

    def scene_map(self) -> JSON:
        return self.inner.scene_map()
