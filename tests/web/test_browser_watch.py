"""Watching a run in a real browser (Debian's Chromium through Playwright, against
``langrobot serve`` as a user starts it): the speed control, pause and resume, the
blackboard panel beside the tree, camera frames never older than the one shown, and
the replay of the run from its record.

``LANGROBOT_DOCS_SCREENSHOT=docs/dashboard.png`` keeps the screenshots beside it
(``dashboard-paused.png``, ``dashboard-replay.png``).
"""

from __future__ import annotations

import os
import shutil
from pathlib import Path

import httpx
import pytest
from web_support import serving

CHROMIUM = "/usr/bin/chromium"
CHROMIUM_ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--no-first-run"]
GOOD = "Pick up green cube and place it on red plane"
FRAME_LOG = """() => {
  window.__frames = [];
  const img = document.getElementById("camera-perspective");
  new MutationObserver(() => window.__frames.push(
    [Number(img.dataset.seq), Number(img.dataset.simTime)])).observe(
    img, { attributes: true, attributeFilter: ["data-seq"] });
}"""
"""Logs (seq, simulated time) of every perspective frame the page shows."""

pytestmark = pytest.mark.skipif(
    not Path(CHROMIUM).exists(), reason="needs Debian's chromium (apt-get install chromium)"
)


@pytest.fixture(scope="module")
def dashboard(tmp_path_factory):
    with serving(tmp_path_factory.mktemp("serve"), "lrwatch") as served:
        yield served.url


@pytest.fixture
def page(dashboard):
    sync_api = pytest.importorskip("playwright.sync_api")
    with sync_api.sync_playwright() as p:
        browser = p.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_ARGS)
        context = browser.new_context(viewport={"width": 1400, "height": 1300})
        pg = context.new_page()
        errors: list[str] = []
        pg.on("pageerror", lambda exc: errors.append(str(exc)))
        pg.goto(dashboard)
        yield pg
        browser.close()
        assert errors == []


def _keep(shot: Path, name: str) -> None:
    keep = os.environ.get("LANGROBOT_DOCS_SCREENSHOT")
    if keep:
        shutil.copy(shot, Path(keep).with_name(name))


def _statuses(page) -> list[str]:
    return page.eval_on_selector_all("#tree svg g.node", "gs => gs.map(g => g.dataset.status)")


def test_pace_pause_resume_blackboard_and_replay(page, dashboard, tmp_path):
    from playwright.sync_api import expect

    expect(page.locator("#pace-status")).to_have_text("as fast as possible", timeout=10_000)
    page.select_option("#speed", "1")
    expect(page.locator("#pace-status")).to_have_text("real time")
    assert httpx.get(f"{dashboard}/api/pace").json()["speed"] == 1.0
    page.evaluate(FRAME_LOG)
    page.fill("#instruction", GOOD)
    page.click("#preview-btn")
    expect(page.locator("#preview-verdict")).to_have_text("ok")
    page.click("#execute-btn")
    # at real time the search takes seconds: the blackboard panel fills in as it goes
    expect(page.locator("#board-source")).to_contain_text("job", timeout=30_000)
    expect(page.locator("#board-detection")).to_contain_text("green at (", timeout=30_000)
    expect(page.locator("#board-held")).to_contain_text("green-", timeout=30_000)  # picked up
    page.click("#pause-btn")
    expect(page.locator("#pace-status")).to_have_text("real time, paused")
    expect(page.locator("#resume-btn")).to_be_enabled()
    page.wait_for_timeout(1500)  # the pause has reached the executor, its last tick is out
    tick = httpx.get(f"{dashboard}/api/board").json()["tick"]
    page.wait_for_timeout(1500)  # paused: the executor ticks no further
    assert httpx.get(f"{dashboard}/api/board").json()["tick"] == tick
    assert "RUNNING" in _statuses(page)
    shot = tmp_path / "paused.png"
    top = page.locator("#views").bounding_box()
    page.screenshot(path=str(shot), clip={**top, "height": min(top["height"], 900)})
    _keep(shot, "dashboard-paused.png")
    page.click("#resume-btn")
    expect(page.locator("#pace-status")).to_have_text("real time")
    page.select_option("#speed", "max")
    expect(page.locator("#tree-status")).to_have_text("SUCCESS", timeout=60_000)
    assert httpx.get(f"{dashboard}/api/board").json()["tick"] > tick
    frames = page.evaluate("() => window.__frames")
    assert len(frames) > 5  # frames came at real time
    for (seq_a, t_a), (seq_b, t_b) in zip(frames, frames[1:], strict=False):
        assert seq_b > seq_a and t_b >= t_a  # never an older frame after a newer one

    # the replay of that run, from its record
    row = page.locator("#records tbody tr").first
    expect(row).to_contain_text(GOOD, timeout=10_000)
    row.locator("button.replay-btn").click()
    expect(page.locator("#replay")).to_be_visible()
    expect(page.locator("#replay-text")).to_have_text("before the first tick")
    assert set(_statuses(page)) == {"idle"}
    expect(page.locator("#board-source")).to_contain_text("replay of job")
    for _ in range(3):
        page.click("#replay-next")
    expect(page.locator("#tree svg g.node.RUNNING").first).to_be_visible()
    expect(page.locator("#replay-picture")).to_have_js_property("naturalWidth", 480, timeout=30_000)
    page.click("#replay-play")  # plays to the end at the chosen speed
    expect(page.locator("#tree-status")).to_have_text("replay SUCCESS", timeout=60_000)
    expect(page.locator("#replay-text")).to_contain_text("the run succeeded")
    page.click("#replay-prev")
    expect(page.locator("#replay-text")).to_contain_text("succeeded in")
    expect(page.locator("#replay-caption")).to_contain_text("after 4 of 4 steps")
    page.wait_for_timeout(800)  # the live poll (its tree: SUCCESS) draws nothing over it
    expect(page.locator("#tree-status")).to_have_text("replay RUNNING")
    expect(page.locator("#tree svg g.node.SUCCESS")).to_have_count(4)  # the steps, not the root
    shot = tmp_path / "replay.png"
    top = page.locator("#views").bounding_box()
    page.screenshot(path=str(shot), clip=top)
    _keep(shot, "dashboard-replay.png")
    page.click("#replay-close")
    expect(page.locator("#replay")).to_be_hidden()
    expect(page.locator("#tree-status")).to_have_text("SUCCESS")
