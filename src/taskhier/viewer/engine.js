/* A user's Engine live (taskhier.viewer.monitor.watch): each streamed tick is a frame with
 * its tick number, time, command and execution tree; the side panel shows the tree and the
 * task graph (data.graph) with the active path. See player.js for the shell. */
"use strict";

(() => {
  const d = Player.data();
  const frames = d.frames;
  const table = { nodes: [], trees: [] };
  const treeOf = [];
  const KEY = "engine";
  let box = null;

  function render(i) {
    const f = frames[i];
    box.replaceChildren();
    const head = document.createElement("h2");
    head.textContent = `tick ${f.tick}   t = ${f.time}`;
    const list = document.createElement("table");
    list.id = "th-command";
    for (const [effector, value] of Object.entries(f.command)) {
      const row = list.insertRow();
      row.insertCell().textContent = effector;
      row.insertCell().textContent = JSON.stringify(value);
    }
    box.append(head, list);
  }

  const player = Player.create({
    title: d.title,
    frames: frames.length,
    live: true,
    time: (i) => frames[i].time,
    setup(stage) {
      box = document.createElement("div");
      box.id = "th-engine";
      box.style.cssText = "align-self: flex-start; font-family: ui-monospace, monospace";
      stage.append(box);
    },
    render,
    state: (i) => frames[i] || null,
    status: (i) => `tick ${frames[i].tick}`,
    tree: (i, key) => (key === KEY ? Player.tree(table, treeOf[i]) : null),
    graph: (key) => (key === KEY ? d.graph : null),
    keys: [KEY],
  });
  player.select(KEY);

  window.taskhierLive = (message) => {
    if (message.kind !== "tick") return;
    const base = table.nodes.length;
    table.nodes.push(...message.table.nodes);
    table.trees.push(message.table.trees[0].map((id) => id + base));
    frames.push(message.frame);
    treeOf.push(table.trees.length - 1);
    player.grow(frames.length);
  };
})();
