"""What the overhead camera alone sees: visible cube tops and plates, from RGB + depth.

Method (all array operations, no Python loop over pixels):

1. Every pixel gets a world point from the depth image, the intrinsics and the
   camera pose; its height is the world z (:meth:`CameraFrame.heights`).
2. A pixel is *flat* when the height varies by less than ``flat_tol`` across
   its 3 x 3 neighbourhood. Cube tops and plates are flat; the vertical sides of
   cubes, which a straight-down camera still sees near the image border, are not.
3. Colour classes come from HSV thresholds (OpenCV): cubes are saturated red,
   green or blue; the plates are the same hues but pale, the storage plate yellow.
4. Connected components (``cv2.connectedComponentsWithStats``) of each class
   are the candidates. A cube top's pixel centroid and median depth give its
   world point; its stack height is ``round((top_z - support_z) / cube_size)``.
   A plate's centre is the centre of its pixel bounding box (cubes standing on
   it hide part of its inside but not its outline).

Blobs that are off the grid, too small, or not at a whole number of cube
heights (a cube on the moving tool, the arm) are not cubes; they are listed in
:attr:`Observation.rejected` with the reason.
"""

from __future__ import annotations

import math
import random
from dataclasses import dataclass, field

import cv2
import numpy as np

from langrobot.cell.interface import CameraFrame
from langrobot.world.layout import CellLayout
from langrobot.world.locations import ALL_LOCATIONS, Color, Location, Plate
from langrobot.world.scene import MAX_STACK_HEIGHT


@dataclass(frozen=True)
class HueBand:
    """A hue interval in OpenCV units (0..179); ``lo > hi`` wraps around 180 (red)."""

    lo: int
    """Lowest hue of the band."""
    hi: int
    """Highest hue of the band."""


@dataclass(frozen=True)
class VisionParams:
    """Thresholds of the segmentation. The defaults suit the default cell's lighting."""

    hues: dict[Color, HueBand] = field(
        default_factory=lambda: {
            Color.RED: HueBand(170, 8),
            Color.GREEN: HueBand(45, 80),
            Color.BLUE: HueBand(100, 130),
        }
    )
    """Hue band of each cube colour (also of the plate of that colour)."""
    storage_hue: HueBand = HueBand(22, 38)
    """Hue band of the yellow storage plate."""
    cube_min_saturation: int = 175
    """Cubes are saturated: at least this saturation (0..255)."""
    cube_min_value: int = 60
    """Cube top faces are lit: at least this brightness (0..255)."""
    plate_saturation: tuple[int, int] = (30, 165)
    """Saturation range of the pale red, green and blue plates."""
    storage_min_saturation: int = 90
    """The yellow storage plate is at least this saturated."""
    plate_min_value: int = 150
    """Plates are bright: at least this brightness."""
    flat_tol: float = 0.002
    """Largest height difference (m) inside a pixel's 3 x 3 neighbourhood for it to count as flat."""
    plate_height_tol: float = 0.004
    """A plate pixel lies within this distance (m) of the plate's top surface height."""
    min_top_fraction: float = 0.3
    """A cube top must cover at least this fraction of the area a whole top face would."""
    min_plate_fraction: float = 0.3
    """A plate must show at least this fraction of its area."""
    level_tol: float = 0.4
    """Largest deviation from a whole number of cube heights, as a fraction of a cube."""


DEFAULT_PARAMS = VisionParams()
"""The thresholds used unless the caller passes others."""


@dataclass(frozen=True)
class SeenCube:
    """The visible top of a pile: one cube seen from above."""

    color: Color
    """Colour class of the top face."""
    position: tuple[float, float, float]
    """World (x, y, z) of the centre of the top cube (z from the depth, x/y possibly with noise)."""
    top_z: float
    """Measured height of the top face (m)."""
    pixel: tuple[float, float]
    """(u, v) pixel centroid of the top face (column, row)."""
    location: Location
    """Grid location under the cube (``layout.location_at``)."""
    height: int
    """Number of cubes in the pile, from the depth (1 = a single cube)."""
    area_px: int
    """Number of pixels of the top face that were used."""


@dataclass(frozen=True)
class SeenPlate:
    """A plate seen from above."""

    plate: Plate
    """Which plate (by its colour)."""
    position: tuple[float, float, float]
    """World (x, y, z) of the centre of its top surface."""
    pixel: tuple[float, float]
    """(u, v) of the centre of its pixel bounding box."""
    area_px: int
    """Visible plate pixels."""


