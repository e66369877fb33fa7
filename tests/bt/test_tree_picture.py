"""``langrobot plan --tree``: the plan's Behaviour Tree drawn by py_trees (Graphviz for SVG/PNG)."""

from __future__ import annotations

import os
import sys

import pytest

from langrobot.bt.picture import graphviz_available, plan_tree
from langrobot.cli.main import main

SORT = "Sort all cubes by color"
NEEDS_DOT = pytest.mark.skipif(not graphviz_available(), reason="Graphviz's dot is not installed")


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


@NEEDS_DOT
@pytest.mark.parametrize("suffix", ["svg", "png"])
def test_svg_and_png_with_graphviz(tmp_path, suffix):
    out = tmp_path / f"tree.{suffix}"
    assert main(["plan", SORT, "--tree", str(out)]) == 0
    data = out.read_bytes()
    if suffix == "svg":
        assert b"<svg" in data and b"19 PlaceCube" in data
    else:
        assert data[:8] == b"\x89PNG\r\n\x1a\n"


def test_without_graphviz_a_dot_file_and_an_install_hint(tmp_path, capsys, monkeypatch):
    monkeypatch.setenv("PATH", os.path.dirname(sys.executable))  # no dot on this PATH
    out = tmp_path / "tree.svg"
    assert main(["plan", SORT, "--tree", str(out)]) == 0
    assert not out.exists()
    assert "19 PlaceCube" in (tmp_path / "tree.dot").read_text()
    err = capsys.readouterr().err
    assert "Graphviz is not installed" in err and "apt-get install graphviz" in err
    assert f"dot -Tsvg {tmp_path / 'tree.dot'} -o {out}" in err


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
