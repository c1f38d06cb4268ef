/* taskhier grid viewer: the four-room house and taxi episodes in the player shell.
 *
 * Reads the data of taskhier.viewer.grid.episode_data: grid {width, height, y_up, walls
 * [[x0, y0, x1, y1]] on cell corners, landmarks {name: [x, y]}}, steps {x, y, passenger,
 * destination, action, reward, tree} (one entry per row; tree is a tree's number in the
 * TreeTable data trees, or null), trees, graph, heat {maps {context: rows of y then x}, context per row, low,
 * high} or null. Draws one SVG; state(i) reads the drawn positions back from it.
 */
"use strict";

(() => {
  const d = Player.data();
  const g = d.grid;
  const s = d.steps;
  const taxi = d.domain === "taxi";
  const CELL = taxi ? 88 : 48;
  const MARGIN = CELL;
  const NS = "http://www.w3.org/2000/svg";
  const COLOURS = { R: "#d64830", G: "#3ca050", Y: "#deb428", B: "#3c6ec8", exit: "#26a269" };
  const NAMES = ["R", "G", "Y", "B"];
  const AGENT = taxi ? "taxi" : "robot";
  let heatOn = Boolean(d.heat);

  function svg(tag, attrs, parent) {
    const node = document.createElementNS(NS, tag);
    for (const [key, value] of Object.entries(attrs)) node.setAttribute(key, String(value));
    if (parent) parent.append(node);
    return node;
  }

  // Screen position of a cell corner, and of a cell's top-left corner.
  const cornerX = (x) => MARGIN + x * CELL;
  const cornerY = (y) => MARGIN + (g.y_up ? g.height - y : y) * CELL;
  const cellX = (x) => cornerX(x);
  const cellY = (y) => (g.y_up ? cornerY(y + 1) : cornerY(y));
  // And back: the cell whose centre is at screen (px, py).
  const fromX = (px) => Math.round((px - MARGIN) / CELL - 0.5);
  const fromY = (py) => {
    const row = Math.round((py - MARGIN) / CELL - 0.5);
    return g.y_up ? g.height - 1 - row : row;
  };

  function landmarkOf(index) {
    const cell = g.landmarks[NAMES[index]];
    return cell ? cell : null;
  }

  function heatColour(value, low, high) {
    const t = high > low ? (value - low) / (high - low) : 1;
    const a = [255, 244, 232];
    const b = [30, 110, 180];
    const mix = a.map((v, k) => Math.round(v + (b[k] - v) * t));
    return `rgb(${mix.join(",")})`;
  }

  let root = null;
  let heatLayer = null;
  const heatCells = [];
  let agent = null;
  let passenger = null;
  let destination = null;
  let trail = null;

  function setup(stage) {
    const width = (g.width + 2) * CELL;
    const height = (g.height + 2) * CELL;
    root = svg("svg", { id: "th-grid", viewBox: `0 0 ${width} ${height}`, width, height });
    svg("rect", { x: cornerX(0), y: MARGIN, width: g.width * CELL, height: g.height * CELL, fill: "#fafaf6" }, root);
    heatLayer = svg("g", { id: "th-heat" }, root);
    for (let y = 0; y < g.height; y++) {
      for (let x = 0; x < g.width; x++) {
        const rect = svg("rect", { x: cellX(x), y: cellY(y), width: CELL, height: CELL, fill: "none" }, heatLayer);
        const label = svg("text", {
          x: cellX(x) + CELL / 2, y: cellY(y) + CELL - 5, "text-anchor": "middle",
          "font-size": 10, fill: "#333",
        }, heatLayer);
        heatCells.push({ x, y, rect, label });
      }
    }
    const lines = svg("g", { stroke: "#dcdcd4", "stroke-width": 1 }, root);
    for (let x = 0; x <= g.width; x++) {
      svg("line", { x1: cornerX(x), y1: MARGIN, x2: cornerX(x), y2: MARGIN + g.height * CELL }, lines);
    }
    for (let y = 0; y <= g.height; y++) {
      svg("line", { x1: MARGIN, y1: cornerY(y), x2: MARGIN + g.width * CELL, y2: cornerY(y) }, lines);
    }
    for (const [name, [x, y]] of Object.entries(g.landmarks)) {
      const colour = COLOURS[name] || "#888";
      svg("rect", {
        x: cellX(x) + 3, y: cellY(y) + 3, width: CELL - 6, height: CELL - 6, fill: colour,
        "fill-opacity": 0.25, class: "th-landmark", "data-name": name,
      }, root);
      const label = svg("text", {
        x: cellX(x) + 6, y: cellY(y) + 15, "font-size": 12, "font-weight": 600, fill: colour,
      }, root);
      label.textContent = name;
    }
    destination = svg("rect", {
      id: "th-destination", width: CELL - 4, height: CELL - 4, fill: "none",
      "stroke-width": 4, visibility: "hidden",
    }, root);
    trail = svg("polyline", { id: "th-trail", fill: "none", stroke: "#d64830", "stroke-opacity": 0.35, "stroke-width": 3 }, root);
    const walls = svg("g", { stroke: "#28282f", "stroke-width": 4, "stroke-linecap": "square" }, root);
    for (const [x0, y0, x1, y1] of g.walls) {
      svg("line", { x1: cornerX(x0), y1: cornerY(y0), x2: cornerX(x1), y2: cornerY(y1) }, walls);
    }
    passenger = svg("circle", { id: "th-passenger", r: CELL / 7, stroke: "#fff", "stroke-width": 2, visibility: "hidden" }, root);
    agent = svg(taxi ? "rect" : "circle", taxi
      ? { id: "th-agent", width: CELL * 0.6, height: CELL * 0.6, rx: 6, fill: "#28282f" }
      : { id: "th-agent", r: CELL * 0.3, fill: "#d64830" }, root);
    agent.style.cursor = "pointer";
    agent.addEventListener("click", () => player.select(AGENT));
    // The passenger rides above the taxi, so it is drawn last.
    root.append(passenger);
    stage.append(root);
  }

  function place(node, x, y) {
    // Centre `node` (circle or rect) on cell (x, y).
    const cx = cellX(x) + CELL / 2;
    const cy = cellY(y) + CELL / 2;
    if (node.tagName === "circle") {
      node.setAttribute("cx", cx);
      node.setAttribute("cy", cy);
    } else {
      node.setAttribute("x", cx - Number(node.getAttribute("width")) / 2);
      node.setAttribute("y", cy - Number(node.getAttribute("height")) / 2);
    }
  }

  function centre(node) {
    if (node.tagName === "circle") return [Number(node.getAttribute("cx")), Number(node.getAttribute("cy"))];
    return [
      Number(node.getAttribute("x")) + Number(node.getAttribute("width")) / 2,
      Number(node.getAttribute("y")) + Number(node.getAttribute("height")) / 2,
    ];
  }

  function drawHeat(i) {
    const heat = d.heat;
    const map = heat && heatOn ? heat.maps[heat.context[i]] : null;
    heatLayer.setAttribute("visibility", map ? "visible" : "hidden");
    if (!map) return;
    for (const cell of heatCells) {
      const value = map[cell.y][cell.x];
      cell.rect.setAttribute("fill", heatColour(value, heat.low, heat.high));
      cell.label.textContent = value.toFixed(1);
      cell.label.setAttribute("fill", value > (heat.low + heat.high) / 2 ? "#fff" : "#333");
    }
  }

  function render(i) {
    drawHeat(i);
    place(agent, s.x[i], s.y[i]);
    const points = [];
    for (let k = Math.max(0, i - 30); k <= i; k++) {
      points.push(`${cellX(s.x[k]) + CELL / 2},${cellY(s.y[k]) + CELL / 2}`);
    }
    trail.setAttribute("points", points.join(" "));
    if (!taxi) return;
    const dest = landmarkOf(s.destination[i]);
    destination.setAttribute("visibility", dest ? "visible" : "hidden");
    if (dest) {
      place(destination, dest[0], dest[1]);
      destination.setAttribute("stroke", COLOURS[NAMES[s.destination[i]]]);
    }
    const p = s.passenger[i];
    passenger.setAttribute("visibility", "visible");
    passenger.setAttribute("fill", COLOURS[NAMES[p === 4 ? s.destination[i] : p]]);
    if (p === 4) {
      place(passenger, s.x[i], s.y[i]);
      passenger.setAttribute("data-in-taxi", "1");
    } else {
      const at = landmarkOf(p);
      place(passenger, at[0], at[1]);
      passenger.removeAttribute("data-in-taxi");
    }
  }

  function earned(i) {
    let total = 0;
    for (let k = 0; k < i; k++) total += s.reward[k] || 0;
    return total;
  }

  function state(i) {
    // What is drawn now (read back from the SVG), beside what row i says.
    const [ax, ay] = centre(agent);
    const out = {
      frame: player.tick(), row: i, agent: [fromX(ax), fromY(ay)], action: s.action[i],
      reward: s.reward[i], heat: heatLayer.getAttribute("visibility") === "visible",
    };
    if (out.heat) {
      const cell = heatCells.find((c) => c.x === out.agent[0] && c.y === out.agent[1]);
      out.value = cell ? Number(cell.label.textContent) : null;
    }
    if (taxi) {
      const [px, py] = centre(passenger);
      out.passenger = passenger.hasAttribute("data-in-taxi") ? "in taxi" : [fromX(px), fromY(py)];
      const [dx, dy] = centre(destination);
      out.destination = [fromX(dx), fromY(dy)];
    }
    return out;
  }

  const frames = s.x.length;
  const player = Player.create({
    title: document.title,
    frames,
    time: (i) => i * d.seconds,
    setup,
    render,
    state,
    status: (i) => `step ${i}/${frames - 1}  return ${earned(i)}` + (s.action[i] ? `  next: ${s.action[i]}` : "  (end)"),
    tree: (i, key) => (key === AGENT ? Player.tree(d.trees, s.tree[i]) : null),
    graph: (key) => (key === AGENT ? d.graph : null),
    keys: [AGENT],
    log: (i) => {
      const lines = [];
      for (let k = Math.max(0, i - 6); k < i; k++) lines.push(`step ${k}: ${s.action[k]} (${s.reward[k]})`);
      return lines;
    },
  });
  if (d.heat) {
    player.addToggle("th-heat-toggle", `learned values (${d.heat.method})`, true, (on) => { heatOn = on; });
  }
  player.select(AGENT);
  player.redraw();
})();
