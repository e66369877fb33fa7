// The dashboard's questions (web/asking.py): a refusal's choices as buttons beside the
// preview, each with its predicted final state and picture; a click plans that choice
// (POST /api/answer) and shows it as the preview, Execute runs it. Jobs a script
// submitted that wait for an answer are listed and can be answered here too.
// Text from the server is only ever shown with textContent.
"use strict";

(function () {
  const $ = (id) => document.getElementById(id);
  const asked = { preview: null, choices: [] };

  function el(tag, text, cls) {
    const node = document.createElement(tag);
    if (text !== undefined && text !== null) node.textContent = String(text);
    if (cls) node.className = cls;
    return node;
  }

  async function post(path, body) {
    const response = await fetch(path, {
      method: "POST",
      headers: { "Content-Type": "application/json" },
      body: JSON.stringify(body),
    });
    let data = null;
    try { data = await response.json(); } catch (e) { data = null; }
    if (!response.ok) throw new Error(data && data.error ? data.error : `${response.status}`);
    return data;
  }

  function say(text) { $("message").textContent = text || ""; }

  function finalText(final) {
    const parts = [];
    for (const [loc, cubes] of Object.entries(final || {})) {
      if (cubes.length) parts.push(`${loc}: ${cubes.join(", ")}`);
    }
    return parts.join("; ");
  }

  function choiceButton(c, show) {
    const button = el("button", null, "choice");
    button.type = "button";
    button.dataset.choice = String(c.n);
    button.disabled = !c.ok;
    if (c.ok) {
      const img = el("img");
      img.alt = `predicted result of choice ${c.n}`;
      img.src = `/api/preview/${encodeURIComponent(c.preview)}/picture`;
      button.appendChild(img);
    }
    const text = el("span");
    text.appendChild(el("div", `${c.n}. ${c.label}`, "label"));
    for (const line of c.effect) text.appendChild(el("div", line, "effect"));
    const final = c.ok ? `predicted: ${finalText(c.predicted_final)}` : `refused now: ${c.refusal}`;
    text.appendChild(el("div", final, "final"));
    button.appendChild(text);
    button.addEventListener("click", () => pick(c.n, show));
    return button;
  }

  async function pick(n, show) {
    say("");
    $("execute-btn").disabled = true;
    try {
      show(await post("/api/answer", { preview: asked.preview, choice: n }));
    } catch (e) {
      say(e.message);
    }
  }

  function mark(n) {
    for (const b of $("question-choices").querySelectorAll("button.choice")) {
      b.classList.toggle("picked", b.dataset.choice === String(n));
    }
  }

  // Called by app.js's showPreview for every preview shown.
  function showQuestion(p, show) {
    const q = p.question;
    const answer = p.planning && p.planning.asked ? p.planning.asked.answer : null;
    if (!q) {
      if (answer !== null && asked.preview) { mark(answer); return; }  // a choice's preview
      asked.preview = null;
      $("question").hidden = true;
      return;
    }
    asked.preview = p.preview;
    $("question").hidden = false;
    $("question-kind").textContent = q.kind.replace("_", " ");
    $("question-text").textContent = q.text;
    $("question-job").hidden = !q.job;
    $("question-job").textContent = q.job ? `job ${q.job} waits for this answer` : "";
    const box = $("question-choices");
    box.replaceChildren();
    for (const c of q.choices) box.appendChild(choiceButton(c, show));
    say("the planner asks: pick a choice, then Execute");
  }

  async function openJob(job) {
    say("");
    try {
      const p = await post("/api/questions/show", { job });
      window.showPreview(p);  // app.js's: shows the refusal, then calls showQuestion
    } catch (e) {
      say(e.message);
    }
  }

  async function pollWaiting() {
    try {
      const response = await fetch("/api/questions");
      const jobs = response.ok ? await response.json() : [];
      const list = $("waiting-jobs");
      list.replaceChildren();
      for (const j of jobs) {
        const item = el("li");
        const button = el("button", "answer");
        button.type = "button";
        button.dataset.job = j.job;
        button.addEventListener("click", () => openJob(j.job));
        item.appendChild(button);
        item.appendChild(el("span", ` ${j.instruction}: ${j.text} (${j.choices} choices)`));
        list.appendChild(item);
      }
      $("waiting").hidden = jobs.length === 0;
    } catch (e) {
      // the main poll reports a dashboard that cannot be reached
    }
    setTimeout(pollWaiting, 1000);
  }

  window.langrobotAsking = { showQuestion };
  document.addEventListener("DOMContentLoaded", pollWaiting);
})();
