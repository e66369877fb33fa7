// The langrobot dashboard. Text from records, instructions and events is only ever
// shown with textContent: nothing from the server is parsed as HTML.
"use strict";

const $ = (id) => document.getElementById(id);
const state = {
  preview: null, lastEvent: null, recordsPosition: null, job: null, cameraSeq: {},
  treeJob: null, treeSteps: null, treeStarted: false, runningShown: null,
  stepInfo: {}, endings: {},
};

function el(tag, text, cls) {
  const node = document.createElement(tag);
  if (text !== undefined && text !== null) node.textContent = String(text);
  if (cls) node.className = cls;
  return node;
}

async function api(path, body) {
  const opts = body === undefined ? {} : {
    method: "POST",
    headers: { "Content-Type": "application/json" },
    body: JSON.stringify(body),
  };
  const response = await fetch(path, opts);
  let data = null;
  try { data = await response.json(); } catch (e) { data = null; }
  if (!response.ok) {
    const message = data && data.error ? data.error : `${response.status} ${response.statusText}`;
    throw new Error(message);
  }
  return data;
}

function say(text) { $("message").textContent = text || ""; }

function setBadge(node, text) {
  node.textContent = text || "";
  node.className = "badge " + (text || "");
}

// --- preview and execute ------------------------------------------------------------

function showPreview(p) {
  state.preview = p;
  $("preview").hidden = false;
  $("preview-instruction").textContent = p.instruction || "(hand-written plan)";
  $("preview-planner").textContent = p.planner ? `planner: ${p.planner.name}` : "";
  const readings = p.readings || [];
  $("preview-readings").hidden = readings.length === 0;
  $("preview-readings").textContent = readings.join("; ");
  $("program").textContent = p.program ? JSON.stringify(p.program, null, 2) : "(none)";
  const steps = $("plan-steps");
  steps.replaceChildren();
  if (p.refused) {
    steps.appendChild(el("li", `refused: ${p.plan.warning}`));
  }
  for (const step of p.steps) steps.appendChild(el("li", step));
  const v = p.validation || {};
  let verdict;
  if (p.refused) verdict = "refused";
  else if (v.ok) verdict = "ok";
  else verdict = "invalid";
  setBadge($("preview-verdict"), verdict);
  if (p.refused) $("validation").textContent = "refused: nothing will move";
  else if (v.ok) $("validation").textContent = `valid: ${(v.predicted_moves || []).length} predicted moves`;
  else $("validation").textContent = (v.errors || []).map((e) => (e.step ? `step ${e.step} ${e.behaviour}: ` : "") + e.message).join("; ");
  const body = $("predicted").tBodies[0];
  body.replaceChildren();
  for (const [loc, cubes] of Object.entries(v.predicted_final || {})) {
    const row = el("tr");
    row.appendChild(el("td", loc));
    row.appendChild(el("td", cubes.length ? cubes.join(", ") : "-"));
    body.appendChild(row);
  }
  const picture = $("predicted-picture");
  if (v.ok && !p.refused) {  // "after", beside the camera's "now"
    picture.src = `/api/preview/${encodeURIComponent(p.preview)}/picture`;
    $("predicted-figure").hidden = false;
  } else {
    picture.removeAttribute("src");
    $("predicted-figure").hidden = true;
  }
  $("execute-btn").disabled = !p.executable;
  if (p.running) say("a run is in progress: this preview is of the cell as it is now");
  if (window.langrobotAsking) window.langrobotAsking.showQuestion(p, showPreview);
}

async function preview(event) {
  event.preventDefault();
  say("");
  $("execute-btn").disabled = true;
  const instruction = $("instruction").value;
  try {
    showPreview(await api("/api/preview", { instruction, planner: $("planner").value }));
  } catch (e) {
    say(e.message);
  }
}

async function checkPlan() {
  say("");
  $("execute-btn").disabled = true;
  try {
    showPreview(await api("/api/preview", { plan: $("plan-json").value }));
  } catch (e) {
    say(e.message);
  }
}

async function execute() {
  if (!state.preview) return;
  $("execute-btn").disabled = true;
  try {
    const steps = state.preview.steps;
    const r = await api("/api/execute", { preview: state.preview.preview });
    state.job = r.job;
    state.treeJob = r.job;  // from now on the tree is this run's, idle until it starts
    state.treeSteps = steps;
    state.treeStarted = false;
    $("job-status").textContent = `job ${r.job}: queued`;
    say("");
  } catch (e) {
    say(e.message);
  }
}