@dataclass
class Observation:
    """Everything one camera frame shows, in a deterministic order."""

    cubes: list[SeenCube]
    """Visible cube tops, ordered by location (plates first) then distance to the robot base."""
    plates: list[SeenPlate]
    """Plates, in the order red, green, blue, storage."""
    rejected: list[str] = field(default_factory=list)
    """Coloured blobs that were not taken to be a cube top, with the reason."""
    frame: CameraFrame | None = field(default=None, repr=False)
    """The frame the observation came from (for :meth:`hidden`)."""

    def hidden(self, point: tuple[float, float, float], margin: float) -> bool:
        """True when the camera cannot see world ``point``: off the image, or something
        stands more than ``margin`` metres in front of it (the arm, for instance)."""
        if self.frame is None:
            return False
        u, v, d = self.frame.world_to_pixel(np.asarray(point, dtype=float))
        hgt, wid = self.frame.depth.shape
        ui, vi = round(u), round(v)
        if not (0 <= ui < wid and 0 <= vi < hgt) or d <= 0:
            return True
        win = self.frame.depth[max(vi - 2, 0) : vi + 3, max(ui - 2, 0) : ui + 3]
        return float(np.median(win)) < d - margin


def _hue_mask(h: np.ndarray, band: HueBand) -> np.ndarray:
    if band.lo <= band.hi:
        return (h >= band.lo) & (h <= band.hi)
    return (h >= band.lo) | (h <= band.hi)


def _flat_mask(z: np.ndarray, tol: float) -> np.ndarray:
    kernel = np.ones((3, 3), np.uint8)
    zf = z.astype(np.float32)
    return (cv2.dilate(zf, kernel) - cv2.erode(zf, kernel)) < tol


def _components(mask: np.ndarray) -> tuple[int, np.ndarray, np.ndarray, np.ndarray]:
    """``cv2.connectedComponentsWithStats`` of ``mask`` (8-connected), run on the bounding
    box of its pixels only: OpenCV's statistics cost a pass over every pixel it is given,
    and a colour class covers a small part of the image. The labels, statistics and
    centroids returned are the whole image's, bit for bit, for every component from 1 on
    (row 0, the background, describes the box; nothing reads it)."""
    rows = np.flatnonzero(mask.any(axis=1))
    if rows.size == 0:
        return cv2.connectedComponentsWithStats(mask.astype(np.uint8), connectivity=8)
    cols = np.flatnonzero(mask.any(axis=0))
    # even corners: OpenCV labels 2 x 2 pixel blocks in raster order, so a box that keeps
    # the image's block grid keeps the image's label numbers
    y0, y1 = int(rows[0]) & ~1, int(rows[-1]) + 1
    x0, x1 = int(cols[0]) & ~1, int(cols[-1]) + 1
    box = mask[y0:y1, x0:x1].astype(np.uint8)
    n, box_labels, stats, cents = cv2.connectedComponentsWithStats(box, connectivity=8)
    labels = np.zeros(mask.shape, dtype=box_labels.dtype)
    labels[y0:y1, x0:x1] = box_labels
    stats[:, cv2.CC_STAT_LEFT] += x0
    stats[:, cv2.CC_STAT_TOP] += y0
    # OpenCV's centroid is (sum of the pixels' x) / area, the sum exact in a double: the
    # box's sums are recovered exactly, shifted by area * x0 and divided again
    area = stats[:, cv2.CC_STAT_AREA].astype(np.float64)
    cents[:, 0] = (np.rint(cents[:, 0] * area) + area * x0) / area
    cents[:, 1] = (np.rint(cents[:, 1] * area) + area * y0) / area
    return n, labels, stats, cents


def _blob_median(values: np.ndarray, labels: np.ndarray, stats: np.ndarray, i: int) -> float:
    """The median of ``values`` over component ``i``'s pixels, looked for inside its
    bounding box only (the same pixels as over the whole image, in a fraction of the time)."""
    x, y = int(stats[i, cv2.CC_STAT_LEFT]), int(stats[i, cv2.CC_STAT_TOP])
    w, h = int(stats[i, cv2.CC_STAT_WIDTH]), int(stats[i, cv2.CC_STAT_HEIGHT])
    box = np.s_[y : y + h, x : x + w]
    return float(np.median(values[box][labels[box] == i]))


_RANK = {loc: i for i, loc in enumerate(ALL_LOCATIONS)}


def _order_key(c: SeenCube) -> tuple[int, float, float]:
    """Plates first (run-record order), then nearest to the robot base, then +y first."""
    x, y, _ = c.position
    return (_RANK[c.location], round(math.hypot(x, y), 6), -y)


