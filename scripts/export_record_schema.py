"""Write the run record's JSON Schema (generated from langrobot.record) to a file.

Usage: python scripts/export_record_schema.py [OUT]   (default docs/run-record.schema.json)
       python scripts/export_record_schema.py --check  (exit 1 when the published file is stale)
"""

from __future__ import annotations

import sys

from schema_file import DOCS, export

from langrobot.record import run_record_schema

if __name__ == "__main__":
    sys.exit(export(sys.argv[1:], run_record_schema, DOCS / "run-record.schema.json"))
