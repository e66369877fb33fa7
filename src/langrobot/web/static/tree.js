// The live Behaviour Tree, drawn top-down in SVG: the layout of langrobot.bt.drawing
// (the root at the top left, the steps below in reading order in rows that wrap at
// the panel's width, edges down a trunk on the left and across above each row).
// Labels are set with textContent only.
"use strict";

const TREE = { font: 13, boxH: 28, padX: 8, gapX: 12, gapY: 22, indent: 24, margin: 8 };
const SVG_NS = "http://www.w3.org/2000/svg";
const measureCanvas = document.createElement("canvas").getContext("2d");

function textWidth(text) {
  measureCanvas.font = `${TREE.font}px "DejaVu Sans", Verdana, sans-serif`;
  return measureCanvas.measureText(text).width;
}

function columnsFor(widths, room) {
  for (let columns = widths.length; columns > 1; columns--) {
    let total = TREE.gapX * (columns - 1);
    for (let c = 0; c < columns; c++) {
      let widest = 0;
      for (let i = c; i < widths.length; i += columns) widest = Math.max(widest, widths[i]);
      total += widest;
    }
    if (total <= room) return columns;
  }
  return 1;
}

// Boxes (root first) and edges for the labels, fitting maxWidth where it can.
function treeLayout(labels, maxWidth) {
  const t = TREE;
  const widths = labels.map((label) => Math.round(textWidth(label)) + 2 * t.padX);
  const steps = widths.slice(1);
  const left = t.margin + t.indent;
  const columns = Math.max(1, columnsFor(steps, maxWidth - left - t.margin));
  const colW = [];
  for (let c = 0; c < columns; c++) {
    let widest = 0;
    for (let i = c; i < steps.length; i += columns) widest = Math.max(widest, steps[i]);
    colW.push(widest);
  }
  const colX = colW.map((_, c) => left + colW.slice(0, c).reduce((a, b) => a + b, 0) + t.gapX * c);
  const boxes = [{ x: t.margin, y: t.margin, w: widths[0], h: t.boxH }];
  const edges = [];
  const trunk = t.margin + t.indent / 2;
  steps.forEach((w, i) => {
    const row = Math.floor(i / columns);
    const col = i % columns;
    const y = t.margin + t.boxH + t.gapY + row * (t.boxH + t.gapY);
    const box = { x: colX[col], y, w, h: t.boxH };
    boxes.push(box);
    const bus = y - t.gapY / 2;
    const cx = box.x + w / 2;
    edges.push([[trunk, t.margin + t.boxH], [trunk, bus], [cx, bus], [cx, y]]);
  });
  const rows = Math.ceil(steps.length / columns);
  const last = colW.length ? colX[colX.length - 1] + colW[colW.length - 1] : 0;
  const width = Math.max(t.margin + widths[0], last) + t.margin;
  const height = t.margin + t.boxH + rows * (t.boxH + t.gapY) + t.margin;
  return { width, height, boxes, edges };
}

function svgEl(tag, attrs) {
  const node = document.createElementNS(SVG_NS, tag);
  for (const [k, v] of Object.entries(attrs || {})) node.setAttribute(k, String(v));
  return node;
}

// nodes: [{name, status}] (root first); status: idle, RUNNING, SUCCESS, FAILURE, STOPPED.
// hover(i): the tooltip of node i. Returns the box of the running step (or null).
// "7 PlaceCube(target_loc=green plane)" -> "7 PlaceCube(green plane)": the values, as
// the event log writes them (the full name is in the node's tooltip).
function shortLabel(name) { return name.replace(/\b[a-z_]+=/g, ""); }

function drawTree(container, nodes, hover) {
  const labels = nodes.map((n) => shortLabel(n.name));
  const lay = treeLayout(labels, Math.max(320, container.clientWidth - 4));
  const svg = svgEl("svg", {
    width: lay.width, height: lay.height, viewBox: `0 0 ${lay.width} ${lay.height}`,
    class: "tree-svg", role: "img",
  });
  for (const [i, points] of lay.edges.entries()) {
    svg.appendChild(svgEl("polyline", {
      class: `edge ${nodes[i + 1].status}`, points: points.map((p) => p.join(",")).join(" "),
    }));
  }
  let running = null;
  lay.boxes.forEach((box, i) => {
    const status = nodes[i].status;
    const g = svgEl("g", { class: `node ${status}`, "data-index": i, "data-status": status });
    g.appendChild(svgEl("rect", { x: box.x, y: box.y, width: box.w, height: box.h, rx: 5 }));
    const text = svgEl("text", { x: box.x + TREE.padX, y: box.y + box.h / 2, "dominant-baseline": "central" });
    text.textContent = labels[i];
    g.appendChild(text);
    const title = svgEl("title");
    title.textContent = hover ? hover(i) : labels[i];
    g.appendChild(title);
    svg.appendChild(g);
    if (i > 0 && status === "RUNNING") running = box;
  });
  container.replaceChildren(svg);
  if (running) {  // keep the running step in view in the panel's scroll area
    const top = running.y - 8;
    const bottom = running.y + running.h + 8;
    if (top < container.scrollTop || bottom > container.scrollTop + container.clientHeight) {
      container.scrollTop = Math.max(0, top - container.clientHeight / 3);
    }
  }
  return running;
}

window.langrobotTree = { drawTree, treeLayout, shortLabel };
