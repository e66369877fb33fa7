// Watching a run: the pace (speed, pause, resume), the blackboard panel beside the
// tree, camera frames at up to 10 a second (never an older one after a newer one),
// and the replay of a finished run from its record. Text from the server is only
// ever shown with textContent.
"use strict";

(() => {
  const $ = (id) => document.getElementById(id);
  const replay = { data: null, job: null, index: 0, timer: null };

  async function call(path, body) {
    const opts = body === undefined ? {} : {
      method: "POST", headers: { "Content-Type": "application/json" }, body: JSON.stringify(body),
    };
    const response = await fetch(path, opts);
    const data = await response.json().catch(() => null);
    if (!response.ok) throw new Error(data && data.error ? data.error : `${response.status}`);
    return data;
  }

  function say(text) { const m = $("message"); if (m) m.textContent = text; }

  // --- pace ---------------------------------------------------------------------------

  function showPace(pace) {
    const select = $("speed");
    const value = pace.speed === null ? "max" : String(pace.speed);
    if (![...select.options].some((o) => o.value === value)) {
      select.appendChild(new Option(pace.text.replace(/, paused$/, ""), value));
    }
    if (document.activeElement !== select) select.value = value;
    const badge = $("pace-status");
    badge.textContent = pace.text;
    badge.className = "badge " + (pace.paused ? "paused" : "");
    $("pause-btn").disabled = pace.paused;
    $("resume-btn").disabled = !pace.paused;
  }

  async function setPace(body) {
    try { showPace(await call("/api/pace", body)); } catch (e) { say(e.message); }
  }

  // --- the blackboard panel -------------------------------------------------------------

  function showBoard(board, source) {
    for (const key of ["held", "target", "detection"]) {
      $(`board-${key}`).textContent = board[key] || "none";
    }
    $("board-source").textContent = source;
  }

  async function pollBoard() {
    try {
      if (document.visibilityState === "visible") {
        const live = await call("/api/board");
        showPace(live.pace);
        if (!replay.data) showBoard(live.board, live.job ? `job ${live.job}, tick ${live.tick}` : "no run yet");
      }
    } catch (e) { /* the main poll reports a dashboard that cannot be reached */ }
    setTimeout(pollBoard, 500);
  }

  // --- camera frames ------------------------------------------------------------------

  const shown = {};  // view -> {seq, url}

  async function fetchFrame(view) {
    const last = shown[view] || { seq: 0, url: null };
    const response = await fetch(`/api/frames/${view}?after=${last.seq}`);
    if (response.status !== 200) return;
    const seq = Number(response.headers.get("X-Frame-Seq"));
    const simTime = Number(response.headers.get("X-Sim-Time"));
    const blob = await response.blob();
    const now = shown[view] || { seq: 0, url: null };
    if (!(seq > now.seq)) return;  // an older frame than the one shown: dropped
    const url = URL.createObjectURL(blob);
    const img = $(`camera-${view}`);
    img.src = url;
    img.dataset.seq = String(seq);
    img.dataset.simTime = String(simTime);
    $(`${view}-time`).textContent = `t = ${simTime.toFixed(1)} s`;
    if (now.url) URL.revokeObjectURL(now.url);
    shown[view] = { seq, url };
  }

  async function pollFrames() {
    if (document.visibilityState === "visible") {
      await Promise.all(["overhead", "perspective"].map((v) => fetchFrame(v).catch(() => null)));
    }
    setTimeout(pollFrames, 100);
  }

  // --- replay -------------------------------------------------------------------------

  function showFrame() {
    const data = replay.data;
    const frame = data.frames[replay.index];
    const box = $("tree");
    window.langrobotTree.drawTree(box, frame.nodes, (i) => `${frame.nodes[i].name}: ${frame.nodes[i].status.toLowerCase()}`);
    box.dataset.job = replay.job;
    const status = $("tree-status");
    status.textContent = `replay ${frame.nodes[0].status}`;
    status.className = `badge ${frame.nodes[0].status}`;
    $("replay-pos").value = String(replay.index);
    $("replay-step").textContent = `${replay.index + 1} / ${data.frames.length}   t = ${frame.t.toFixed(1)} s`;
    $("replay-text").textContent = frame.text;
    showBoard(frame.board, `replay of job ${replay.job}`);
    const img = $("replay-picture");
    if (frame.picture !== null && data.pictures) {
      const src = `/api/records/${encodeURIComponent(replay.job)}/replay/picture?steps=${frame.picture}`;
      if (img.dataset.src !== src) { img.src = src; img.dataset.src = src; }
      $("replay-caption").textContent = `the cell after ${frame.picture} of ${data.steps} steps, as the plan predicts them`;
    } else {
      img.removeAttribute("src");
      img.dataset.src = "";
      $("replay-caption").textContent = data.pictures ? "no picture: the run left the plan's prediction here" : "no picture: the record has no start scene";
    }
  }

  function go(index) {
    if (!replay.data) return;
    replay.index = Math.max(0, Math.min(replay.data.frames.length - 1, index));
    showFrame();
  }

  function stopPlaying() {
    if (replay.timer) clearTimeout(replay.timer);
    replay.timer = null;
    $("replay-play").textContent = "Play";
  }

  // Plays at the chosen speed (the simulated time between frames), 0.1 to 1.5 s a frame.
  function playNext() {
    const frames = replay.data.frames;
    if (replay.index >= frames.length - 1) { stopPlaying(); return; }
    const speed = $("speed").value === "max" ? 0 : Number($("speed").value);
    const dt = frames[replay.index + 1].t - frames[replay.index].t;
    const wait = speed > 0 ? Math.min(1500, Math.max(100, (1000 * dt) / speed)) : 100;
    replay.timer = setTimeout(() => { go(replay.index + 1); playNext(); }, wait);
  }

  function togglePlay() {
    if (replay.timer) { stopPlaying(); return; }
    if (replay.index >= replay.data.frames.length - 1) go(0);
    $("replay-play").textContent = "Pause replay";
    playNext();
  }

  async function startReplay(job) {
    try {
      replay.data = await call(`/api/records/${encodeURIComponent(job)}/replay`);
    } catch (e) { say(e.message); return; }
    stopPlaying();
    replay.job = job;
    $("replay").hidden = false;
    $("replay-title").textContent = `${replay.data.instruction || "(plan)"}: ${replay.data.status}`;
    $("replay-pos").max = String(replay.data.frames.length - 1);
    go(0);
  }

  function endReplay() {
    stopPlaying();
    replay.data = null;
    replay.job = null;
    $("replay").hidden = true;
    $("tree").replaceChildren();  // the live poll draws the live tree again
  }

  // A "replay" button in every row of the runs table (the rows are redrawn by app.js).
  function addReplayButtons() {
    for (const row of $("records").tBodies[0].rows) {
      if (!row.dataset.job || row.querySelector("button.replay-btn")) continue;
      const button = document.createElement("button");
      button.type = "button";
      button.className = "replay-btn";
      button.textContent = "replay";
      button.addEventListener("click", () => startReplay(row.dataset.job));
      row.cells[row.cells.length - 1].appendChild(button);
    }
  }

  function start() {
    $("speed").addEventListener("change", () => {
      const v = $("speed").value;
      setPace({ speed: v === "max" ? null : Number(v) });
    });
    $("pause-btn").addEventListener("click", () => setPace({ paused: true }));
    $("resume-btn").addEventListener("click", () => setPace({ paused: false }));
    $("replay-first").addEventListener("click", () => { stopPlaying(); go(0); });
    $("replay-prev").addEventListener("click", () => { stopPlaying(); go(replay.index - 1); });
    $("replay-next").addEventListener("click", () => { stopPlaying(); go(replay.index + 1); });
    $("replay-last").addEventListener("click", () => { stopPlaying(); go(replay.data.frames.length - 1); });
    $("replay-play").addEventListener("click", togglePlay);
    $("replay-pos").addEventListener("input", () => { stopPlaying(); go(Number($("replay-pos").value)); });
    $("replay-close").addEventListener("click", endReplay);
    new MutationObserver(addReplayButtons).observe($("records").tBodies[0], { childList: true });
    pollBoard();
    pollFrames();
  }

  window.langrobotCamera = { shown };
  window.langrobotReplay = { active: () => replay.data !== null, start: startReplay, go };
  document.addEventListener("DOMContentLoaded", start);
})();
