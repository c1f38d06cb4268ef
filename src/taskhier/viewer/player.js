/* taskhier player shell: play, pause, speed, scrubber, keyboard steps, and a side panel with
 * an entity's execution tree and task graph. Shared by every taskhier viewer.
 *
 * Contract (stable; the soccer, four-room and taxi viewers and the live monitor use it):
 *
 *   Player.data()  -> the page's inline data (the `data` given to taskhier.viewer.page.page).
 *   Player.tree(table, n) -> tree n of a taskhier.viewer.trees.TreeTable's data ({nodes,
 *                    trees}) as the node objects tree(i, key) returns (null for n null)
 *   Player.create(spec) -> player, where spec has
 *     title     string shown in the header
 *     frames    number of frames now (frames are 0 .. frames-1; player.grow(n) adds more)
 *     time(i)   simulated time of frame i in seconds (non-decreasing); playback at speed s
 *               shows, after w wall seconds, the last frame whose time <= start + s * w
 *     setup(stage)  optional: called once, before the first frame is drawn, with the <div>
 *               the domain draws in (e.g. to put its <svg> there); also player.stage
 *     render(i, stage)  draw frame i (called from create for frame 0 when there are frames)
 *     state(i)  optional: a JSON-able object of what frame i draws (positions, marks) for
 *               tests and tools: window.taskhierViewer.state(i)
 *     status(i) optional: one line of text for the header (clock, score, game state)
 *     tree(i, key)  optional: the execution tree of entity `key` at frame i, as a list of
 *               nodes in pre-order {path, module, action, status, block} (path "A/B/C" gives
 *               the depth), or null when there is none at that frame
 *     graph(key)    optional: the task graph of `key`, a pre-order list {path, module} of
 *               instance paths; nodes whose path is in the shown tree are highlighted
 *     keys      optional: the selectable entities (e.g. robot names); player.select(key)
 *               shows that entity's tree (the domain calls it when one is clicked)
 *     log(i)    optional: a short list of strings (recent events) shown under the panel
 *     speed     optional initial playback speed (default 1)
 *   player.stage         the element to draw in
 *   player.tick()        the frame shown;  player.setTick(i) shows frame i (clamped)
 *   player.grow(n)       there are now n frames (live monitor); if the last frame was shown,
 *                        the new last one is shown (drawn once for a burst of grows)
 *   player.select(key)   show key's tree and graph (null: none)
 *   player.addToggle(id, label, checked, onChange(checked)) a checkbox in the controls
 *   player.play(), player.pause(), player.playing()
 *
 *   window.taskhierViewer = {tick(), setTick(i), state(i), frames(), select(key),
 *     selected(), shownTree(), play(), pause(), playing(), speed()}
 *   is set by Player.create, so a test (Playwright) reads back what is drawn.
 *
 * Keys: Space play/pause; ArrowRight / ArrowLeft one frame (with Shift ten); PageDown /
 * PageUp a hundred; Home / End the first / last frame; + / - faster / slower.
 */
"use strict";

