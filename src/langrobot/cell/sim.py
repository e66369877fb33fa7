"""The simulated cell on MuJoCo: :class:`MujocoCell`.

Stepping mode: simulated time only advances inside :meth:`Operation.advance`
and :meth:`MujocoCell.idle`, in control ticks of ``control_steps`` physics
steps. The arm is a kinematic chain: at every control tick its joint positions
are set to the planned trajectory and its joint velocities to the finite
difference towards the next sample, and the arm joints carry a huge armature
(plus gravity compensation), so contact and weld forces cannot push it off the
plan. Cubes are ordinary dynamic free bodies. The vacuum is a weld equality per
cube, activated with the cube's current relative pose when a cube face is
within a few millimetres under the cup.

Ground truth (cube poses, locations, moves) is for the run record, benchmarks
and tests; the operations never read it.
"""

from __future__ import annotations

import logging
import math
import os
import threading
import time as _walltime
from dataclasses import dataclass

import numpy as np

from langrobot.cell import gl

_GL = gl.configure()  # MuJoCo reads MUJOCO_GL when it is imported: choose it first

try:
    import mujoco
except (ImportError, AttributeError, OSError, RuntimeError) as _exc:  # the GL backend's libraries
    raise gl.no_context_error(_GL, _exc) from _exc

from langrobot.cell.camera import OverheadRenderer  # noqa: E402
from langrobot.cell.interface import (  # noqa: E402
    HELD,
    LOOSE,
    CameraFrame,
    Cell,
    CellTruth,
    Operation,
    TruthMove,
)
from langrobot.cell.kinematics import DEFAULT_ARM, ArmGeometry, forward, home_q  # noqa: E402
from langrobot.cell.mjcf import (  # noqa: E402
    DEFAULT_PARAMS,
    SimParams,
    Suction,
    build_mjcf,
    cube_start_poses,
)
from langrobot.cell.support import OFF_TABLE, support_truth  # noqa: E402
from langrobot.cell.trajectory import LineMoves  # noqa: E402
from langrobot.errors import CellError  # noqa: E402
from langrobot.world.layout import DEFAULT_LAYOUT, CellLayout  # noqa: E402
from langrobot.world.locations import ALL_LOCATIONS, Location, Plate, Zone  # noqa: E402
from langrobot.world.scene import MAX_STACK_HEIGHT, SceneSpec  # noqa: E402

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class MotionParams:
    """Heights, thresholds and timing of the pick and place operations (see docs/cell.md)."""

    control_steps: int = 2
    """Physics steps per control tick (the trajectory is sampled once per tick)."""
    travel_margin: float = 0.10
    """Clearance of the travel height above the tallest stack plus a held cube (m)."""
    approach_clearance: float = 0.03
    """Fast vertical approach ends this far above the sensed surface / release height (m)."""
    pick_threshold: float = 0.003
    """Guarded descent stops when the proximity reading drops to this (m)."""
    capture_gap: float = 0.006
    """The vacuum grabs a cube whose face is at most this far under the cup (m)."""
    hold_threshold: float = 0.008
    """A reading at or below this with the vacuum on means a cube is on the cup (m)."""
    contact_shift: float = 0.0015
    """While placing, a change of the cup-to-cube reading by this much means contact (m)."""
    release_clearance: float = 0.0015
    """The held cube is released this far above the requested height (m)."""
    guarded_lift: float = 0.02
    """First part of a lift / retreat done at guarded speed (m)."""
    vacuum_settle: float = 0.10
    """Wait after switching the suction on before lifting (s)."""
    release_settle: float = 0.15
    """Wait after switching the suction off before retreating (s)."""


DEFAULT_MOTION = MotionParams()
"""The default pick-and-place parameters."""