def observe(
    frame: CameraFrame,
    layout: CellLayout,
    noise_mm: float = 0.0,
    rng: random.Random | None = None,
    params: VisionParams = DEFAULT_PARAMS,
) -> Observation:
    """Find every visible cube top and plate in ``frame``.

    ``noise_mm`` adds seeded Gaussian noise (standard deviation in millimetres,
    independently on x and y) to every reported cube and plate position; ``rng``
    draws it (``random.Random(0)`` when omitted, so the same call gives the same noise).
    """
    hsv = cv2.cvtColor(np.ascontiguousarray(frame.rgb), cv2.COLOR_RGB2HSV)
    h, s, v = hsv[..., 0], hsv[..., 1], hsv[..., 2]
    depth = frame.depth.astype(np.float64)
    z = frame.heights()
    flat = _flat_mask(z, params.flat_tol) & np.isfinite(depth) & (depth > 0)
    rejected: list[str] = []

    # the image area of a whole top face / plate at a given depth
    def area_at(size: float, d: float) -> float:
        return (size * frame.fx / d) * (size * frame.fy / d)

    cubes: list[SeenCube] = []
    cube_base = flat & (s >= params.cube_min_saturation) & (v >= params.cube_min_value)
    for color, band in params.hues.items():
        n, labels, stats, cents = _components(cube_base & _hue_mask(h, band))
        for i in range(1, n):
            area = int(stats[i, cv2.CC_STAT_AREA])
            u, vv = float(cents[i, 0]), float(cents[i, 1])
            d = _blob_median(depth, labels, stats, i)
            p = frame.pixel_to_world(u, vv, d)
            what = f"{color.value} blob at pixel ({u:.0f}, {vv:.0f})"
            if area < params.min_top_fraction * area_at(layout.cube_size, d):
                if area >= 4:
                    rejected.append(f"{what}: too small for a cube top ({area} px)")
                continue
            loc = layout.location_at(float(p[0]), float(p[1]))
            if loc is None:
                rejected.append(f"{what}: off the work grid")
                continue
            levels = (float(p[2]) - layout.support_z(loc)) / layout.cube_size
            height = round(levels)
            if abs(levels - height) > params.level_tol or not 1 <= height <= MAX_STACK_HEIGHT:
                rejected.append(
                    f"{what}: its top is {float(p[2]) - layout.support_z(loc):.3f} m above "
                    f"{loc.value}, not a stack of 1 to {MAX_STACK_HEIGHT} cubes"
                )
                continue
            cubes.append(
                SeenCube(
                    color=color,
                    position=(float(p[0]), float(p[1]), float(p[2]) - layout.cube_size / 2),
                    top_z=float(p[2]),
                    pixel=(u, vv),
                    location=loc,
                    height=height,
                    area_px=area,
                )
            )

    plates: list[SeenPlate] = []
    plate_z = layout.table_top_z + layout.plate_thickness
    at_plate_height = flat & (np.abs(z - plate_z) < params.plate_height_tol)
    bright = v >= params.plate_min_value
    pale = (s >= params.plate_saturation[0]) & (s <= params.plate_saturation[1])
    for plate in Plate:
        if plate is Plate.STORAGE:
            band = params.storage_hue
            mask = _hue_mask(h, band) & (s >= params.storage_min_saturation)
        else:
            band = params.hues[Color(plate.value.split()[0])]
            mask = _hue_mask(h, band) & pale
        n, labels, stats, _ = _components(mask & bright & at_plate_height)
        if n <= 1:
            continue
        i = 1 + int(np.argmax(stats[1:, cv2.CC_STAT_AREA]))
        area = int(stats[i, cv2.CC_STAT_AREA])
        d = _blob_median(depth, labels, stats, i)
        if area < params.min_plate_fraction * area_at(layout.plate_size, d):
            continue
        x0, y0 = stats[i, cv2.CC_STAT_LEFT], stats[i, cv2.CC_STAT_TOP]
        u = x0 + (stats[i, cv2.CC_STAT_WIDTH] - 1) / 2
        vv = y0 + (stats[i, cv2.CC_STAT_HEIGHT] - 1) / 2
        p = frame.pixel_to_world(float(u), float(vv), d)
        plates.append(SeenPlate(plate, (float(p[0]), float(p[1]), float(p[2])), (u, vv), area))

    cubes.sort(key=_order_key)
    if noise_mm > 0:
        gen = rng if rng is not None else random.Random(0)
        sigma = noise_mm / 1000.0
        cubes = [
            _replace_xy(c, c.position[0] + gen.gauss(0, sigma), c.position[1] + gen.gauss(0, sigma))
            for c in cubes
        ]
        plates = [
            SeenPlate(
                p.plate,
                (
                    p.position[0] + gen.gauss(0, sigma),
                    p.position[1] + gen.gauss(0, sigma),
                    p.position[2],
                ),
                p.pixel,
                p.area_px,
            )
            for p in plates
        ]
    return Observation(cubes=cubes, plates=plates, rejected=rejected, frame=frame)


def _replace_xy(c: SeenCube, x: float, y: float) -> SeenCube:
    return SeenCube(
        c.color, (x, y, c.position[2]), c.top_z, c.pixel, c.location, c.height, c.area_px
    )
