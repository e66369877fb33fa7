"""The dashboard in a real browser: Debian's Chromium driven by Playwright, against
``langrobot serve`` as a user starts it (its own embedded Redis, its in-process executor).

Set ``LANGROBOT_DOCS_SCREENSHOT=docs/dashboard.png`` to keep the screenshot the
README shows (a finished run: its tree, the blackboard, the speed control, and the
predicted result beside the camera images), with ``dashboard-preview.png`` and
``dashboard-stopped.png`` beside it.
"""

from __future__ import annotations

import io
import os
import re
import shutil
from collections.abc import Iterator
from pathlib import Path

import httpx
import pytest
from PIL import Image
from web_support import Served, serving

CHROMIUM = "/usr/bin/chromium"
CHROMIUM_ARGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
]
TREE_LOG = """() => {
  window.__trees = [];
  const draw = window.langrobotTree.drawTree;
  window.langrobotTree.drawTree = (box, nodes, hover) => {
    window.__trees.push(nodes.map((n) => n.status));
    return draw(box, nodes, hover);
  };
}"""
"""Logs the statuses of every tree the page draws (the page's own drawing, unchanged)."""
RANK = {"idle": 0, "RUNNING": 1, "SUCCESS": 2, "FAILURE": 2, "STOPPED": 2}
GOOD = "Pick up green cube and place it on red plane"
LONG = "Sort all cubes by color"
HOSTILE = '<script>window.__pwned = 1</script><img src=x onerror="window.__pwned = 2">'

pytestmark = pytest.mark.skipif(
    not Path(CHROMIUM).exists(), reason="needs Debian's chromium (apt-get install chromium)"
)


@pytest.fixture(scope="module")
def dashboard(served: Served) -> str:
    """The base URL of the module's ``langrobot serve``."""
    return served.url


@pytest.fixture(scope="module")
def served(tmp_path_factory) -> Iterator[Served]:
    """``langrobot serve`` in a subprocess (its own embedded Redis and prefix)."""
    tmp = tmp_path_factory.mktemp("serve")
    args = ["--frame-hz", "8", "--record-dir", str(tmp / "recordings"), "--record-format", "gif"]
    with serving(tmp, "lrbrowser", *args) as served:
        yield served


@pytest.fixture(scope="module")
def browser():
    sync_api = pytest.importorskip("playwright.sync_api")
    with sync_api.sync_playwright() as p:
        b = p.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_ARGS)
        yield b
        b.close()


@pytest.fixture
def page(browser, dashboard):
    context = browser.new_context(viewport={"width": 1400, "height": 900})
    pg = context.new_page()
    errors: list[str] = []
    pg.on("pageerror", lambda exc: errors.append(str(exc)))
    pg.goto(dashboard)
    yield pg
    context.close()
    assert errors == []  # no script error on the page (and none blocked by the CSP)


def _expect():
    from playwright.sync_api import expect

    return expect


def _preview(page, instruction: str) -> None:
    page.fill("#instruction", instruction)
    page.click("#preview-btn")


