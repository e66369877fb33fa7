"""Write the run record's JSON Schema (generated from langrobot.record) to a file.

Usage: python scripts/export_record_schema.py [OUT]   (default docs/run-record.schema.json)
       python scripts/export_record_schema.py --check  (exit 1 when the published file is stale)
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

from langrobot.record import run_record_schema

DEFAULT_OUT = Path(__file__).resolve().parent.parent / "docs" / "run-record.schema.json"


def render() -> str:
    """The schema as published: 2-space indented JSON with a final newline."""
    return json.dumps(run_record_schema(), indent=2) + "\n"


def main(argv: list[str]) -> int:
    if argv and argv[0] == "--check":
        out = Path(argv[1]) if len(argv) > 1 else DEFAULT_OUT
        if not out.exists() or out.read_text(encoding="utf-8") != render():
            print(f"{out} is stale: run python scripts/export_record_schema.py", file=sys.stderr)
            return 1
        return 0
    out = Path(argv[0]) if argv else DEFAULT_OUT
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(render(), encoding="utf-8")
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
