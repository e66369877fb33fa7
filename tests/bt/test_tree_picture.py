"""``langrobot plan --tree``: the plan's Behaviour Tree, top-down in SVG or PNG, or py_trees' .dot."""

from __future__ import annotations

import os
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest
import yaml
from PIL import Image

from langrobot.bt import drawing
from langrobot.bt.picture import plan_tree
from langrobot.cli.main import main

SORT = "Sort all cubes by color"
SVG = "{http://www.w3.org/2000/svg}"
THESIS = yaml.safe_load(
    (Path(__file__).parents[2] / "src/langrobot/eval/suites/thesis.yaml").read_text()
)


def test_dot_file_holds_every_step_as_the_executor_names_it(tmp_path, capsys):
    out = tmp_path / "tree.dot"
    assert main(["plan", "Pick up green cube and place it on red plane", "--tree", str(out)]) == 0
    text = out.read_text()
    assert text.startswith("digraph")
    assert 'label="Ⓜ plan"' in text  # py_trees marks a Sequence with memory
    for name in ("1 ScanSearchArea", "4 PlaceCube(target_loc=red plane)"):
        assert f'label="{name}"' in text
    assert text.count("->") == 4  # the root and its four steps
    assert f"tree: {out}" in capsys.readouterr().err


T01 = THESIS[0]["text"]
"""The thesis's first instruction: a 19-step sort."""


def _svg_boxes(path):
    root = ET.parse(path).getroot()
    nodes = root.findall(f"{SVG}g")
    rects = [g.find(f"{SVG}rect") for g in nodes]
    labels = [g.find(f"{SVG}text").text for g in nodes]
    return root, nodes, rects, labels, root.findall(f"{SVG}polyline")


def test_svg_is_a_top_down_tree_with_the_root_in_view(tmp_path, monkeypatch):
    monkeypatch.setenv("PATH", os.path.dirname(sys.executable))  # no Graphviz needed
    out = tmp_path / "tree.svg"
    assert main(["plan", T01, "--tree", str(out)]) == 0
    root, nodes, rects, labels, edges = _svg_boxes(out)
    width, height = float(root.get("width")), float(root.get("height"))
    assert root.get("viewBox") == f"0 0 {width:g} {height:g}"
    assert labels[0] == "plan: sequence of 19 steps"
    assert labels[1] == "1 ScanSearchArea" and labels[19].startswith("19 PlaceCube")
    xs = [float(r.get("x")) for r in rects]
    ys = [float(r.get("y")) for r in rects]
    assert xs[0] < 50 and ys[0] < 50  # the root opens in view, at the top left
    assert all(y > ys[0] for y in ys[1:])  # every step below it: top-down
    assert len(set(ys[1:])) >= 4  # the steps wrap into rows, not one long row
    assert width <= 1400 and width / height < 4
    for rect, label in zip(rects, labels, strict=True):  # each box holds its label
        assert float(rect.get("width")) >= drawing.text_width(label)
    assert sorted(int(e.get("data-child")) for e in edges) == list(range(1, 20))
    for edge in edges:  # each edge leaves the root and ends on top of its step
        points = [tuple(map(float, p.split(","))) for p in edge.get("points").split()]
        child = rects[int(edge.get("data-child"))]
        assert points[0][1] == ys[0] + float(rects[0].get("height"))
        assert points[-1] == (
            float(child.get("x")) + float(child.get("width")) / 2,
            float(child.get("y")),
        )
    assert all(n.get("data-status") == "idle" for n in nodes)


def test_png_of_t01_is_readable_at_1400_px(tmp_path):
    out = tmp_path / "tree.png"
    assert main(["plan", T01, "--tree", str(out)]) == 0
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    with Image.open(out) as image:
        width, height = image.size
        pixels = image.convert("L")
    # Drawn at its own size, 14 px text, no wider than 1,400 px: shown at 1,400 px wide
    # it is never shrunk (py_trees' one row was 5,514 x 155 px).
    assert width <= 1400 and 1.2 < width / height < 4, image.size
    assert drawing.FONT_PX >= 12
    assert pixels.getextrema()[0] < 80  # dark text on light boxes


def test_bad_file_names_and_refusals(tmp_path, capsys):
    assert main(["plan", SORT, "--tree", str(tmp_path / "tree.jpg")]) == 2
    assert "use a .svg, .png or .dot file" in capsys.readouterr().err
    out = tmp_path / "tree.dot"
    assert main(["plan", "make me a sandwich", "--tree", str(out)]) == 3
    assert not out.exists()
    assert "none drawn" in capsys.readouterr().err


def test_a_refusal_has_no_tree():
    with pytest.raises(Exception, match="refusal has none"):
        plan_tree({"warning": "instruction unclear or invalid: no"})
