"""A plan's Behaviour Tree drawn top-down, as SVG or PNG, without Graphviz.

The root box sits at the top left; its steps follow below in reading order, in rows
that wrap at a width a screen shows (``max_width``), every step in a grid column of
its own width. Edges run from the root down a trunk at the left, across above each
row and down into each step, so no edge crosses a box. A 19-step sort is about
1,300 x 330 px at 14 px text, where one row of boxes (py_trees' Graphviz picture)
was 5,514 x 155 px.

The dashboard's live tree (``web/static/tree.js``) draws the same layout in the page.
Sizes come from DejaVu Sans as Pillow measures it (Pillow's own font if DejaVu is
missing), so the SVG's and the PNG's boxes fit their text.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import Literal
from xml.sax.saxutils import escape

from PIL import Image, ImageDraw, ImageFont

Status = Literal["idle", "RUNNING", "SUCCESS", "FAILURE", "INVALID"]

FONT_PX = 14
BOX_H = 30
PAD_X = 10
"""Space between a box's edge and its text."""
GAP_X = 16
GAP_Y = 26
"""Between rows: the bus of a row runs in the middle of it."""
INDENT = 28
"""The steps start this far right of the root, the trunk runs in between."""
MARGIN = 12
MAX_WIDTH = 1400

FILL: dict[str, str] = {
    "idle": "#f1f5f9",
    "INVALID": "#f1f5f9",
    "RUNNING": "#fde68a",
    "SUCCESS": "#bbf7d0",
    "FAILURE": "#fecaca",
}
STROKE: dict[str, str] = {
    "idle": "#94a3b8",
    "INVALID": "#94a3b8",
    "RUNNING": "#b45309",
    "SUCCESS": "#15803d",
    "FAILURE": "#b91c1c",
}
EDGE = "#64748b"
TEXT = "#0f172a"
FONT_FAMILY = "DejaVu Sans, Verdana, sans-serif"


@dataclass(frozen=True)
class Box:
    """One node: its label, status and place (top-left corner, pixels)."""

    label: str
    status: Status
    x: float
    y: float
    w: float
    h: float

    @property
    def top_center(self) -> tuple[float, float]:
        return (self.x + self.w / 2, self.y)


@dataclass(frozen=True)
class Edge:
    """From the root to step ``child`` (an index into :attr:`Layout.boxes`), as a polyline."""

    child: int
    points: tuple[tuple[float, float], ...]


@dataclass(frozen=True)
class Layout:
    width: int
    height: int
    boxes: tuple[Box, ...]
    """The root first, then the steps in order."""
    edges: tuple[Edge, ...]


@lru_cache(maxsize=4)
def _font(size: int) -> ImageFont.FreeTypeFont | ImageFont.ImageFont:
    try:
        return ImageFont.truetype("DejaVuSans.ttf", size)
    except OSError:  # no DejaVu on this system: Pillow's own scalable font
        return ImageFont.load_default(size=size)


def text_width(text: str, size: int = FONT_PX) -> float:
    return float(_font(size).getlength(text))