def test_preview_execute_and_watch_the_tree_and_camera(page, browser, dashboard, tmp_path):
    expect = _expect()
    other = browser.new_context().new_page()  # a second operator watching the same cell
    other.goto(dashboard)
    expect(page.locator("#camera-perspective")).to_have_attribute("data-seq", "1", timeout=10_000)
    before = page.locator("#camera-perspective").screenshot()

    _preview(page, GOOD)
    expect(page.locator("#preview-verdict")).to_have_text("ok")
    expect(page.locator("#plan-steps li")).to_have_count(4)
    expect(page.locator("#plan-steps li").last).to_have_text("4 PlaceCube(target_loc=red plane)")
    expect(page.locator("#predicted")).to_contain_text("red plane")
    # "after" beside "now": the cell rendered with the cube where the plan puts it
    expect(page.locator("#predicted-figure")).to_be_visible()
    page.wait_for_function(
        "() => document.getElementById('predicted-picture').naturalWidth === 480", timeout=30_000
    )
    page.wait_for_timeout(300)
    page.screenshot(path=str(tmp_path / "preview.png"))
    keep = os.environ.get("LANGROBOT_DOCS_SCREENSHOT")
    if keep:
        shutil.copy(tmp_path / "preview.png", Path(keep).with_name("dashboard-preview.png"))
    expect(page.locator("#tree-status")).to_have_text("")  # nothing has run yet
    page.click("#execute-btn")

    expect(page.locator("#tree-status")).to_have_text("SUCCESS", timeout=90_000)
    nodes = page.locator("#tree svg g.node")
    expect(nodes).to_have_count(5)  # the root and four steps, drawn as boxes
    for i in range(5):
        expect(nodes.nth(i)).to_have_attribute("data-status", "SUCCESS")
    expect(page.locator("#tree svg polyline.edge")).to_have_count(4)
    expect(nodes.nth(4)).to_contain_text("4 PlaceCube(red plane)")
    hover = nodes.nth(4).locator("title")  # each node's time and last message on hover
    expect(hover).to_contain_text("4 PlaceCube(target_loc=red plane): success")
    expect(hover).to_contain_text(re.compile(r"started \d\d:\d\d:\d\d"))
    expect(hover).to_contain_text("last: step 4 PlaceCube(red plane) succeeded in")
    expect(page.locator("#job-status")).to_contain_text("succeeded", timeout=10_000)
    expect(page.locator("#records tbody tr").first).to_contain_text(GOOD)
    expect(page.locator("#moves li").first).to_contain_text("-> red plane")
    link = page.locator("#records tbody tr").first.locator("a.recording")
    expect(link).to_have_count(1)  # the run's recording, linked
    gif = httpx.get(f"{dashboard}{link.get_attribute('href')}")
    assert gif.status_code == 200 and gif.content[:6] == b"GIF89a"
    with Image.open(io.BytesIO(gif.content)) as im:
        assert im.size == (640, 480)  # the recordings' size and camera, not the page's view
    events = page.locator("#events li")
    expect(events.last).to_have_text(re.compile(r"^\d\d:\d\d:\d\d  the run succeeded$"))
    expect(page.locator("#events")).to_contain_text(
        re.compile(r"\d\d:\d\d:\d\d  step 4 PlaceCube\(red plane\) succeeded in \d+\.\d s")
    )
    expect(page.locator("#plan-steps li").first).to_have_text("1 ScanSearchArea()")
    assert page.locator("#plan-steps").evaluate("e => e.tagName") == "UL"  # numbered once
    expect(other.locator("#tree-status")).to_have_text("SUCCESS")
    expect(other.locator("#records tbody tr").first).to_contain_text(GOOD)
    # the second browser never ran the job, and does not say it is still running
    expect(other.locator("#job-status")).not_to_contain_text("running job", timeout=10_000)
    other.context.close()
    seq = int(page.locator("#camera-perspective").get_attribute("data-seq") or 0)
    assert seq > 2  # frames came while the run was watched
    page.wait_for_timeout(600)  # the newest frame has loaded
    after = page.locator("#camera-perspective").screenshot()
    assert after != before

    # the README's picture: the finished run's tree beside its blackboard, the speed
    # control, and the predicted result still shown beside the camera images
    expect(page.locator("#predicted-figure")).to_be_visible()
    expect(page.locator("#predicted-picture")).to_have_js_property("naturalWidth", 480)
    expect(page.locator("#board-source")).to_contain_text("job")
    expect(page.locator("#board-detection")).to_contain_text("green at (")
    expect(page.locator("#pace-status")).not_to_be_empty()
    shot = tmp_path / "dashboard.png"
    page.screenshot(path=str(shot))
    keep = os.environ.get("LANGROBOT_DOCS_SCREENSHOT")
    if keep:
        shutil.copy(shot, keep)


def test_a_hand_written_plan_is_checked_before_it_can_run(page, dashboard):
    """(Runs before the stop test, on the cell the first test left: blue cubes on the right.)"""
    expect = _expect()
    page.click("#plan-box summary")
    page.fill("#plan-json", '{"children": [{"behaviour": "Dance"}]}')
    page.click("#check-plan-btn")
    expect(page.locator("#message")).to_contain_text("malformed plan")
    expect(page.locator("#message")).to_contain_text("Dance")
    expect(page.locator("#execute-btn")).to_be_disabled()
    page.fill(
        "#plan-json",
        '{"children": [{"behaviour": "TargetedSearch", "target_color": "blue", "zone": "right"},'
        ' {"behaviour": "PickUpCube"}, {"behaviour": "PlaceCube", "target_loc": "blue plane"}]}',
    )
    page.click("#check-plan-btn")
    expect(page.locator("#preview-verdict")).to_have_text("ok")
    expect(page.locator("#preview-planner")).to_have_text("planner: manual")
    expect(page.locator("#plan-steps li")).to_have_count(3)
    expect(page.locator("#execute-btn")).to_be_enabled()


