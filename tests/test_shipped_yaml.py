"""The package's own YAML files read the fast way give the data the safe loader gives."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

import langrobot
from langrobot.shipped import shipped_yaml

SHIPPED = sorted(Path(langrobot.__file__).parent.rglob("*.yaml"))


def test_the_package_ships_yaml_files() -> None:
    names = {p.name for p in SHIPPED}
    assert {"lexicon.yaml", "wordings.yaml", "registry.yaml"} <= names


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: p.name)
def test_shipped_yaml_reads_what_the_safe_loader_reads(path: Path) -> None:
    text = path.read_text(encoding="utf-8")
    assert shipped_yaml(text) == yaml.safe_load(text)
    with path.open(encoding="utf-8") as fh:
        assert shipped_yaml(fh) == yaml.safe_load(text)
