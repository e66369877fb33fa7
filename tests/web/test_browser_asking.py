"""The dashboard asks: a question's choices as buttons beside the preview, in a real
browser (Debian's Chromium driven by Playwright) against ``langrobot serve``.

Set ``LANGROBOT_DOCS_SCREENSHOT=docs/dashboard.png`` to keep the screenshot the README
shows (``docs/dashboard-question.png``).
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import httpx
import test_browser as tb

_expect, _preview = tb._expect, tb._preview
pytestmark = tb.pytestmark
browser, served, dashboard, page = tb.browser, tb.served, tb.dashboard, tb.page
"""The browser tests' fixtures, for this module's own dashboard (a fresh cell)."""

AMBIGUOUS = "pick up the green cube and place it on the red plane"
"""Two green cubes on the default scene: the planner asks which."""
TO_BLUE = "pick up the green cube and place it on the blue plane"


def _record(dashboard: str, job: str) -> dict:
    return httpx.get(f"{dashboard}/api/records/{job}").json()


def _job_of(page) -> str:
    text = page.locator("#job-status").text_content() or ""
    return text.split()[1].rstrip(":")


def test_a_question_in_the_preview_is_answered_with_a_button_then_executed(
    page, dashboard, tmp_path
):
    expect = _expect()
    _preview(page, AMBIGUOUS)
    expect(page.locator("#preview-verdict")).to_have_text("refused")
    expect(page.locator("#question")).to_be_visible()
    expect(page.locator("#question-text")).to_contain_text("which cube does 'the green cube'")
    buttons = page.locator("#question-choices button.choice")
    expect(buttons).to_have_count(2)
    expect(buttons.nth(0)).to_contain_text("1. green-1, in the center zone")
    expect(buttons.nth(0)).to_contain_text("move green-1 from the center zone to the red plane")
    expect(buttons.nth(0)).to_contain_text("predicted: red plane: green; right: green, blue;")
    expect(buttons.nth(1)).to_contain_text("predicted: red plane: green; right: blue;")
    expect(page.locator("#execute-btn")).to_be_disabled()  # nothing moves before a pick
    page.wait_for_function(
        """() => [...document.querySelectorAll('#question-choices img')]
            .every((img) => img.complete && img.naturalWidth === 480)""",
        timeout=60_000,
    )
    page.wait_for_timeout(300)
    page.screenshot(path=str(tmp_path / "question.png"))
    keep = os.environ.get("LANGROBOT_DOCS_SCREENSHOT")
    if keep:
        shutil.copy(tmp_path / "question.png", Path(keep).with_name("dashboard-question.png"))

    buttons.nth(1).click()  # plans choice 2; the person then presses Execute
    expect(page.locator("#preview-verdict")).to_have_text("ok")
    expect(buttons.nth(1)).to_have_class("choice picked")
    expect(page.locator("#plan-steps")).to_contain_text("zone=right")
    expect(page.locator("#validation")).to_have_text("valid: 1 predicted moves")
    expect(page.locator("#execute-btn")).to_be_enabled()
    page.click("#execute-btn")
    expect(page.locator("#tree-status")).to_have_text("SUCCESS", timeout=90_000)
    expect(page.locator("#job-status")).to_contain_text("succeeded", timeout=10_000)
    record = _record(dashboard, _job_of(page))
    assert record["status"] == "succeeded"
    assert [(mv["cube"], mv["to"]) for mv in record["moves"]] == [("green-2", "red plane")]
    assert record["planning"]["asked"]["answer"] == 2
    assert len(record["planning"]["asked"]["question"]["choices"]) == 2


def test_a_job_submitted_from_a_script_waits_and_is_answered_in_the_dashboard(
    page, served, dashboard
):
    expect = _expect()
    # the first test left green-2 on the red plane: "the green cube" is still ambiguous
    # (green-1 in the center, green-2 on the red plane)
    submitted = subprocess.run(
        [sys.executable, "-m", "langrobot", "submit", TO_BLUE, "--timeout", "90"],
        env=served.env,
        stdin=subprocess.DEVNULL,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert submitted.returncode == 7, submitted.stderr  # needs_answer
    job = submitted.stdout.strip().splitlines()[-1].split()[1].rstrip(";")

    entry = page.locator(f"#waiting-jobs button[data-job='{job}']")
    expect(entry).to_be_visible(timeout=10_000)
    expect(page.locator("#waiting-jobs")).to_contain_text(TO_BLUE)
    entry.click()
    expect(page.locator("#question-job")).to_have_text(f"job {job} waits for this answer")
    buttons = page.locator("#question-choices button.choice")
    expect(buttons).to_have_count(2)
    expect(buttons.nth(0)).to_contain_text("green-1")
    buttons.nth(0).click()
    expect(page.locator("#preview-verdict")).to_have_text("ok")
    page.click("#execute-btn")  # answers the job over Redis; the planner service plans it
    expect(page.locator("#job-status")).to_contain_text(f"job {job}", timeout=10_000)
    expect(page.locator("#job-status")).to_contain_text("succeeded", timeout=90_000)
    record = _record(dashboard, job)
    assert [(mv["cube"], mv["to"]) for mv in record["moves"]] == [("green-1", "blue plane")]
    assert record["planning"]["asked"]["answer"] == 1
    expect(page.locator("#waiting")).to_be_hidden(timeout=10_000)
    again = httpx.post(f"{dashboard}/api/questions/show", json={"job": job})
    assert again.status_code == 404  # answered: nothing waits any more
