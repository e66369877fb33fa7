"""The cell's MuJoCo scene, generated as an MJCF string from the layout and a scene.

Contents: floor, table with the 3 x 3 work area, four thin coloured plates, the
IRB 4600-like arm (visual links, kinematically driven joints) with a suction
cup and a downward rangefinder, one free box body per cube, one (inactive)
weld equality per cube for the vacuum, and the overhead RGB-D camera.

Names used by :mod:`langrobot.cell.sim`: joints ``j1``..``j6``, body ``cup``,
site ``tool`` (cup face, +z = tool axis), sensor ``proximity``, camera
``overhead``, cube bodies ``cube:<id>``, welds ``vacuum:<id>``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from enum import Enum

import numpy as np

from langrobot.cell.kinematics import DEFAULT_ARM, TOOL_IN_FLANGE, ArmGeometry
from langrobot.world.layout import CellLayout
from langrobot.world.locations import Color, Plate
from langrobot.world.placement import initial_positions
from langrobot.world.scene import SceneSpec

CUBE_RGBA: dict[Color, tuple[float, float, float]] = {
    Color.RED: (0.85, 0.08, 0.08),
    Color.GREEN: (0.08, 0.65, 0.12),
    Color.BLUE: (0.08, 0.18, 0.85),
}
"""Cube colours (saturated)."""

PLATE_RGBA: dict[Plate, tuple[float, float, float]] = {
    Plate.RED: (0.95, 0.55, 0.55),
    Plate.GREEN: (0.55, 0.90, 0.55),
    Plate.BLUE: (0.55, 0.65, 0.95),
    Plate.STORAGE: (0.95, 0.85, 0.25),
}
"""Plate colours: paler than the cubes, the storage plate yellow."""

TABLE_RGBA = (0.78, 0.78, 0.76)
"""Table top colour (light grey)."""


class Suction(Enum):
    """How the vacuum cup holds a cube."""

    WELD = "weld"
    """A weld equality per cube, activated with the cube's current relative pose when
    a cube face lies flat within a few mm under the cup (the default: no slip)."""
    ADHESION = "adhesion"
    """A MuJoCo adhesion actuator on the cup: contact-based attraction (kept for comparison)."""


@dataclass(frozen=True)
class SimParams:
    """Physics, contact and camera parameters of the generated scene (see docs/cell.md)."""

    timestep: float = 0.004
    """Physics step (s)."""
    cube_mass: float = 0.10
    """Mass of one cube (kg): 5 cm of hardwood."""
    friction: tuple[float, float, float] = (1.0, 0.01, 0.0005)
    """Sliding, torsional, rolling friction of cubes, plates and table."""
    solref: tuple[float, float] = (0.01, 1.0)
    """Contact time constant (s) and damping ratio."""
    solimp: tuple[float, float, float] = (0.95, 0.99, 0.001)
    """Contact impedance."""
    condim: int = 3
    """Contact dimensionality (3: sliding friction; 4 adds torsional friction, 2x slower)."""
    weld_solref: tuple[float, float] = (0.004, 1.0)
    """Vacuum weld stiffness (must stay >= 2 timesteps)."""
    arm_armature: float = 1000.0
    """Armature of the arm joints: makes the kinematically driven arm immune to contact forces."""
    camera_height: float = 2.6
    """Height of the overhead camera above the floor (m)."""
    camera_fovy: float = 40.0
    """Vertical field of view of the overhead camera (deg)."""
    suction: Suction = Suction.WELD
    """Vacuum model."""
    adhesion_gain: float = 30.0
    """Pull of the adhesion actuator (N), for ``Suction.ADHESION``."""
    adhesion_reach: float = 0.006
    """Distance at which the adhesion actuator starts pulling (geom margin = gap, m)."""
    proximity_range: float = 1.0
    """Range of the proximity sensor (m); beyond it the reading is None."""
    sleep: bool = True
    """MuJoCo's sleeping islands: a cube (or a group of touching cubes) whose speeds stay
    below ``sleep_tolerance`` for 10 physics steps is frozen and skipped by the collision
    detection and the solver until something awake touches it, a weld connects it to the
    cup, or its pose is set (docs/execution.md, issue 24). The arm never sleeps."""
    sleep_tolerance: float = 1e-3
    """Speed below which a cube may fall asleep (m/s; MuJoCo's default)."""


DEFAULT_PARAMS = SimParams()
"""The default cell's physics parameters."""


def _f(*v: float) -> str:
    return " ".join(f"{x:.6g}" for x in v)


def _mat_to_quat(r: np.ndarray) -> tuple[float, float, float, float]:
    w = math.sqrt(max(0.0, 1.0 + r[0, 0] + r[1, 1] + r[2, 2])) / 2
    if w > 1e-6:
        return (
            w,
            (r[2, 1] - r[1, 2]) / (4 * w),
            (r[0, 2] - r[2, 0]) / (4 * w),
            (r[1, 0] - r[0, 1]) / (4 * w),
        )
    # 180 degree rotation: pick the largest diagonal element
    i = int(np.argmax(np.diag(r)))
    j, k = (i + 1) % 3, (i + 2) % 3
    s = math.sqrt(max(0.0, 1.0 + r[i, i] - r[j, j] - r[k, k])) * 2
    q = [0.0, 0.0, 0.0, 0.0]
    q[0] = (r[k, j] - r[j, k]) / s
    q[i + 1] = s / 4
    q[j + 1] = (r[j, i] + r[i, j]) / s
    q[k + 1] = (r[k, i] + r[i, k]) / s
    return (q[0], q[1], q[2], q[3])


def cube_start_poses(scene: SceneSpec, layout: CellLayout) -> dict[str, tuple[float, float, float]]:
    """Start (x, y, z) of each cube centre: seeded (x, y), z from the stack level."""
    xy = initial_positions(scene, layout)
    out: dict[str, tuple[float, float, float]] = {}
    for spec in scene.cube_specs():
        level = spec.level if isinstance(spec.location, Plate) else 0
        x, y = xy[spec.id]
        out[spec.id] = (x, y, layout.cube_center_z(spec.location, level))
    return out


def _arm_xml(arm: ArmGeometry, p: SimParams) -> str:
    """The arm's kinematic tree: visual-only links, cup and rangefinder on the tool."""
    lim = [
        (math.degrees(lo), math.degrees(hi)) for lo, hi in zip(arm.q_min, arm.q_max, strict=True)
    ]
    tq = _mat_to_quat(TOOL_IN_FLANGE)
    cup_r, cup_h = 0.025, 0.03
    holder = arm.tool_length - cup_h
    white = "0.93 0.93 0.91 1"  # ABB graphite white: never mistaken for a cube colour
    dark = "0.2 0.2 0.2 1"
    fa = arm.d4 - 0.45  # where the axis-4 body starts along the forearm
    cup_margin = ""
    if p.suction is Suction.ADHESION:
        cup_margin = f' margin="{p.adhesion_reach:g}" gap="{p.adhesion_reach:g}"'

    def j(name: str, axis: str, rng: tuple[float, float]) -> str:
        return (
            f'<joint name="{name}" axis="{axis}" range="{_f(*rng)}" '
            f'armature="{p.arm_armature:g}" damping="0" limited="true"/>'
        )

    return f"""
    <body name="base" pos="0 0 0">
      <geom class="vis" type="cylinder" size="0.35 0.1" pos="0 0 0.1" rgba="{dark}"/>
      <body name="link1" pos="0 0 0" gravcomp="1"{' sleep="never"' if p.sleep else ""}>
        <inertial pos="0.1 0 0.3" mass="200" diaginertia="10 10 10"/>
        {j("j1", "0 0 1", lim[0])}
        <geom class="vis" type="cylinder" size="0.28 0.16" pos="0.05 0 0.36" rgba="{white}"/>
        <body name="link2" pos="{_f(arm.a1, 0, arm.d1)}" gravcomp="1">
          <inertial pos="0 0 0.5" mass="100" diaginertia="10 10 1"/>
          {j("j2", "0 1 0", lim[1])}
          <geom class="vis" type="capsule" size="0.11" fromto="0 0 0 0 0 {arm.a2:g}" rgba="{white}"/>
          <body name="link3" pos="0 0 {arm.a2:g}" gravcomp="1">
            <inertial pos="0.3 0 0.15" mass="60" diaginertia="1 5 5"/>
            {j("j3", "0 1 0", lim[2])}
            <geom class="vis" type="capsule" size="0.10" fromto="0 0 0 0 0 {arm.a3:g}" rgba="{white}"/>
            <geom class="vis" type="capsule" size="0.09" fromto="-0.2 0 {arm.a3:g} {fa:g} 0 {arm.a3:g}" rgba="{white}"/>
            <body name="link4" pos="{_f(fa, 0, arm.a3)}" gravcomp="1">
              <inertial pos="0.2 0 0" mass="20" diaginertia="0.2 1 1"/>
              {j("j4", "1 0 0", lim[3])}
              <geom class="vis" type="capsule" size="0.07" fromto="0 0 0 {arm.d4 - fa - 0.06:g} 0 0" rgba="{white}"/>
              <body name="link5" pos="{arm.d4 - fa:g} 0 0" gravcomp="1">
                <inertial pos="0 0 0" mass="5" diaginertia="0.05 0.05 0.05"/>
                {j("j5", "0 1 0", lim[4])}
                <geom class="vis" type="cylinder" size="0.06 0.06" quat="0.7071068 0.7071068 0 0" rgba="{dark}"/>
                <body name="link6" pos="0 0 0" gravcomp="1">
                  <inertial pos="0.07 0 0" mass="2" diaginertia="0.01 0.01 0.01"/>
                  {j("j6", "1 0 0", lim[5])}
                  <geom class="vis" type="cylinder" size="0.045 {arm.d6 / 2:g}" pos="{arm.d6 / 2:g} 0 0" quat="0.7071068 0 0.7071068 0" rgba="{dark}"/>
                  <body name="cup" pos="{arm.d6:g} 0 0" quat="{_f(*tq)}" gravcomp="1">
                    <inertial pos="0 0 0.05" mass="1" diaginertia="0.002 0.002 0.002"/>
                    <geom class="vis" type="cylinder" size="0.015 {holder / 2:g}" pos="0 0 {holder / 2:g}" rgba="0.6 0.6 0.6 1"/>
                    <geom name="cup" type="cylinder" size="{cup_r:g} {cup_h / 2:g}" pos="0 0 {holder + cup_h / 2:g}"
                          rgba="0.1 0.1 0.1 1" contype="2" conaffinity="1" friction="{_f(*p.friction)}"
                          solref="{_f(*p.solref)}" solimp="{_f(*p.solimp)}" condim="{p.condim}"{cup_margin}/>
                    <site name="tool" pos="0 0 {arm.tool_length:g}" size="0.004" rgba="1 0 1 1"/>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>"""


def build_mjcf(
    scene: SceneSpec,
    layout: CellLayout,
    arm: ArmGeometry = DEFAULT_ARM,
    params: SimParams = DEFAULT_PARAMS,
    render_size: tuple[int, int] = (480, 480),
) -> str:
    """The complete MJCF document for ``scene`` in ``layout`` (cubes at their start poses)."""
    p = params
    gx, gy = layout.grid_center
    half_table = 1.5 * layout.cell_size + 0.2
    tz = layout.table_top_z
    contact = (
        f'friction="{_f(*p.friction)}" solref="{_f(*p.solref)}" '
        f'solimp="{_f(*p.solimp)}" condim="{p.condim}"'
    )
    plates = []
    for plate, rgb in PLATE_RGBA.items():
        px, py = layout.center_of(plate)
        hs = layout.plate_size / 2
        ht = layout.plate_thickness / 2
        plates.append(
            f'<geom name="plate:{plate.value}" type="box" size="{_f(hs, hs, ht)}" '
            f'pos="{_f(px, py, tz + ht)}" rgba="{_f(*rgb)} 1" {contact}/>'
        )
    cubes = []
    welds = []
    starts = cube_start_poses(scene, layout)
    hc = layout.cube_size / 2
    for spec in scene.cube_specs():
        x, y, z = starts[spec.id]
        rgb = CUBE_RGBA[spec.color]
        cubes.append(
            f'<body name="cube:{spec.id}" pos="{_f(x, y, z)}">'
            f'<freejoint name="cube:{spec.id}"/>'
            f'<geom name="cube:{spec.id}" type="box" size="{_f(hc, hc, hc)}" mass="{p.cube_mass:g}" '
            f'rgba="{_f(*rgb)} 1" {contact}/></body>'
        )
        if p.suction is Suction.WELD:
            welds.append(
                f'<weld name="vacuum:{spec.id}" body1="cup" body2="cube:{spec.id}" '
                f'active="false" solref="{_f(*p.weld_solref)}" torquescale="1"/>'
            )
    actuators = ""
    if p.suction is Suction.ADHESION:
        actuators = (
            f'<actuator><adhesion name="suction" body="cup" ctrlrange="0 1" '
            f'gain="{p.adhesion_gain:g}"/></actuator>'
        )
    w, h = render_size
    off = max(w, h, 640)
    cam_z = p.camera_height
    return f"""<mujoco model="langrobot_cell">
  <compiler angle="degree" autolimits="true"/>
  <option timestep="{p.timestep:g}" integrator="implicitfast" cone="pyramidal" gravity="0 0 -9.81"
          sleep_tolerance="{p.sleep_tolerance:g}">
    <flag warmstart="enable" sleep="{"enable" if p.sleep else "disable"}"/>
  </option>
  <visual>
    <global offwidth="{off}" offheight="{off}"/>
    <quality shadowsize="0" offsamples="0"/>
    <headlight ambient="0.35 0.35 0.35" diffuse="0.25 0.25 0.25" specular="0 0 0"/>
    <map znear="0.05" zfar="20"/>
  </visual>
  <default>
    <default class="vis">
      <geom contype="0" conaffinity="0" group="1" density="0"/>
    </default>
    <geom contype="1" conaffinity="1"/>
  </default>
  <worldbody>
    <light name="sun" pos="{_f(gx, gy, 4)}" dir="0 0 -1" directional="true" castshadow="false"
           diffuse="0.3 0.3 0.3" specular="0 0 0"/>
    <geom name="floor" type="plane" size="6 6 0.1" rgba="0.35 0.37 0.4 1" {contact}/>
    <geom name="table" type="box" size="{_f(half_table, half_table, tz / 2)}" pos="{_f(gx, gy, tz / 2)}"
          rgba="{_f(*TABLE_RGBA)} 1" {contact}/>
    {"".join(plates)}
    <camera name="overhead" pos="{_f(gx, gy, cam_z)}" xyaxes="0 -1 0 1 0 0" fovy="{p.camera_fovy:g}"/>
    {_arm_xml(arm, p)}
    {"".join(cubes)}
  </worldbody>
  <equality>
    {"".join(welds)}
  </equality>
  {actuators}
  <sensor>
    <rangefinder name="proximity" site="tool" cutoff="{p.proximity_range:g}"/>
  </sensor>
</mujoco>
"""