const Player = (() => {
  const SPEEDS = [0.25, 0.5, 1, 2, 4, 8, 16, 32];

  function data() {
    const element = document.getElementById("taskhier-data");
    return element ? JSON.parse(element.textContent) : {};
  }

  function el(tag, attrs, text) {
    const node = document.createElement(tag);
    for (const [key, value] of Object.entries(attrs || {})) node.setAttribute(key, value);
    if (text !== undefined) node.textContent = text;
    return node;
  }

  function layout(title) {
    const app = el("div", { id: "th-app" });
    const header = el("div", { id: "th-header" });
    header.append(el("h1", {}, title), el("span", { id: "th-status" }));
    const main = el("div", { id: "th-main" });
    const stage = el("div", { id: "th-stage" });
    const side = el("div", { id: "th-side" });
    side.append(
      el("h2", { id: "th-tree-title" }, "Execution tree"),
      el("div", { id: "th-tree-box" }),
      el("h2", {}, "Task graph"),
      el("div", { id: "th-graph-box" }),
      el("h2", {}, "Events"),
      el("div", { id: "th-log" }),
    );
    main.append(stage, side);
    const controls = el("div", { id: "th-controls" });
    const play = el("button", { id: "th-play", type: "button", title: "Space" }, "Play");
    const speed = el("select", { id: "th-speed", title: "+ / -" });
    for (const s of SPEEDS) speed.append(el("option", { value: String(s) }, `${s}×`));
    const scrubber = el("input", { id: "th-scrubber", type: "range", min: "0", max: "0", step: "1", value: "0" });
    const label = el("span", { id: "th-tick" });
    const toggles = el("span", { id: "th-toggles" });
    controls.append(play, speed, scrubber, label, toggles);
    app.append(header, main, controls);
    document.body.append(app);
    return { stage, play, speed, scrubber, label, toggles };
  }

  function showTree(box, nodes) {
    box.replaceChildren();
    if (!nodes) {
      box.append(el("div", { class: "th-empty" }, "no tree at this tick (click a robot; trees need --trace)"));
      return;
    }
    const list = el("ul", { class: "th-tree", id: "th-tree" });
    for (const node of nodes) {
      const depth = node.path.split("/").length - 1;
      const item = el("li", { "data-path": node.path, style: `padding-left:${depth}em` });
      item.append(
        el("span", { class: "th-module" }, node.module),
        document.createTextNode(" "),
        el("span", { class: "th-action" }, node.action == null ? "" : String(node.action)),
        document.createTextNode(" "),
        el("span", { class: `th-status-${node.status}` }, node.status || ""),
      );
      if (node.block != null && node.block !== "") {
        item.append(document.createTextNode(" "), el("span", { class: "th-block" }, String(node.block)));
      }
      item.title = node.path;
      list.append(item);
    }
    box.append(list);
  }

  function showGraph(box, graph, nodes) {
    box.replaceChildren();
    if (!graph) {
      box.append(el("div", { class: "th-empty" }, "no task graph for this selection"));
      return;
    }
    const active = new Set((nodes || []).map((n) => n.path));
    const list = el("ul", { class: "th-graph", id: "th-graph" });
    for (const node of graph) {
      const depth = node.path.split("/").length - 1;
      const on = active.has(node.path);
      const leaf = node.path.slice(node.path.lastIndexOf("/") + 1);
      const text = leaf === node.module ? leaf : `${leaf} (${node.module})`;
      const item = el("li", { "data-path": node.path, style: `padding-left:${depth}em` }, text);
      if (on) item.classList.add("th-active");
      list.append(item);
    }
    box.append(list);
  }

  function create(spec) {
    const ui = layout(spec.title || "taskhier");
    let frames = Math.max(0, spec.frames | 0);
    let current = 0;
    let selected = null;
    let shown = null;
    let timer = null;
    let speed = spec.speed || 1;
    let origin = null;
    let pending = null;
    ui.speed.value = String(speed);
    if (spec.setup) spec.setup(ui.stage);

    function lastAtOrBefore(t) {
      let lo = 0;
      let hi = frames - 1;
      while (lo < hi) {
        const mid = (lo + hi + 1) >> 1;
        if (spec.time(mid) <= t) lo = mid;
        else hi = mid - 1;
      }
      return lo;
    }

    function side() {
      const title = document.getElementById("th-tree-title");
      shown = selected !== null && spec.tree && frames ? spec.tree(current, selected) : null;
      title.textContent = selected === null ? "Execution tree" : `Execution tree of ${selected}`;
      showTree(document.getElementById("th-tree-box"), shown);
      const graph = selected !== null && spec.graph ? spec.graph(selected) : null;
      showGraph(document.getElementById("th-graph-box"), graph, shown);
      const log = document.getElementById("th-log");
      log.replaceChildren(...(spec.log && frames ? spec.log(current) : []).map((line) => el("div", {}, line)));
    }

    function draw() {
      ui.scrubber.max = String(Math.max(0, frames - 1));
      ui.scrubber.value = String(current);
      if (!frames) {
        ui.label.textContent = "no frames yet";
        return;
      }
      ui.label.textContent = `${current + 1}/${frames}  ${spec.time(current).toFixed(2)} s`;
      spec.render(current, ui.stage);
      if (spec.status) document.getElementById("th-status").textContent = spec.status(current);
      side();
    }

    function setTick(i) {
      const next = Math.min(Math.max(0, Math.round(Number(i) || 0)), Math.max(0, frames - 1));
      current = next;
      draw();
      return current;
    }

    function step() {
      if (!frames) return;
      const wall = performance.now() / 1000;
      const target = origin.time + (wall - origin.wall) * speed;
      const next = lastAtOrBefore(target);
      if (next !== current) setTick(next);
      if (next >= frames - 1 && !spec.live) pause();
    }

    function play() {
      if (timer !== null || !frames) return;
      if (current >= frames - 1 && !spec.live) current = 0;
      origin = { wall: performance.now() / 1000, time: spec.time(current) };
      timer = setInterval(step, 30);
      ui.play.textContent = "Pause";
    }

    function pause() {
      if (timer !== null) clearInterval(timer);
      timer = null;
      ui.play.textContent = "Play";
    }

    function setSpeed(s) {
      speed = s;
      ui.speed.value = String(s);
      if (timer !== null) origin = { wall: performance.now() / 1000, time: spec.time(current) };
    }

    function shift(delta) {
      const index = SPEEDS.indexOf(speed);
      const next = SPEEDS[Math.min(SPEEDS.length - 1, Math.max(0, (index < 0 ? 2 : index) + delta))];
      setSpeed(next);
    }

    ui.play.addEventListener("click", () => (timer === null ? play() : pause()));
    ui.speed.addEventListener("change", () => setSpeed(Number(ui.speed.value)));
    ui.scrubber.addEventListener("input", () => {
      setTick(Number(ui.scrubber.value));
      if (timer !== null) origin = { wall: performance.now() / 1000, time: spec.time(current) };
    });
    document.addEventListener("keydown", (event) => {
      if (event.target instanceof HTMLSelectElement) return;
      const big = event.shiftKey ? 10 : 1;
      const moves = {
        ArrowRight: big, ArrowLeft: -big, PageDown: 100, PageUp: -100,
      };
      if (event.key in moves) setTick(current + moves[event.key]);
      else if (event.key === "Home") setTick(0);
      else if (event.key === "End") setTick(frames - 1);
      else if (event.key === " ") timer === null ? play() : pause();
      else if (event.key === "+" || event.key === "=") shift(1);
      else if (event.key === "-") shift(-1);
      else return;
      event.preventDefault();
    });

    const player = {
      stage: ui.stage,
      tick: () => current,
      setTick,
      frames: () => frames,
      grow(n) {
        const follow = current >= frames - 1;
        frames = Math.max(frames, n | 0);
        if (follow) current = Math.max(0, frames - 1);
        if (pending === null) {
          pending = setTimeout(() => {
            pending = null;
            draw();
          }, 0);
        }
      },
      select(key) {
        selected = key;
        if (frames) draw();
        else side();
      },
      selected: () => selected,
      addToggle(id, label, checked, onChange) {
        const box = el("input", { id, type: "checkbox" });
        box.checked = Boolean(checked);
        box.addEventListener("change", () => {
          onChange(box.checked);
          draw();
        });
        const wrap = el("label", {});
        wrap.append(box, document.createTextNode(` ${label}`));
        ui.toggles.append(wrap);
        return box;
      },
      play,
      pause,
      playing: () => timer !== null,
      redraw: draw,
    };
    window.taskhierViewer = {
      tick: () => current,
      setTick,
      state: (i) => (spec.state ? spec.state(i === undefined ? current : i) : null),
      frames: () => frames,
      select: (key) => player.select(key),
      selected: () => selected,
      shownTree: () => shown,
      play,
      pause,
      playing: () => timer !== null,
      speed: () => speed,
    };
    if (frames) draw();
    else ui.label.textContent = "no frames yet";
    return player;
  }

  function tree(table, number) {
    if (number === null || number === undefined || !table.trees[number]) return null;
    return table.trees[number].map((id) => {
      const [path, module, action, status, block] = table.nodes[id];
      return { path, module, action, status, block };
    });
  }

  return { create, data, tree };
})();
