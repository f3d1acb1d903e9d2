// cpgflow's wiring viewer: lays out and draws the diagram embedded in the page, in the same visual
// language as `cpgflow draw` (runtime/draw/style.py). A subgraph is either open (a cluster with its
// blocks inside) or closed (one box, its inputs and outputs as ports); every change of that lays
// the picture out again, layer by layer, each open subgraph as one item of its parent's layers.
"use strict";
(function () {
  const D = JSON.parse(document.getElementById("cpgflow-data").textContent);
  const NS = "http://www.w3.org/2000/svg";
  const HEAD = 32, ROW = 14, PAD = 12, CLUSTER_HEAD = 24, TITLE_HEAD = 34;
  const GAP_X = 64, GAP_Y = 14, ARROW = 7;

  const boxes = new Map(D.boxes.map((b) => [b.id, b]));
  const subgraphs = new Map(D.clusters.map((c) => [c.id, c]));
  const levels = (p) => (p ? p.split(".").length : 0);
  const parentOf = (p) => p.slice(0, Math.max(0, p.lastIndexOf(".")));
  const inside = (c, p) => p === "" || c === p || c.startsWith(p + ".");
  const opened = new Set(D.clusters.filter((c) => D.depth === null || levels(c.id) < D.depth).map((c) => c.id));

  const view = document.getElementById("view");
  const canvas = document.getElementById("canvas");
  let placed = new Map(); // drawn item id -> {x, y, w, h, box}
  let frames = new Map(); // open cluster id -> [x, y, w, h]
  let selected = null;

  // ----- what is visible: closed subgraphs hide their insides --------------------------------
  function hider(cluster) {
    let outer = null;
    for (let p = cluster; p; p = parentOf(p)) if (!opened.has(p)) outer = p;
    return outer;
  }

  function closedBox(id) {
    const c = subgraphs.get(id);
    return { ...c.box, id: id, kind: "subgraph", cluster: parentOf(id), info: c.info };
  }

  function visible() {
    const items = new Map();
    for (const b of D.boxes) {
      const h = hider(b.cluster);
      const id = h === null ? b.id : h;
      if (!items.has(id)) items.set(id, h === null ? b : closedBox(h));
    }
    const end = (id, port) => {
      const h = hider(boxes.get(id).cluster);
      if (h === null) return [id, port];
      const exit = subgraphs.get(h).exits[id + "#" + port];
      return exit === undefined ? null : [h, exit];
    };
    const wires = new Map();
    const add = (src, dst, port, delay) => {
      if (src) wires.set(src.join("#") + ">" + dst + "#" + port, { src: src[0], sp: src[1], dst, dp: port, delay });
    };
    for (const [s, sp, t, tp, delay] of D.wires) {
      if (hider(boxes.get(t).cluster) === null) add(end(s, sp), t, tp, delay);
    }
    for (const id of items.keys()) {
      if (!subgraphs.has(id)) continue;
      subgraphs.get(id).feeds.forEach((f, i) => f && add(end(f[0], f[1]), id, i, f[2]));
    }
    const clusters = D.clusters.map((c) => c.id).filter((c) => opened.has(c) && hider(c) === null);
    return { items, wires: [...wires.values()], clusters };
  }

  // ----- layout ------------------------------------------------------------------------------
  const textWidth = (text, size, bold) => text.length * size * (bold ? 0.66 : 0.6);

  function boxSize(b) {
    if (b.kind === "input" || b.kind === "output") return [Math.max(40, textWidth(b.title, 10) + 22), 22];
    const widest = (ports) => Math.max(0, ...ports.map((p) => textWidth(p[1], 9)));
    const w = Math.max(textWidth(b.title, 11, true), textWidth(b.subtitle, 9), widest(b.ins) + widest(b.outs) + 24, 48);
    return [w + 16, HEAD + Math.max(b.ins.length, b.outs.length) * ROW + 6];
  }

  // Lays out the items directly in cluster `c` (boxes and open subclusters) in layers, left to
  // right along the wires; returns its size and each child's offset from its top left corner.
  function layoutCluster(c, vis, kids, sizes, offsets) {
    const children = kids.get(c) || [];
    for (const k of children) if (k.startsWith("cluster:")) layoutCluster(k.slice(8), vis, kids, sizes, offsets);
    // the child of `c` that holds a drawn item: the item itself, or the open subcluster around it
    const childOf = (item) => {
      let p = vis.items.get(item).cluster;
      if (p === c) return item;
      if (!inside(p, c)) return null;
      while (parentOf(p) !== c) p = parentOf(p);
      return "cluster:" + p;
    };
    const index = new Map(children.map((k, i) => [k, i]));
    const next = new Map(children.map((k) => [k, []]));
    for (const w of vis.wires) {
      const a = childOf(w.src), b = childOf(w.dst);
      if (a !== null && b !== null && a !== b) next.get(a).push(b);
    }
    // depth first in declared order: an edge into an item still being walked closes a loop
    const state = new Map(), back = new Set();
    const walk = (k) => {
      state.set(k, 1);
      for (const m of next.get(k)) {
        if (state.get(m) === 1) back.add(k + ">" + m);
        else if (!state.has(m)) walk(m);
      }
      state.set(k, 2);
    };
    children.forEach((k) => state.has(k) || walk(k));
    const preds = new Map(children.map((k) => [k, []]));
    for (const [k, ms] of next) for (const m of ms) if (!back.has(k + ">" + m)) preds.get(m).push(k);
    const layer = new Map();
    const layerOf = (k) => {
      if (!layer.has(k)) layer.set(k, Math.max(-1, ...preds.get(k).map(layerOf)) + 1);
      return layer.get(k);
    };
    children.forEach(layerOf);
    const isKind = (k, kind) => !k.startsWith("cluster:") && vis.items.get(k).kind === kind;
    const last = Math.max(0, ...children.filter((k) => !isKind(k, "output")).map((k) => layer.get(k)));
    children.filter((k) => isKind(k, "output")).forEach((k) => layer.set(k, last + 1));
    const columns = [];
    for (const k of children) (columns[layer.get(k)] = columns[layer.get(k)] || []).push(k);
    const head = c === "" ? TITLE_HEAD : CLUSTER_HEAD;
    const centre = new Map();
    let x = c === "" ? 36 : PAD, height = head;
    let width = x;
    for (const column of columns) {
      if (!column) continue;
      // each item as high as the mean of what feeds it, in that order, without overlaps
      const want = (k) => {
        const ys = preds.get(k).filter((p) => centre.has(p)).map((p) => centre.get(p));
        return ys.length ? ys.reduce((s, y) => s + y, 0) / ys.length : index.get(k) * 1e-6;
      };
      column.sort((a, b) => want(a) - want(b) || index.get(a) - index.get(b));
      const colW = Math.max(...column.map((k) => sizes.get(k)[0]));
      let y = head;
      for (const k of column) {
        const [w, h] = sizes.get(k);
        const top = Math.max(y, want(k) - h / 2);
        offsets.set(k, [x + (colW - w) / 2, top]);
        centre.set(k, top + h / 2);
        y = top + h + GAP_Y;
        height = Math.max(height, top + h);
      }
      x += colW + GAP_X;
      width = x - GAP_X;
    }
    sizes.set(c === "" ? "root" : "cluster:" + c, [Math.max(width + (c === "" ? 36 : PAD), textWidth(c === "" ? D.title : subgraphs.get(c).label, 10, true) + 2 * PAD), height + PAD]);
  }

  function layout(vis) {
    const kids = new Map();
    const put = (c, k) => (kids.get(c) || kids.set(c, []).get(c)).push(k);
    const sizes = new Map();
    for (const c of vis.clusters) put(parentOf(c), "cluster:" + c);
    for (const [id, item] of vis.items) {
      put(item.cluster, id);
      sizes.set(id, boxSize(item));
    }
    // a subcluster stands where its first item stands in declared order
    const first = new Map(), order = new Map();
    [...vis.items.keys()].forEach((id, i) => {
      order.set(id, i);
      for (let p = vis.items.get(id).cluster; p; p = parentOf(p)) if (!first.has(p)) first.set(p, i);
    });
    const rank = (k) => (k.startsWith("cluster:") ? first.get(k.slice(8)) - 0.5 : order.get(k));
    for (const list of kids.values()) list.sort((a, b) => rank(a) - rank(b));
    const offsets = new Map();
    layoutCluster("", vis, kids, sizes, offsets);
    const at = new Map();
    const absolute = (c, x0, y0) => {
      for (const k of kids.get(c) || []) {
        const [dx, dy] = offsets.get(k);
        at.set(k, [x0 + dx, y0 + dy, ...sizes.get(k)]);
        if (k.startsWith("cluster:")) absolute(k.slice(8), x0 + dx, y0 + dy);
      }
    };
    absolute("", 0, 0);
    return { at, size: sizes.get("root") };
  }

  // ----- drawing -----------------------------------------------------------------------------
  function el(tag, attrs, parent, text) {
    const e = document.createElementNS(NS, tag);
    for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, v);
    if (text !== undefined) e.textContent = text;
    if (parent) parent.appendChild(e);
    return e;
  }

  const colours = (kind) => D.style[kind] || D.style[""];
  const terminal = (b) => b.kind === "input" || b.kind === "output";

  function portAt(id, side, i) {
    const { x, y, w, h, box } = placed.get(id);
    const px = side === "out" ? x + w : x;
    return [px, terminal(box) ? y + h / 2 : y + HEAD + i * ROW + ROW / 2];
  }

  function portRef(id, side, i) {
    const b = placed.get(id).box;
    if (terminal(b)) return b.kind + "s." + b.title;
    return id + "." + (side === "in" ? b.ins : b.outs)[i][0];
  }

  function drawCluster(c, x, y, w, h) {
    const g = el("g", { class: "cluster", "data-cluster": c }, view);
    el("rect", { x, y, width: w, height: h, rx: 10, fill: D.look.clusters[(levels(c) - 1) % 2], stroke: "#aaaaaa" }, g);
    toggle(g, c, x + 8, y + 5, "−");
    el("text", { x: x + 26, y: y + 15, "font-size": 10, "font-weight": "bold", fill: "#555555" }, g, subgraphs.get(c).label);
  }

  function toggle(parent, id, x, y, sign) {
    const t = el("g", { class: "toggle", "data-toggle": id, role: "button" }, parent);
    el("rect", { x, y, width: 13, height: 13, rx: 3, fill: "#ffffff", stroke: "#8c929c" }, t);
    el("text", { x: x + 6.5, y: y + 10.5, "font-size": 12, "text-anchor": "middle", fill: D.look.ink }, t, sign);
    el("title", {}, t, (sign === "+" ? "open " : "close ") + id);
    t.addEventListener("click", (ev) => {
      ev.stopPropagation();
      sign === "+" ? opened.add(id) : opened.delete(id);
      render();
    });
  }

  function drawWire(w, marked) {
    const [x0, y0] = portAt(w.src, "out", w.sp);
    const [x1, y1] = portAt(w.dst, "in", w.dp);
    const bend = Math.max(40, Math.abs(x1 - ARROW - x0) / 2);
    const d = `M${x0},${y0} C${x0 + bend},${y0} ${x1 - ARROW - bend},${y1} ${x1 - ARROW + 1},${y1}`;
    const colour = w.delay ? D.look.delay : D.look.wire;
    const from = portRef(w.src, "out", w.sp), to = portRef(w.dst, "in", w.dp);
    const g = el("g", { class: w.delay ? "wire delay" : "wire", "data-from": from, "data-to": to }, view);
    el("path", { d, class: "hit", fill: "none", stroke: "transparent", "stroke-width": 9 }, g);
    el("path", { d, fill: "none", stroke: colour, "stroke-width": 1.2, "stroke-dasharray": w.delay ? "5,3" : "none" }, g);
    el("path", { d: `M${x1 - ARROW},${y1 - 3.5} L${x1},${y1} L${x1 - ARROW},${y1 + 3.5} Z`, fill: colour, stroke: colour }, g);
    if (w.delay && !marked.has(from)) {
      marked.add(from);
      el("text", { x: x0 + 4, y: y0 - 4, "font-size": 9, fill: D.look.delay, class: "halo" }, g, D.look.mark);
    }
    const tip = `${from} → ${to}` + (w.delay ? " (value of the previous tick)" : "");
    g.addEventListener("mousemove", (ev) => showTip(ev, tip));
    g.addEventListener("mouseleave", hideTip);
  }

  function drawBox(b, x, y, w, h) {
    const [fill, stroke] = colours(b.kind);
    const closed = b.kind === "subgraph";
    const attrs = closed ? { class: "subgraph", "data-subgraph": b.id } : terminal(b) ? { class: "terminal " + b.kind, "data-terminal": b.kind + "s." + b.title } : { class: ("block " + b.kind).trim(), "data-block": b.id };
    const g = el("g", attrs, view);
    if (selected === b.id) g.classList.add("selected");
    g.addEventListener("click", (ev) => {
      ev.stopPropagation();
      select(b.id);
    });
    if (terminal(b)) {
      el("rect", { x, y, width: w, height: h, rx: h / 2, fill, stroke }, g);
      el("text", { x: x + w / 2, y: y + h / 2 + 3.5, "font-size": 10, "text-anchor": "middle" }, g, b.title);
      return;
    }
    const stateful = D.look.stateful.includes(b.kind);
    el("rect", { x, y, width: w, height: h, rx: stateful || closed ? 8 : 3, fill, stroke, "stroke-width": stateful ? 1.8 : 1 }, g);
    if (closed) el("rect", { x: x + 2.5, y: y + 2.5, width: w - 5, height: h - 5, rx: 5.5, fill: "none", stroke, "stroke-width": 0.7 }, g);
    el("text", { x: x + w / 2, y: y + 15, "font-size": 11, "font-weight": "bold", "text-anchor": "middle" }, g, b.title);
    el("text", { x: x + w / 2, y: y + 27, "font-size": 9, fill: "#666666", "text-anchor": "middle" }, g, b.subtitle);
    el("path", { d: `M${x},${y + HEAD} L${x + w},${y + HEAD}`, stroke, "stroke-width": 0.5 }, g);
    b.ins.forEach(([, label, isConst], i) => {
      const py = y + HEAD + i * ROW + ROW / 2;
      el("rect", { x: x - 2.5, y: py - 2.5, width: 5, height: 5, rx: 2.5, fill: isConst ? D.look.grey : stroke, stroke }, g);
      el("text", { x: x + 6, y: py + 3.5, "font-size": 9, fill: isConst ? D.look.grey : D.look.ink }, g, label);
    });
    b.outs.forEach(([, label], i) => {
      const py = y + HEAD + i * ROW + ROW / 2;
      el("rect", { x: x + w - 2.5, y: py - 2.5, width: 5, height: 5, rx: 2.5, fill: stroke, stroke }, g);
      el("text", { x: x + w - 6, y: py + 3.5, "font-size": 9, "text-anchor": "end" }, g, label);
    });
    if (closed) toggle(g, b.id, x + 4, y + 4, "+");
  }

  function render() {
    const vis = visible();
    const { at, size } = layout(vis);
    view.replaceChildren();
    placed = new Map();
    el("text", { x: 16, y: 24, "font-size": 13, "font-weight": "bold" }, view, D.title);
    frames = new Map(vis.clusters.map((c) => [c, at.get("cluster:" + c)]));
    for (const c of [...vis.clusters].sort((a, b) => levels(a) - levels(b))) drawCluster(c, ...frames.get(c));
    for (const [id, box] of vis.items) {
      const [x, y, w, h] = at.get(id);
      placed.set(id, { x, y, w, h, box });
    }
    const marked = new Set();
    vis.wires.forEach((w) => drawWire(w, marked));
    for (const [id, p] of placed) drawBox(p.box, p.x, p.y, p.w, p.h);
    view.dataset.width = size[0];
    view.dataset.height = size[1];
    document.body.dataset.rendered = String(Number(document.body.dataset.rendered || 0) + 1);
  }

  // ----- details of a block -------------------------------------------------------------------
  const details = document.getElementById("details");

  function node(tag, parent, text, cls) {
    const e = document.createElement(tag);
    if (text !== undefined) e.textContent = text;
    if (cls) e.className = cls;
    parent.appendChild(e);
    return e;
  }

  function table(parent, head, rows) {
    const t = node("table", parent);
    const tr = node("tr", t);
    head.forEach((h) => node("th", tr, h));
    for (const row of rows) {
      const r = node("tr", t);
      row.forEach((cell) => node("td", r, cell));
    }
  }

  const typeText = (p) => (p.dtype ? p.dtype + (p.shape.length ? "[" + p.shape.join(",") + "]" : "") : "");

  function select(id) {
    selected = id;
    for (const g of view.querySelectorAll(".selected")) g.classList.remove("selected");
    const drawn = placed.get(id);
    const box = drawn ? drawn.box : boxes.get(id) || closedBox(id);
    for (const g of view.querySelectorAll(`[data-block="${CSS.escape(id)}"], [data-subgraph="${CSS.escape(id)}"]`)) g.classList.add("selected");
    const info = box.info || {};
    details.replaceChildren();
    node("h2", details, terminal(box) ? box.kind + "s." + box.title : id);
    if (info.type) node("p", details, info.type, "type");
    if (box.kind === "subgraph" || subgraphs.has(id)) {
      const open = opened.has(id);
      const b = node("button", details, open ? "close subgraph" : "open subgraph");
      b.type = "button";
      b.addEventListener("click", () => {
        open ? opened.delete(id) : opened.add(id);
        render();
        select(id);
      });
    }
    if (info.where) node("p", details, "defined at " + info.where + (info.rate > 1 ? ` · every ${info.rate} ticks` : ""), "where");
    if (info.file) node("p", details, "file " + info.file, "where");
    if (info.comment) node("pre", details, info.comment, "comment");
    const ports = info.ports || { in: [], out: [] };
    if (ports.in.length) {
      node("h3", details, "Inputs");
      table(details, ["port", "type", "unit", "from", "about"], ports.in.map((p) => [p.name, typeText(p), p.unit || "", p.from || "", p.doc || ""]));
    }
    if (ports.out.length) {
      node("h3", details, "Outputs");
      table(details, ["port", "type", "unit", "shows", "about"], ports.out.map((p) => [p.name, typeText(p), p.unit || "", p.state ? "state " + p.state : "", p.doc || ""]));
    }
    if (info.params && info.params.length) {
      node("h3", details, "Parameters");
      table(details, ["name", "value", "set at", "comment"], info.params.map((p) => [p.name, p.value, p.where, p.comment || p.doc]));
    }
    if (info.doc) {
      node("h3", details, "Docs");
      node("pre", details, info.doc, "doc");
    }
  }

  // ----- search, pan and zoom, tooltips -------------------------------------------------------
  const search = document.getElementById("search");
  const matches = document.getElementById("matches");

  function reveal(id) {
    const home = boxes.has(id) ? boxes.get(id).cluster : parentOf(id);
    for (let p = home; p; p = parentOf(p)) opened.add(p);
    render();
    select(id);
    const p = placed.get(id);
    const [x, y, w, h] = p ? [p.x, p.y, p.w, p.h] : frames.get(id);
    const k = Math.max(1, zoom.k);
    const r = canvas.getBoundingClientRect();
    Object.assign(zoom, { k, x: r.width / 2 - (x + w / 2) * k, y: r.height / 2 - (y + h / 2) * k });
    apply();
    matches.replaceChildren();
  }

  search.addEventListener("input", () => {
    const q = search.value.trim().toLowerCase();
    matches.replaceChildren();
    if (!q) return;
    const found = [...D.boxes.filter((b) => b.id.toLowerCase().includes(q)).map((b) => b.id), ...D.clusters.filter((c) => c.id.toLowerCase().includes(q)).map((c) => c.id)];
    for (const id of found.slice(0, 30)) {
      const li = node("li", matches, id);
      li.dataset.match = id;
      li.addEventListener("click", () => reveal(id));
    }
  });
  search.addEventListener("keydown", (ev) => {
    const first = matches.querySelector("li");
    if (ev.key === "Enter" && first) reveal(first.dataset.match);
  });

  const zoom = { k: 1, x: 0, y: 0 };
  const apply = () => view.setAttribute("transform", `translate(${zoom.x},${zoom.y}) scale(${zoom.k})`);

  function fit() {
    const r = canvas.getBoundingClientRect();
    const k = Math.min(1.5, r.width / Number(view.dataset.width), r.height / Number(view.dataset.height));
    Object.assign(zoom, { k, x: (r.width - Number(view.dataset.width) * k) / 2, y: 0 });
    apply();
  }

  canvas.addEventListener("wheel", (ev) => {
    ev.preventDefault();
    const r = canvas.getBoundingClientRect();
    const f = Math.exp(-ev.deltaY * 0.0015);
    const mx = ev.clientX - r.left, my = ev.clientY - r.top;
    Object.assign(zoom, { k: zoom.k * f, x: mx - (mx - zoom.x) * f, y: my - (my - zoom.y) * f });
    apply();
  }, { passive: false });
  let drag = null;
  canvas.addEventListener("pointerdown", (ev) => {
    drag = { x: ev.clientX - zoom.x, y: ev.clientY - zoom.y };
  });
  window.addEventListener("pointermove", (ev) => {
    if (!drag) return;
    Object.assign(zoom, { x: ev.clientX - drag.x, y: ev.clientY - drag.y });
    apply();
  });
  window.addEventListener("pointerup", () => (drag = null));

  const tipBox = document.getElementById("tip");
  function showTip(ev, text) {
    tipBox.textContent = text;
    tipBox.hidden = false;
    tipBox.style.left = ev.clientX + 12 + "px";
    tipBox.style.top = ev.clientY + 12 + "px";
  }
  function hideTip() {
    tipBox.hidden = true;
  }

  document.getElementById("fit").addEventListener("click", fit);
  document.getElementById("open-all").addEventListener("click", () => {
    D.clusters.forEach((c) => opened.add(c.id));
    render();
  });
  document.getElementById("close-all").addEventListener("click", () => {
    opened.clear();
    render();
  });

  render();
  fit();
})();
