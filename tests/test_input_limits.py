"""Untrusted text is parsed under limits: every refusal is an InputLimitError naming the limit."""

from __future__ import annotations

import pytest

from langrobot.plans.limits import (
    MAX_INSTRUCTION_CHARS,
    InputLimitError,
    JsonLimits,
    check_instruction,
    loads_json,
)
from langrobot.plans.validator import parse_plan

GOOD = '{"children": [{"behaviour": "ScanSearchArea", "colors": ["red"]}]}'


def test_a_thesis_plan_parses():
    assert parse_plan(GOOD)["children"][0]["colors"] == ["red"]
    assert parse_plan(GOOD.encode())["children"][0]["behaviour"] == "ScanSearchArea"


@pytest.mark.parametrize(
    ("text", "words"),
    [
        ("[" * 100_000 + "]" * 100_000, "nests 100,000 levels deep; at most 32"),
        ('{"children": [' + "9" * 5000 + "]}", "number of 5,000 characters; at most 32"),
        ('{"children": NaN}', "NaN"),
        ('{"children": [', "not valid JSON"),
        (b'{"children": "\xff\xfe"}', "not valid UTF-8 (byte 0xff at offset 14)"),
        ("[1, 2]", "a plan is a JSON object"),
    ],
)
def test_bad_plan_text_is_refused_with_the_limit_named(text, words):
    with pytest.raises(InputLimitError) as info:
        parse_plan(text)
    assert words in str(info.value)
    assert isinstance(info.value, ValueError)


def test_brackets_inside_strings_do_not_count_as_nesting():
    text = '{"warning": "' + "[{" * 1000 + '\\" ]"}'
    assert loads_json(text)["warning"].startswith("[{[{")


def test_size_limit_is_checked_in_bytes():
    with pytest.raises(InputLimitError, match="2,002 bytes; at most 2,000 bytes"):
        loads_json('"' + "é" * 1000 + '"', JsonLimits(max_bytes=2000))


def test_instruction_limits():
    assert check_instruction("sort all cubes") == "sort all cubes"
    long = "Pick up the green cube and place it on the red plane. " * 260  # about 14 KB
    with pytest.raises(InputLimitError, match=f"at most {MAX_INSTRUCTION_CHARS:,} are allowed"):
        check_instruction(long)
    # Python turns undecodable command-line bytes into lone surrogates
    with pytest.raises(InputLimitError, match="not valid UTF-8"):
        check_instruction(b"pick \xff up".decode("utf-8", "surrogateescape"))
    with pytest.raises(InputLimitError, match="not valid UTF-8"):
        check_instruction(b"pick \xff up")
    with pytest.raises(InputLimitError, match="empty"):
        check_instruction("   ")
