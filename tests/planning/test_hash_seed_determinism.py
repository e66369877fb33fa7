"""The offline planner gives the same plan, and the same refusal text, whatever Python's
string hash seed (set iteration order must never reach a plan or a message)."""

from __future__ import annotations

import json
import os
import subprocess
import sys

TEXTS = [
    # a refusal that named red or blue depending on the hash seed
    "Build three stacks of two cubes, one on each colour plate, each with red at the bottom "
    "and blue on top.",
    "Sort all cubes by color. Complete the blue plane first, then the green plane, and "
    "finally the red plane.",
    "Build a stack on the green plane: blue, then red.",
    "Move one green cube and one blue cube from center zone to storage area.",
    "Alternate destination planes as much as possible while sorting all cubes by colour.",
    "Put the red cube on the blue plate.",
]

SCRIPT = """
import json, sys
from langrobot.planning.rules import RulesPlanner
planner = RulesPlanner()
print(json.dumps([planner.plan(t).plan for t in json.loads(sys.argv[1])], sort_keys=True))
"""


def _plans(seed: int) -> str:
    env = {**os.environ, "PYTHONHASHSEED": str(seed)}
    done = subprocess.run(
        [sys.executable, "-c", SCRIPT, json.dumps(TEXTS)],
        env=env,
        capture_output=True,
        text=True,
        timeout=120,
        check=True,
    )
    return done.stdout


def test_plans_and_refusals_do_not_depend_on_the_hash_seed():
    outputs = {_plans(seed) for seed in (1, 2, 3, 4, 5)}
    assert len(outputs) == 1, "different plans or messages under different hash seeds"