async function stop() {
  try {
    const r = await api("/api/stop", {});
    say(r.job ? `stop requested for job ${r.job}` : "nothing is running");
  } catch (e) {
    say(e.message);
  }
}

// --- live state ---------------------------------------------------------------------

function nodeStatus(status) { return status === "INVALID" || !status ? "idle" : status; }

// A finished run's tree still showing RUNNING (a stop halts it between ticks): the
// record says where it ended, and that node shows the stop or the failure.
function settled(jobId, nodes) {
  if (!nodes.some((n) => n.status === "RUNNING")) return nodes;
  const record = state.endings[jobId];
  if (record === undefined) {
    state.endings[jobId] = null;
    api(`/api/records/${encodeURIComponent(jobId)}`)
      .then((r) => { state.endings[jobId] = r; })
      .catch(() => { delete state.endings[jobId]; });
    return nodes;
  }
  if (!record) return nodes;
  const ex = record.execution || {};
  const ending = ex.failure_reason === "stopped" ? "STOPPED" : "FAILURE";
  return nodes.map((n, i) => {
    if (n.status !== "RUNNING") return n;
    if (i === 0) return { ...n, status: record.status === "succeeded" ? "SUCCESS" : ending };
    return { ...n, status: ending };
  });
}

function hoverText(job, nodes, i) {
  const node = nodes[i];
  if (i === 0) return `${node.name}: ${node.status.toLowerCase()}\njob ${job}`;
  const info = (state.stepInfo[job] || {})[i];
  let text = `${node.name}: ${node.status.toLowerCase()}`;
  if (info && info.started) text += `\nstarted ${info.started}`;
  if (info && info.last) text += `\nlast: ${info.last}`;
  return text;
}

function idleStep(name) { return name.endsWith("()") ? name.slice(0, -2) : name; }

function showTree(live) {
  if (window.langrobotReplay && window.langrobotReplay.active()) return;  // watch.js draws
  const tree = live.tree && live.tree.nodes ? live.tree : null;
  if (state.treeJob && (live.current === state.treeJob || (tree && tree.id === state.treeJob))) {
    state.treeStarted = true;
  }
  const waiting = state.treeJob && !state.treeStarted ? state.treeJob : null;
  const job = live.current || waiting || (tree && tree.id) || null;
  let nodes = null;
  let badge = "";
  if (tree && tree.id === job) {
    nodes = tree.nodes.map((n) => ({ name: n.name, status: nodeStatus(n.status) }));
    if (live.current !== tree.id) nodes = settled(tree.id, nodes);
    badge = nodes[0].status;
  } else if (job && job === state.treeJob && state.treeSteps) {
    nodes = [{ name: "plan", status: "idle" }, ...state.treeSteps.map((s) => ({ name: idleStep(s), status: "idle" }))];
    badge = live.current === job ? "starting" : "queued";
  } else if (job) {
    badge = "starting";
  }
  const box = $("tree");
  if (nodes) window.langrobotTree.drawTree(box, nodes, (i) => hoverText(job, nodes, i));
  else box.replaceChildren();
  box.dataset.job = job || "";
  setBadge($("tree-status"), badge);
}

function clock(entry) {
  const ms = Number(String(entry).split("-")[0]);
  return Number.isFinite(ms) ? new Date(ms).toTimeString().slice(0, 8) : "";
}

function showEvents(events) {
  const list = $("events");
  for (const e of events) {
    const at = clock(e.entry);
    const item = el("li", `${at}  ${e.text}`);
    item.title = `job ${e.job}`;
    list.appendChild(item);
    if (e.step !== null && e.step !== undefined) {
      const steps = state.stepInfo[e.job] || (state.stepInfo[e.job] = {});
      const info = steps[e.step] || (steps[e.step] = {});
      if (e.type === "step_started") info.started = at;
      info.last = e.text;
    }
  }
  while (list.children.length > 300) list.removeChild(list.firstChild);
  if (events.length) list.scrollTop = list.scrollHeight;  // the newest event in view
}

function refreshCamera(view, info) {
  if (!info || state.cameraSeq[view] === info.seq) return;
  state.cameraSeq[view] = info.seq;
  const img = $(`camera-${view}`);
  img.src = `/api/camera/${view}?seq=${encodeURIComponent(info.seq)}`;
  img.dataset.seq = info.seq;
  $(`${view}-time`).textContent = `t = ${Number(info.sim_time).toFixed(1)} s`;
}

