"""Checking run records against the published JSON Schema (docs/run-record.schema.json)."""

from __future__ import annotations

import json
from functools import cache
from pathlib import Path
from typing import Any

import jsonschema

SCHEMA_FILE = Path(__file__).resolve().parents[1] / "docs" / "run-record.schema.json"


@cache
def validator() -> jsonschema.Draft202012Validator:
    schema = json.loads(SCHEMA_FILE.read_text(encoding="utf-8"))
    jsonschema.Draft202012Validator.check_schema(schema)
    return jsonschema.Draft202012Validator(schema)


def schema_errors(record: Any) -> list[str]:
    """Every way ``record`` breaks the published schema (empty when it conforms)."""
    out = []
    for error in validator().iter_errors(record):
        # an anyOf (a field that may be null) says only "not valid under any": show why
        for e in [error, *(error.context or [])]:
            out.append(f"{'/'.join(str(p) for p in e.absolute_path) or '(top)'}: {e.message}")
    return out


def assert_valid_record(record: Any) -> Any:
    """Fail with the schema's complaints unless ``record`` conforms; return it."""
    errors = schema_errors(record)
    assert not errors, "run record does not match docs/run-record.schema.json:\n" + "\n".join(
        errors[:20]
    )
    return record
