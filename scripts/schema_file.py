"""Write a generated JSON Schema to its published file, or check that the file is current.

Shared by ``export_record_schema.py`` and ``export_program_schema.py``; each names
its schema function and its default file.
"""

from __future__ import annotations

import json
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any

DOCS = Path(__file__).resolve().parent.parent / "docs"


def render(schema: dict[str, Any]) -> str:
    """The schema as published: 2-space indented JSON with a final newline."""
    return json.dumps(schema, indent=2) + "\n"


def export(argv: list[str], schema: Callable[[], dict[str, Any]], default_out: Path) -> int:
    """``[OUT]`` writes the schema; ``--check [OUT]`` exits 1 when the file is stale."""
    script = Path(sys.argv[0]).name
    text = render(schema())
    if argv and argv[0] == "--check":
        out = Path(argv[1]) if len(argv) > 1 else default_out
        if not out.exists() or out.read_text(encoding="utf-8") != text:
            print(f"{out} is stale: run python scripts/{script}", file=sys.stderr)
            return 1
        return 0
    out = Path(argv[0]) if argv else default_out
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(text, encoding="utf-8")
    print(f"wrote {out}")
    return 0