class MujocoCell(Cell):
    """The default robot cell simulated with MuJoCo (also implements ``GroundTruth``).

    Args:
        scene: the cubes and the seed.
        layout: grid geometry; the default cell's by default.
        viewer: open MuJoCo's passive viewer window and keep it in sync.
        render_size: (width, height) of camera frames.
        params: physics and contact parameters.
        motion: pick-and-place parameters.
        arm: arm geometry and limits.
        viewer_speed: with the viewer, pace the simulation at this many simulated
            seconds per wall second (0: no pacing). Without the viewer time is never paced.
    """

    def __init__(
        self,
        scene: SceneSpec,
        layout: CellLayout = DEFAULT_LAYOUT,
        viewer: bool = False,
        render_size: tuple[int, int] = (480, 480),
        params: SimParams = DEFAULT_PARAMS,
        motion: MotionParams = DEFAULT_MOTION,
        arm: ArmGeometry = DEFAULT_ARM,
        viewer_speed: float = 1.0,
    ):
        self.layout = layout
        self.params = params
        self.motion = motion
        self.arm = arm
        self.line_moves = LineMoves()
        """The vertical moves this cell has planned (``trajectory.LineMoves``)."""
        self.render_size = render_size
        if viewer and not os.environ.get("DISPLAY") and os.environ.get("MUJOCO_GL") == "egl":
            raise CellError(
                "the live viewer needs a display: DISPLAY is not set "
                "(run without --viewer, or from a desktop session)"
            )
        self._want_viewer = viewer
        self._viewer = None
        self._viewer_last_sync = 0.0
        self._pace_origin: tuple[float, float] | None = None
        self.viewer_speed = viewer_speed
        """With the viewer: simulated seconds per wall second (0 = as fast as possible)."""
        self._renderer: OverheadRenderer | None = None
        self._renderer_thread: int | None = None
        """The thread whose OpenGL context the renderer has (a context is current in one)."""
        self._model: mujoco.MjModel | None = None
        self._cube_sig: list[tuple[str, str]] | None = None
        self.travel_z = (
            layout.table_top_z
            + layout.plate_thickness
            + (MAX_STACK_HEIGHT + 1) * layout.cube_size
            + motion.travel_margin
        )
        """Tool height for free-space travel: clears a 6-cube stack with a cube held."""
        self.pick_floor_z = layout.table_top_z + layout.cube_size - 0.01
        """Lowest tool height of a guarded descent (below a cube on the bare table)."""
        self.reset(scene)

    # ------------------------------------------------------------------ setup

    def reset(self, scene: SceneSpec | None = None) -> None:
        """Rebuild (or reset) the simulation from ``scene`` (default: the current one).

        The arm goes home, the vacuum off, cubes to their seeded start poses;
        the cubes settle for a moment and the clock restarts at 0. The same
        scene (including seed) always gives the same simulation.
        """
        if scene is None:
            scene = self.scene
        self.scene = scene
        sig = [(c.id, c.color.value) for c in scene.cube_specs()]
        if self._model is None or sig != self._cube_sig:
            self._build(scene)
            self._cube_sig = sig
        m, d = self.model, self.data
        mujoco.mj_resetData(m, d)
        if m.neq:
            m.eq_data[:] = self._eq_data0
            d.eq_active[:] = 0
        starts = cube_start_poses(scene, self.layout)
        for cid, (x, y, z) in starts.items():
            adr = self._cube_qadr[cid]
            d.qpos[adr : adr + 7] = (x, y, z, 1.0, 0.0, 0.0, 0.0)
        self._q_cmd = home_q(self.arm)
        d.qpos[self._arm_qadr] = self._q_cmd
        self._vacuum = False
        self._attached: str | None = None
        self._hold_gap: float | None = None
        self._active_op: Operation | None = None
        self._move_log: list[dict] = []
        mujoco.mj_forward(m, d)
        self._settle(0.3)
        d.time = 0.0
        mujoco.mj_forward(m, d)
        self._sync_viewer(force=True)

    def _build(self, scene: SceneSpec) -> None:
        xml = build_mjcf(scene, self.layout, self.arm, self.params, self.render_size)
        self.mjcf = xml
        """The generated MJCF document."""
        self.close_viewer()
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None
        m = mujoco.MjModel.from_xml_string(xml)
        self._model = m
        self.data = mujoco.MjData(m)
        self._arm_qadr = _index([m.jnt_qposadr[m.joint(f"j{i}").id] for i in range(1, 7)])
        self._arm_vadr = _index([m.jnt_dofadr[m.joint(f"j{i}").id] for i in range(1, 7)])
        self._cube_ids = [c.id for c in scene.cube_specs()]
        self._cube_colors = {c.id: c.color.value for c in scene.cube_specs()}
        self._cube_body = {cid: m.body(f"cube:{cid}").id for cid in self._cube_ids}
        self._cube_qadr = {cid: m.jnt_qposadr[m.joint(f"cube:{cid}").id] for cid in self._cube_ids}
        self._suction = self.params.suction
        self._weld = (
            {cid: m.equality(f"vacuum:{cid}").id for cid in self._cube_ids}
            if self._suction is Suction.WELD
            else {}
        )
        self._suction_act = m.actuator("suction").id if self._suction is Suction.ADHESION else None
        self._eq_data0 = m.eq_data.copy()
        self._cup_body = m.body("cup").id
        self._tool_site = m.site("tool").id
        self._prox_adr = m.sensor_adr[m.sensor("proximity").id]
        self._cam = m.camera("overhead").id
        if self._want_viewer:
            from mujoco import viewer as mj_viewer

            self._viewer = mj_viewer.launch_passive(m, self.data)

    @property
    def model(self) -> mujoco.MjModel:
        """The compiled MuJoCo model."""
        assert self._model is not None
        return self._model

    @property
    def control_dt(self) -> float:
        """Simulated seconds per control tick."""
        return self.params.timestep * self.motion.control_steps

    def close_viewer(self) -> None:
        """Close the viewer window if one is open."""
        if self._viewer is not None:
            self._viewer.close()
            self._viewer = None

    def close(self) -> None:
        """Release the renderer and the viewer."""
        self.close_viewer()
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None

    def __enter__(self) -> MujocoCell:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    # --------------------------------------------------------------- stepping

    def tick(self, q_next: np.ndarray, steps: int | None = None) -> None:
        """One control tick: move the arm from the current command to ``q_next``.

        Used by the operations; steps ``control_steps`` physics steps (or ``steps``).
        """
        m, d = self.model, self.data
        n = self.motion.control_steps if steps is None else steps
        d.qpos[self._arm_qadr] = self._q_cmd
        d.qvel[self._arm_vadr] = (q_next - self._q_cmd) / (n * self.params.timestep)
        mujoco.mj_step(m, d, n)
        self._q_cmd = np.array(q_next, dtype=float)
        if self._vacuum and self._attached is None:
            self._try_attach()
        self._sync_viewer()

    def _settle(self, seconds: float) -> None:
        steps = max(1, math.ceil(seconds / self.params.timestep - 1e-6))
        full, rest = divmod(steps, self.motion.control_steps)
        for _ in range(full):
            self.tick(self._q_cmd)
        if rest:
            self.tick(self._q_cmd, rest)

    def idle(self, sim_seconds: float) -> None:
        """Let time pass with the arm holding its commanded pose (whole physics steps, >= 1)."""
        self._settle(sim_seconds)

    def time(self) -> float:
        """Simulated seconds since the last reset."""
        return float(self.data.time)

    def _sync_viewer(self, force: bool = False) -> None:
        """Show the state in the viewer (~60 Hz) and pace the simulation to ``viewer_speed``."""
        if self._viewer is None:
            return
        now = _walltime.monotonic()
        if self._pace_origin is None or force:
            self._pace_origin = (now, self.time())
        if self.viewer_speed > 0:
            wall0, sim0 = self._pace_origin
            ahead = (self.time() - sim0) / self.viewer_speed - (now - wall0)
            if ahead > 0:
                _walltime.sleep(ahead)  # only with a live viewer: watchable motion
                now = _walltime.monotonic()
        if force or now - self._viewer_last_sync > 1 / 60:
            if not self._viewer.is_running():
                self._viewer = None
                return
            self._viewer.sync()
            self._viewer_last_sync = now

    # ------------------------------------------------------- arm state, tool

    def commanded_q(self) -> np.ndarray:
        """The arm's commanded joint positions (rad), a copy."""
        return self._q_cmd.copy()

    def joint_positions(self) -> np.ndarray:
        """The arm's simulated joint positions (rad)."""
        return self.data.qpos[self._arm_qadr].copy()

    def tool_pose(self) -> tuple[np.ndarray, np.ndarray]:
        """Commanded tool point and rotation from forward kinematics (proprioception)."""
        return forward(self._q_cmd, self.arm)

    def tool_site_pose(self) -> tuple[np.ndarray, np.ndarray]:
        """The simulated cup face position and rotation (MuJoCo's forward kinematics)."""
        d = self.data
        return d.site_xpos[self._tool_site].copy(), d.site_xmat[self._tool_site].reshape(
            3, 3
        ).copy()

    # ---------------------------------------------------------- sensors, vacuum

    def proximity(self) -> float | None:
        """Rangefinder distance along the tool axis (m), None when nothing is in range."""
        mujoco.mj_forward(self.model, self.data)
        r = float(self.data.sensordata[self._prox_adr])
        if r < 0 or r >= self.params.proximity_range:
            return None
        return r

    def holding(self) -> bool:
        """Vacuum on and the proximity sensor sees a cube against the cup.

        "A cube" means the surface the sensor sees, at the tool height minus the
        reading, is higher than a bare table or plate (known table geometry).
        """
        if not self._vacuum:
            return False
        r = self.proximity()
        if r is None or r > self.motion.hold_threshold:
            return False
        # what the sensor sees right at the cup must be higher than a bare table or plate
        tool_z = float(self.tool_pose()[0][2])
        lay = self.layout
        return tool_z - r > lay.table_top_z + lay.plate_thickness + lay.cube_size / 2

    def vacuum(self) -> bool:
        """Whether the suction is on."""
        return self._vacuum

    def set_vacuum(self, on: bool) -> None:
        """Switch the suction. On: grabs a cube face lying flat within a few mm under the cup."""
        on = bool(on)
        if self._suction_act is not None:
            self.data.ctrl[self._suction_act] = 1.0 if on else 0.0
        if on and not self._vacuum:
            self._vacuum = True
            self._hold_gap = None
            self._try_attach()
        elif not on and self._vacuum:
            self._vacuum = False
            if self._attached is not None:
                if self._weld:
                    self.data.eq_active[self._weld[self._attached]] = 0
                log.debug("released %s at t=%.3f", self._attached, self.time())
                for rec in reversed(self._move_log):
                    if rec["cube"] == self._attached and rec["released"] is None:
                        rec["released"] = self.time()
                        break
                self._attached = None
            self._hold_gap = None

    def _try_attach(self) -> None:
        """Weld the cube whose face is flat under the cup within ``capture_gap``, if any."""
        m, d = self.model, self.data
        mujoco.mj_kinematics(m, d)
        tp = d.site_xpos[self._tool_site]
        tr = d.site_xmat[self._tool_site].reshape(3, 3)
        axis = tr[:, 2]
        half = self.layout.cube_size / 2
        best: tuple[float, str] | None = None
        for cid in self._cube_ids:
            b = self._cube_body[cid]
            c = d.xpos[b]
            r = d.xmat[b].reshape(3, 3)
            align = r.T @ (-axis)  # cube-frame direction towards the cup
            k = int(np.argmax(np.abs(align)))
            if abs(align[k]) < math.cos(math.radians(15)):
                continue
            face = c + r[:, k] * math.copysign(half, align[k])
            rel = face - tp
            gap = float(rel @ axis)
            lateral = float(np.linalg.norm(rel - gap * axis))
            fits = -0.002 <= gap <= self.motion.capture_gap
            fits = fits and lateral <= 0.4 * self.layout.cube_size
            if fits and (best is None or gap < best[0]):
                best = (gap, cid)
        if best is None:
            return
        gap, cid = best
        b = self._cube_body[cid]
        cup_pos, cup_quat = d.xpos[self._cup_body], d.xquat[self._cup_body]
        cup_rot = d.xmat[self._cup_body].reshape(3, 3)
        rel_pos = cup_rot.T @ (d.xpos[b] - cup_pos)
        inv = np.zeros(4)
        mujoco.mju_negQuat(inv, cup_quat)
        rel_quat = np.zeros(4)
        mujoco.mju_mulQuat(rel_quat, inv, d.xquat[b])
        picked_from = self.truth().location_of(cid)
        if self._weld:
            e = self._weld[cid]
            m.eq_data[e, 0:3] = 0.0
            m.eq_data[e, 3:6] = rel_pos
            m.eq_data[e, 6:10] = rel_quat
            d.eq_active[e] = 1
        self._attached = cid
        self._hold_gap = gap
        self._move_log.append({"cube": cid, "from": picked_from, "released": None, "to": None})
        for rec in self._move_log[:-1]:
            if rec["cube"] == cid and rec["to"] is None:
                rec["to"] = picked_from
        log.debug("vacuum grabbed %s (gap %.4f m) at t=%.3f", cid, gap, self.time())

    # ------------------------------------------------------------ operations

    def _activate(self, op: Operation) -> None:
        """Make ``op`` the running operation, cancelling an unfinished other one."""
        prev = self._active_op
        if prev is not None and prev is not op and not prev.result.done:
            log.warning("starting a new operation cancels the unfinished previous one")
            prev.cancel()
        self._active_op = op

    def pick(self, x: float, y: float) -> Operation:
        """Sensor-guided vacuum pick at (x, y); see :class:`langrobot.cell.operations.PickOp`."""
        from langrobot.cell.operations import PickOp

        return PickOp(self, x, y)

    def place(self, x: float, y: float, release_z: float) -> Operation:
        """Place the held cube with its bottom face at ``release_z`` at (x, y), then release."""
        from langrobot.cell.operations import PlaceOp

        return PlaceOp(self, x, y, release_z)

    def move_tool(self, x: float, y: float, z: float) -> Operation:
        """Move the cup face to (x, y, z), tool down: travel height, above, vertical descent."""
        from langrobot.cell.operations import MoveToolOp

        return MoveToolOp(self, x, y, z)

    def go_home(self) -> Operation:
        """Move to the home pose (arm turned to -y, out of the camera's view)."""
        from langrobot.cell.operations import HomeOp

        return HomeOp(self)

    # ---------------------------------------------------------------- camera

    def check_rendering(self) -> None:
        """Open the camera's OpenGL context now, so that a backend that cannot render
        fails at start-up with a ``CellError`` naming ``MUJOCO_GL``. The renderer is kept
        for the captures of this thread (opening one costs several captures)."""
        self._camera_renderer()

    def capture(self) -> CameraFrame:
        """Render the overhead camera: RGB and metric depth, with the intrinsics."""
        m, d = self.model, self.data
        renderer = self._camera_renderer()
        mujoco.mj_forward(m, d)
        return renderer.render(d, self.time())

    def _camera_renderer(self) -> OverheadRenderer:
        """The overhead camera's renderer for the calling thread: a renderer opened in
        another thread (the check at start-up, then the cell driven from a thread of its
        own) is replaced, since its context is current there."""
        thread = threading.get_ident()
        if self._renderer is not None and self._renderer_thread != thread:
            self._renderer.close()
            self._renderer = None
        if self._renderer is None:
            w, h = self.render_size
            self._renderer = OverheadRenderer(self.model, self._cam, w, h)
            self._renderer_thread = thread
        return self._renderer

    # ----------------------------------------------------------- ground truth

    def cube_poses(self) -> dict[str, tuple[np.ndarray, np.ndarray]]:
        """Ground truth: cube id -> (position (3,), quaternion (w, x, y, z))."""
        d = self.data
        return {cid: (d.xpos[b].copy(), d.xquat[b].copy()) for cid, b in self._cube_body.items()}

    def cube_colors(self) -> dict[str, str]:
        """Cube id -> colour name."""
        return dict(self._cube_colors)

    def attached_cube(self) -> str | None:
        """Ground truth: the cube welded to the cup, if any."""
        return self._attached

    def truth(self) -> CellTruth:
        """Ground truth by physical support (``GroundTruth``): see :mod:`langrobot.cell.support`."""
        mujoco.mj_kinematics(self.model, self.data)
        return support_truth(self.cube_poses(), self._cube_colors, self._attached, self.layout)

    def truth_moves(self) -> list[TruthMove]:
        """Each cube released somewhere other than where it was gripped (``GroundTruth``).

        ``dest`` is where the cube rested when it was next gripped, or where it rests now.
        """
        out: list[TruthMove] = []
        now: CellTruth | None = None
        for rec in self._move_log:
            if rec["released"] is None:
                continue  # still held
            to = rec["to"]
            if to is None:
                now = now or self.truth()
                to = now.location_of(rec["cube"])
            if to != rec["from"]:
                out.append(TruthMove(rec["cube"], self._cube_colors[rec["cube"]], rec["from"], to))
        return out

    def cube_locations(self) -> dict[Location | str, list[str]]:
        """Ground truth: location -> cube ids bottom -> top (all nine locations).

        Extra keys ``"loose"`` (neither in a plate's stack nor flat in a zone) and
        ``"held"`` appear only when used.
        """
        truth = self.truth()
        out: dict[Location | str, list[str]] = {
            loc: list(truth.stacks[loc.value]) for loc in ALL_LOCATIONS
        }
        if truth.held is not None:
            out[HELD] = [truth.held]
        if truth.loose:
            out[LOOSE] = [c.id for c in truth.loose]
        return out

    def cube_levels(self) -> dict[str, tuple[str, int]]:
        """Ground truth: cube id -> (location name, stack level: 0 on the surface, 1 on one cube...).

        Level 0 for ``held`` and ``loose`` cubes.
        """
        truth = self.truth()
        return {c.id: (truth.location_of(c.id), c.level) for c in truth.cubes}

    def ground_truth_cubes(self) -> list[dict]:
        """Ground truth, JSON-able: per cube id, colour, location name, level, pos, quat."""
        levels = self.cube_levels()
        out = []
        for cid, (pos, quat) in self.cube_poses().items():
            loc, level = levels[cid]
            out.append(
                {
                    "id": cid,
                    "color": self._cube_colors[cid],
                    "location": loc,
                    "level": level,
                    "pos": [round(float(v), 5) for v in pos],
                    "quat": [round(float(v), 5) for v in quat],
                }
            )
        return out

    def ground_truth_final(self) -> dict[str, list[str]]:
        """Run record ``final``: every location name -> colours (plates bottom -> top)."""
        return self.truth().final()

    def ground_truth_moves(self) -> list[dict[str, str]]:
        """Run record ``moves``: each cube released somewhere other than where it was picked."""
        return [m.as_record() for m in self.truth_moves()]


def location_key(key: Location | str) -> str:
    """The plain string of a :meth:`MujocoCell.cube_locations` key."""
    return key.value if isinstance(key, Zone | Plate) else str(key)


__all__ = [
    "MujocoCell",
    "MotionParams",
    "DEFAULT_MOTION",
    "OFF_TABLE",
    "HELD",
    "LOOSE",
    "location_key",
]


def _index(addresses: list[int]) -> slice | np.ndarray:
    """Addresses into MuJoCo's state arrays: a slice when they are consecutive (the arm's
    are), which numpy reads and writes several times faster than an index array."""
    first = int(addresses[0])
    if [int(a) for a in addresses] == list(range(first, first + len(addresses))):
        return slice(first, first + len(addresses))
    return np.array(addresses)