def test_stop_during_a_long_run(page, dashboard, tmp_path):
    """The tree of a second run: idle at Execute (never the last run's green tree),
    statuses changing in order, and the stop shown on the step it halted."""
    expect = _expect()
    expect(page.locator("#tree-status")).to_have_text("SUCCESS", timeout=10_000)  # the last run's
    _preview(page, LONG)
    expect(page.locator("#preview-verdict")).to_have_text("ok")
    page.evaluate(TREE_LOG)
    page.click("#execute-btn")
    expect(page.locator("#tree svg g.node.RUNNING").first).to_be_visible(timeout=60_000)
    expect(page.locator("#tree svg g.node.SUCCESS").nth(4)).to_have_count(1, timeout=60_000)
    page.click("#stop-btn")
    expect(page.locator("#message")).to_contain_text("stop requested")
    expect(page.locator("#job-status")).to_contain_text("failed", timeout=30_000)
    expect(page.locator("#tree-status")).to_have_text("STOPPED", timeout=10_000)
    stopped = page.locator("#tree svg g.node.STOPPED")
    expect(stopped).to_have_count(2)  # the root and the step it halted
    expect(page.locator("#tree svg g.node.RUNNING")).to_have_count(0)
    trees = page.evaluate("() => window.__trees")
    while trees and len(trees[0]) == 5:  # the last run's, drawn until Execute answered
        trees.pop(0)
    assert trees and all(len(t) == 20 for t in trees)  # from then on: only this run's
    # at Execute: the new plan, its last step not yet run (on a fast machine the first
    # drawing may already show the first steps running)
    assert trees[0][-1] == "idle"
    for before, after in zip(trees, trees[1:], strict=False):  # no step ever goes back
        assert all(RANK[a] >= RANK[b] for b, a in zip(before, after, strict=True)), (before, after)
    for tree in trees:  # in order: a step ends only after every step before it
        ranks = [RANK[s] for s in tree[1:]]
        assert ranks == sorted(ranks, reverse=True), tree
    assert "SUCCESS" not in trees[-1][:1]
    shot = tmp_path / "stopped.png"
    top = page.locator("#views").bounding_box()
    tree = page.locator("#tree").bounding_box()
    clip = {"x": top["x"], "y": top["y"], "width": top["width"]}
    page.screenshot(
        path=str(shot), clip={**clip, "height": tree["y"] + tree["height"] - top["y"] + 8}
    )
    keep = os.environ.get("LANGROBOT_DOCS_SCREENSHOT")
    if keep:
        shutil.copy(shot, Path(keep).with_name("dashboard-stopped.png"))
    job = page.locator("#records tbody tr").first.get_attribute("data-job")
    record = httpx.get(f"{dashboard}/api/records/{job}").json()
    assert record["status"] == "failed"
    assert record["execution"]["failure_reason"] == "stopped"
    assert len(record["moves"]) < 6  # it did not finish the sort


def test_markup_in_an_instruction_is_shown_as_text(page, dashboard):
    expect = _expect()
    _preview(page, HOSTILE)
    expect(page.locator("#preview-instruction")).to_have_text(HOSTILE)
    expect(page.locator("#preview-verdict")).to_have_text("refused")
    expect(page.locator("#predicted-figure")).to_be_hidden()  # nothing is predicted
    assert page.locator("#preview script, #preview img").count() == 0
    # a record holding the same text (queued through Redis, as any client could)
    plan = httpx.post(
        f"{dashboard}/api/preview",
        json={"plan": {"warning": "instruction unclear or invalid: test"}, "instruction": HOSTILE},
    ).json()
    assert plan["refused"]
    from langrobot.bus.connection import BusConfig, Connection

    info = httpx.get(f"{dashboard}/api/info").json()
    redis_dir = info["redis"].split("(data in ")[1].rstrip(")")
    conn = Connection(
        BusConfig(url=None, prefix=info["prefix"], redis_dir=redis_dir), role="test"
    ).open()
    try:
        from langrobot.bus import client
        from langrobot.bus import messages as m

        stored = m.loads(conn.client.get(conn.keys.preview(plan["preview"])))
        job = client.submit_planned(conn, HOSTILE, m.result_from_json(stored["result"]))
        assert client.wait_record(conn, job, timeout=30)["status"] == "rejected"
    finally:
        conn.close()
    row = page.locator(f'#records tbody tr[data-job="{job}"]')
    expect(row).to_contain_text(HOSTILE, timeout=10_000)
    expect(row.locator(".reason")).to_be_visible()  # the reason in the row, not a tooltip
    expect(row.locator(".reason")).to_contain_text("unclear")
    assert page.locator("#records script, #records img, #events script").count() == 0
    assert page.evaluate("() => window.__pwned") is None
