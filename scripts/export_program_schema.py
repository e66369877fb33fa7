"""Write the task program JSON Schema (generated from langrobot.planning.program) to a file.

Usage: python scripts/export_program_schema.py [OUT]   (default docs/task-program.schema.json)
       python scripts/export_program_schema.py --check  (exit 1 when the published file is stale)
"""

from __future__ import annotations

import sys

from schema_file import DOCS, export

from langrobot.planning.program import program_schema

if __name__ == "__main__":
    sys.exit(export(sys.argv[1:], program_schema, DOCS / "task-program.schema.json"))