def layout(
    root: str,
    steps: list[str],
    statuses: list[Status] | None = None,
    *,
    max_width: int = MAX_WIDTH,
) -> Layout:
    """Place ``root`` and its ``steps`` (labels); ``statuses`` has one per box, root first."""
    labels = [root, *steps]
    status: list[Status] = list(statuses) if statuses else ["idle"] * len(labels)
    if len(status) != len(labels):
        raise ValueError(f"{len(labels)} boxes but {len(status)} statuses")
    widths = [round(text_width(label)) + 2 * PAD_X for label in labels]
    left = MARGIN + INDENT
    columns = _columns(widths[1:], max_width - left - MARGIN)
    col_w = [max(widths[1 + i] for i in range(c, len(steps), columns)) for c in range(columns)] or [
        0
    ]
    col_x = [left + sum(col_w[:c]) + GAP_X * c for c in range(columns)]
    boxes = [Box(root, status[0], MARGIN, MARGIN, widths[0], BOX_H)]
    trunk_x = MARGIN + INDENT / 2
    edges: list[Edge] = []
    for i in range(len(steps)):
        row, col = divmod(i, columns)
        y = MARGIN + BOX_H + GAP_Y + row * (BOX_H + GAP_Y)
        box = Box(steps[i], status[1 + i], col_x[col], y, widths[1 + i], BOX_H)
        boxes.append(box)
        bus_y = y - GAP_Y / 2
        cx, top = box.top_center
        edges.append(
            Edge(1 + i, ((trunk_x, MARGIN + BOX_H), (trunk_x, bus_y), (cx, bus_y), (cx, top)))
        )
    rows = -(-len(steps) // columns) if steps else 0
    width = max(MARGIN + widths[0], col_x[-1] + col_w[-1]) + MARGIN
    height = MARGIN + BOX_H + rows * (BOX_H + GAP_Y) + MARGIN
    return Layout(int(width), int(height), tuple(boxes), tuple(edges))


def _columns(widths: list[int], room: float) -> int:
    """The most grid columns whose widest boxes still fit in ``room`` (at least one)."""
    for columns in range(len(widths), 1, -1):
        col_w = [max(widths[c::columns]) for c in range(columns)]
        if sum(col_w) + GAP_X * (columns - 1) <= room:
            return columns
    return 1


def to_svg(lay: Layout, *, title: str = "Behaviour Tree") -> str:
    """The layout as a standalone SVG document (the root is at the top left, in view)."""
    out = [
        f'<svg xmlns="http://www.w3.org/2000/svg" width="{lay.width}" height="{lay.height}" '
        f'viewBox="0 0 {lay.width} {lay.height}" font-family="{FONT_FAMILY}" '
        f'font-size="{FONT_PX}">',
        f"<title>{escape(title)}</title>",
        f'<rect width="{lay.width}" height="{lay.height}" fill="#ffffff"/>',
    ]
    for edge in lay.edges:
        points = " ".join(f"{x:g},{y:g}" for x, y in edge.points)
        out.append(
            f'<polyline class="edge" data-child="{edge.child}" points="{points}" '
            f'fill="none" stroke="{EDGE}" stroke-width="1.5"/>'
        )
    for i, box in enumerate(lay.boxes):
        kind = "root" if i == 0 else "step"
        out.append(
            f'<g class="node {kind}" data-index="{i}" data-status="{box.status}">'
            f'<rect x="{box.x:g}" y="{box.y:g}" width="{box.w:g}" height="{box.h:g}" rx="5" '
            f'fill="{FILL[box.status]}" stroke="{STROKE[box.status]}" stroke-width="1.5"/>'
            f'<text x="{box.x + PAD_X:g}" y="{box.y + box.h / 2:g}" dominant-baseline="central" '
            f'fill="{TEXT}">{escape(box.label)}</text></g>'
        )
    out.append("</svg>")
    return "\n".join(out)


def to_png(lay: Layout, path: str | Path, *, scale: int = 1) -> None:
    """The layout drawn by Pillow into a PNG (``scale`` 2 for a high-density screen)."""
    s = scale
    image = Image.new("RGB", (lay.width * s, lay.height * s), "#ffffff")
    draw = ImageDraw.Draw(image)
    for edge in lay.edges:
        draw.line([(x * s, y * s) for x, y in edge.points], fill=EDGE, width=max(1, 2 * s // 1))
    font = _font(FONT_PX * s)
    for box in lay.boxes:
        draw.rounded_rectangle(
            [box.x * s, box.y * s, (box.x + box.w) * s, (box.y + box.h) * s],
            radius=5 * s,
            fill=FILL[box.status],
            outline=STROKE[box.status],
            width=max(1, 2 * s // 1),
        )
        draw.text(
            ((box.x + PAD_X) * s, (box.y + box.h / 2) * s),
            box.label,
            fill=TEXT,
            font=font,
            anchor="lm",
        )
    image.save(path, format="PNG")