async function refreshRecords() {
  const [records, moves] = await Promise.all([api("/api/records?count=20"), api("/api/moves?count=50")]);
  const body = $("records").tBodies[0];
  body.replaceChildren();
  for (const r of records) {
    const row = el("tr");
    row.dataset.job = r.id;
    const status = el("td");
    status.appendChild(el("span", r.status, "badge " + r.status));
    row.appendChild(status);
    const text = el("td", r.instruction || "(plan)");
    text.title = r.message || "";
    if (r.message) {  // a refusal's or failure's reason, in the row itself
      const ok = r.status === "succeeded";
      text.appendChild(el("div", r.message, ok ? "reason muted" : "reason bad"));
    }
    row.appendChild(text);
    row.appendChild(el("td", r.moves));
    row.appendChild(el("td", r.sim_seconds === null || r.sim_seconds === undefined ? "" : Number(r.sim_seconds).toFixed(1)));
    const links = el("td");
    const json = el("a", "record");
    json.href = `/api/records/${encodeURIComponent(r.id)}`;
    json.target = "_blank";
    links.appendChild(json);
    if (r.recording) {
      links.appendChild(document.createTextNode(" "));
      const video = el("a", "recording", "recording");
      video.href = `/api/records/${encodeURIComponent(r.id)}/recording`;
      video.target = "_blank";
      links.appendChild(video);
    }
    row.appendChild(links);
    body.appendChild(row);
  }
  const list = $("moves");
  list.replaceChildren();
  for (const mv of moves.slice().reverse()) {  // newest first
    list.appendChild(el("li", `${mv.cube} (${mv.color}) ${mv.from} -> ${mv.to}`));
  }
}

async function poll() {
  try {
    const watch = document.visibilityState === "visible" ? 1 : 0;
    const after = state.lastEvent ? `&after=${encodeURIComponent(state.lastEvent)}` : "";
    const live = await api(`/api/live?watch=${watch}${after}`);
    state.lastEvent = live.last_event || state.lastEvent;
    showEvents(live.events);  // first: the tree's tooltips tell each step's last event
    showTree(live);
    if (!window.langrobotCamera) {  // watch.js fetches the frames itself, faster
      for (const view of ["overhead", "perspective"]) refreshCamera(view, live.cameras[view]);
    }
    const ex = live.executor;
    setBadge($("executor-info"), ex ? `executor ${ex.name}` : "no executor");
    if (live.current) {
      $("job-status").textContent = `running job ${live.current}`;
      state.runningShown = live.current;
    } else if (state.runningShown) {  // the run ended (another browser's, too)
      const ended = state.runningShown;
      state.runningShown = null;
      const r = await api(`/api/jobs/${encodeURIComponent(ended)}`).catch(() => null);
      $("job-status").textContent = `job ${ended}: ${r ? r.status : "ended"}`;
    }
    if (live.records_position !== state.recordsPosition) {
      state.recordsPosition = live.records_position;
      await refreshRecords();
      if (state.job) {
        const r = await api(`/api/jobs/${encodeURIComponent(state.job)}`).catch(() => null);
        if (r) $("job-status").textContent = `job ${state.job}: ${r.status}`;
      }
    }
  } catch (e) {
    say(`dashboard: ${e.message}`);
  }
  setTimeout(poll, 400);
}

async function start() {
  $("instruction-form").addEventListener("submit", preview);
  $("execute-btn").addEventListener("click", execute);
  $("stop-btn").addEventListener("click", stop);
  $("check-plan-btn").addEventListener("click", checkPlan);
  $("instruction").addEventListener("keydown", (e) => {
    if (e.key === "Enter" && !e.shiftKey) { e.preventDefault(); $("preview-btn").click(); }
  });
  try {
    const info = await api("/api/info");
    const redis = info.redis.startsWith("embedded") ? "embedded Redis" : info.redis;
    $("cell-info").textContent = `${redis}, prefix ${info.prefix}`;
    $("cell-info").title = info.redis;
    $("instruction").maxLength = info.limits.instruction_chars;
    for (const name of info.planners) $("planner").appendChild(el("option", name));
  } catch (e) {
    say(e.message);
  }
  poll();
}

document.addEventListener("DOMContentLoaded", start);
