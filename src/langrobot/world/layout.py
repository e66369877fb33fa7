"""Geometry of the default cell: the 3 x 3 work grid, plates and cubes, in metres.

Pure numbers (no MuJoCo), shared by the cell that builds the scene, perception
that classifies what it sees, and the world model that picks free spots.
World frame: robot base at the origin, +x away from the robot towards the far
side of the table, +z up. The overhead camera's image top is +x, its left is +y.
"""

from __future__ import annotations

from dataclasses import dataclass

from langrobot.world.locations import Location, Plate, Zone

GRID: dict[Location, tuple[int, int]] = {
    Plate.RED: (0, 0),
    Zone.TOP: (0, 1),
    Plate.GREEN: (0, 2),
    Zone.LEFT: (1, 0),
    Zone.CENTER: (1, 1),
    Zone.RIGHT: (1, 2),
    Plate.STORAGE: (2, 0),
    Zone.BOTTOM: (2, 1),
    Plate.BLUE: (2, 2),
}
"""(row, column) of each location in the overhead image; row 0 is the far side."""


@dataclass(frozen=True)
class CellLayout:
    """Dimensions of the work area. The defaults are the default cell."""

    cell_size: float = 0.40
    """Side of one grid cell (m)."""
    grid_center: tuple[float, float] = (1.45, 0.0)
    """World (x, y) of the centre of the middle cell."""
    table_top_z: float = 0.40
    """Height of the table surface (m)."""
    cube_size: float = 0.05
    """Edge length of a cube (m)."""
    plate_size: float = 0.30
    """Side of a square plate (m)."""
    plate_thickness: float = 0.01
    """Height of a plate above the table (m)."""

    def center_of(self, loc: Location) -> tuple[float, float]:
        """World (x, y) of the centre of a location's grid cell."""
        row, col = GRID[loc]
        cx, cy = self.grid_center
        return (cx + (1 - row) * self.cell_size, cy + (1 - col) * self.cell_size)

    def bounds_of(self, loc: Location) -> tuple[float, float, float, float]:
        """(xmin, xmax, ymin, ymax) of a location's grid cell."""
        x, y = self.center_of(loc)
        h = self.cell_size / 2
        return (x - h, x + h, y - h, y + h)

    def location_at(self, x: float, y: float) -> Location | None:
        """The location whose grid cell contains world point (x, y), or None if off the grid."""
        cx, cy = self.grid_center
        row = round(1 - (x - cx) / self.cell_size)
        col = round(1 - (y - cy) / self.cell_size)
        for loc, rc in GRID.items():
            if rc == (row, col):
                return loc
        return None

    def support_z(self, loc: Location) -> float:
        """Height of the surface a bottom cube rests on at a location."""
        if isinstance(loc, Plate):
            return self.table_top_z + self.plate_thickness
        return self.table_top_z

    def cube_center_z(self, loc: Location, level: int) -> float:
        """Height of the centre of a cube at stack ``level`` (0 = bottom) on a location."""
        return self.support_z(loc) + (level + 0.5) * self.cube_size

    def surface_margin(self) -> float:
        """Keep-out distance from a zone's cell border for cube centres (m)."""
        return 0.5 * self.cube_size + 0.02


DEFAULT_LAYOUT = CellLayout()
