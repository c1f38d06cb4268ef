/* The SPL 2010 soccer field on the player shell (see player.js for the shell's contract).
 *
 * Data (taskhier.viewer.soccer.page_data): field (metres), robots [{name, team, player}],
 * colours, goals, frames [[t, ball_x, ball_y, poses, statuses, beliefs, game]] in mm and
 * mrad, events [[t, text]], trees {table, robots: {name: [[frame, tree]]}, graphs}.
 * Drawn in SVG in field metres (y up on screen). Clicking a robot shows its tree.
 * window.taskhierSoccer.push(frame) / .event(e) / .tree(name, table) feed a live page (the
 * monitor, through window.taskhierLive and live.js): each pushed frame is drawn as it
 * comes when the last frame was on screen.
 */
"use strict";

(() => {
  const d = Player.data();
  const NS = "http://www.w3.org/2000/svg";
  const F = d.field;
  const names = d.robots.map((r) => r.name);
  const frames = d.frames;
  const events = d.events;
  const trees = d.trees || { table: { nodes: [], trees: [] }, robots: {}, graphs: {} };
  const STATUS = { u: "up", f: "fallen", g: "getting_up", p: "penalised", l: "limp" };
  const SURE = ["lost", "uncertain", "localised"];
  let showBeliefs = Boolean(d.live) || frames.some((f) => f[5].some((b) => b !== null));
  const parts = {};
  let ballMark = null;
  let svg = null;
  let player = null;

  function node(tag, attrs, parent) {
    const n = document.createElementNS(NS, tag);
    for (const [k, v] of Object.entries(attrs)) n.setAttribute(k, String(v));
    if (parent) parent.append(n);
    return n;
  }

  function drawField(root) {
    const L = F.half_length, W = F.half_width, w = F.line_width;
    const CL = L + w / 2 + F.border, CW = W + w / 2 + F.border;
    node("rect", { x: -CL, y: -CW, width: 2 * CL, height: 2 * CW, fill: "#3c8d3c" }, root);
    const lines = node("g", { fill: "none", stroke: "white", "stroke-width": w }, root);
    node("rect", { x: -L, y: -W, width: 2 * L, height: 2 * W }, lines);
    node("line", { x1: 0, y1: -W, x2: 0, y2: W }, lines);
    node("circle", { cx: 0, cy: 0, r: F.centre_circle_diameter / 2 }, lines);
    for (const sign of [-1, 1]) {
      const gx = sign * L;
      const depth = F.penalty_box_depth, half = F.penalty_box_width / 2;
      node("rect", { x: Math.min(gx, gx - sign * depth), y: -half, width: depth, height: 2 * half }, lines);
      const mark = gx - sign * F.penalty_mark_distance;
      node("line", { x1: mark - 0.05, y1: 0, x2: mark + 0.05, y2: 0 }, lines);
      const goal = sign < 0 ? d.goals.A : d.goals.B;
      const back = sign * (L + F.goal_depth);
      node("rect", {
        x: Math.min(gx, back), y: -F.goal_width / 2, width: F.goal_depth, height: F.goal_width,
        fill: goal, "fill-opacity": 0.6, stroke: "none",
      }, root);
      for (const py of [-F.goal_width / 2, F.goal_width / 2]) {
        node("circle", { cx: gx, cy: -py, r: F.post_diameter / 2, fill: goal, stroke: "white", "stroke-width": 0.01 }, root);
      }
    }
    node("line", { x1: -0.05, y1: 0, x2: 0.05, y2: 0, stroke: "white", "stroke-width": w }, root);
  }

  function drawRobot(root, robot) {
    const colour = d.colours[robot.team];
    const belief = node("g", { class: "th-belief", "data-belief": robot.name, "pointer-events": "none" }, root);
    const link = node("line", { stroke: colour, "stroke-width": 0.015, "stroke-dasharray": "0.04 0.03" }, belief);
    const ghost = node("g", {}, belief);
    node("circle", { r: d.robot_radius, fill: "none", stroke: colour, "stroke-width": 0.02, "stroke-dasharray": "0.05 0.03" }, ghost);
    node("line", { x1: 0, y1: 0, x2: 0.16, y2: 0, stroke: colour, "stroke-width": 0.02 }, ghost);
    const seen = node("circle", { r: d.ball_radius * 1.3, fill: "none", stroke: "#ff8c00", "stroke-width": 0.015 }, belief);
    const sight = node("line", { stroke: "#ff8c00", "stroke-width": 0.008, "stroke-dasharray": "0.03 0.03" }, belief);
    const body = node("g", { class: "th-robot", "data-robot": robot.name, cursor: "pointer" }, root);
    const disc = node("circle", { r: d.robot_radius, fill: colour, stroke: "black", "stroke-width": 0.015 }, body);
    const heading = node("line", { x1: 0, y1: 0, x2: 0.18, y2: 0, stroke: "black", "stroke-width": 0.025 }, body);
    const label = node("g", { "pointer-events": "none" }, root);
    const number = node("text", {
      "text-anchor": "middle", "dominant-baseline": "central", "font-size": 0.11,
      "font-family": "sans-serif", "font-weight": "bold", fill: "white",
    }, label);
    number.textContent = String(robot.player);
    const mark = node("text", {
      "text-anchor": "middle", y: -0.17, "font-size": 0.1, "font-family": "sans-serif",
      "font-weight": "bold", fill: "#ffeb3b", stroke: "black", "stroke-width": 0.004,
    }, label);
    body.addEventListener("click", () => player.select(robot.name));
    parts[robot.name] = { belief, link, ghost, seen, sight, body, disc, heading, label, mark };
  }

  function setup(stage) {
    const CL = F.half_length + F.line_width / 2 + F.border;
    const CW = F.half_width + F.line_width / 2 + F.border;
    svg = node("svg", { viewBox: `${-CL} ${-CW} ${2 * CL} ${2 * CW}`, width: 1000, height: Math.round(1000 * CW / CL), id: "th-field" });
    drawField(svg);
    for (const robot of d.robots) drawRobot(svg, robot);
    ballMark = node("circle", { r: d.ball_radius * 1.5, fill: "#ff8c00", stroke: "black", "stroke-width": 0.01, id: "th-ball" }, svg);
    stage.append(svg);
  }

  function decode(i) {
    const f = frames[i];
    const robots = {};
    names.forEach((name, k) => {
      const b = f[5][k];
      robots[name] = {
        x: f[3][3 * k] / 1000, y: f[3][3 * k + 1] / 1000, theta: f[3][3 * k + 2] / 1000,
        status: STATUS[f[4][k]],
        belief: b === null ? null : {
          x: b[0] / 1000, y: b[1] / 1000, theta: b[2] / 1000,
          ball: b[3] === null ? null : { x: b[3] / 1000, y: b[4] / 1000 }, localiser: SURE[b[5]],
        },
      };
    });
    const g = f[6];
    const game = g === null ? null : {
      state: d.states[g[0]], half: g[1], secs_remaining: g[2], score: { A: g[3], B: g[4] },
      attack: { A: g[5], B: -g[5] },
    };
    return { t: f[0], ball: { x: f[1] / 1000, y: f[2] / 1000 }, robots, game };
  }

  function place(element, x, y, theta) {
    const turn = theta === undefined ? "" : ` rotate(${(-theta * 180 / Math.PI).toFixed(2)})`;
    element.setAttribute("transform", `translate(${x.toFixed(3)} ${(-y).toFixed(3)})${turn}`);
  }

  function render(i) {
    const s = decode(i);
    ballMark.setAttribute("cx", s.ball.x.toFixed(3));
    ballMark.setAttribute("cy", (-s.ball.y).toFixed(3));
    for (const name of names) {
      const r = s.robots[name];
      const p = parts[name];
      place(p.body, r.x, r.y, r.theta);
      place(p.label, r.x, r.y);
      const down = r.status === "fallen" || r.status === "getting_up" || r.status === "limp";
      p.disc.setAttribute("fill-opacity", down || r.status === "penalised" ? 0.45 : 1);
      p.disc.setAttribute("stroke-dasharray", r.status === "penalised" ? "0.04 0.025" : "none");
      const chosen = player && player.selected() === name;
      p.disc.setAttribute("stroke", chosen ? "#ffeb3b" : "black");
      p.disc.setAttribute("stroke-width", chosen ? 0.035 : 0.015);
      p.mark.textContent = { up: "", fallen: "fallen", getting_up: "getting up", penalised: "penalised", limp: "limp" }[r.status];
      const b = r.belief;
      p.belief.setAttribute("display", showBeliefs && b ? "inline" : "none");
      if (b) {
        place(p.ghost, b.x, b.y, b.theta);
        p.ghost.setAttribute("opacity", { localised: 1, uncertain: 0.6, lost: 0.3 }[b.localiser]);
        for (const [k, v] of Object.entries({ x1: r.x, y1: -r.y, x2: b.x, y2: -b.y })) p.link.setAttribute(k, v.toFixed(3));
        p.seen.setAttribute("display", b.ball ? "inline" : "none");
        p.sight.setAttribute("display", b.ball ? "inline" : "none");
        if (b.ball) {
          p.seen.setAttribute("cx", b.ball.x.toFixed(3));
          p.seen.setAttribute("cy", (-b.ball.y).toFixed(3));
          for (const [k, v] of Object.entries({ x1: b.x, y1: -b.y, x2: b.ball.x, y2: -b.ball.y })) p.sight.setAttribute(k, v.toFixed(3));
        }
      }
    }
  }

  function readBack() {
    const drawn = { ball: { x: Number(ballMark.getAttribute("cx")), y: -Number(ballMark.getAttribute("cy")) }, robots: {} };
    for (const name of names) {
      const m = /translate\(([-\d.]+) ([-\d.]+)\) rotate\(([-\d.]+)\)/.exec(parts[name].body.getAttribute("transform") || "");
      drawn.robots[name] = m ? {
        x: Number(m[1]), y: -Number(m[2]), theta: -Number(m[3]) * Math.PI / 180,
        mark: parts[name].mark.textContent,
        belief: parts[name].belief.getAttribute("display") !== "none",
      } : null;
    }
    return drawn;
  }

  function clock(secs) {
    const s = Math.max(0, Math.round(secs));
    return `${Math.floor(s / 60)}:${String(s % 60).padStart(2, "0")}`;
  }

  function status(i) {
    const s = decode(i);
    const t = `t = ${s.t.toFixed(2)} s`;
    if (!s.game) return t;
    const g = s.game;
    const arrow = (team) => (g.attack[team] > 0 ? "→" : "←");
    return `${g.state}  half ${g.half}  ${clock(g.secs_remaining)}   A ${arrow("A")} ${g.score.A} : ${g.score.B} ${arrow("B")} B   ${t}`;
  }

  function tree(i, key) {
    const entries = trees.robots[key];
    if (!entries || !entries.length || entries[0][0] > i) return null;
    let lo = 0, hi = entries.length - 1;
    while (lo < hi) {
      const mid = (lo + hi + 1) >> 1;
      if (entries[mid][0] <= i) lo = mid;
      else hi = mid - 1;
    }
    return Player.tree(trees.table, entries[lo][1]);
  }

  function log(i) {
    const t = frames[i][0];
    let end = 0;
    while (end < events.length && events[end][0] <= t) end += 1;
    return events.slice(Math.max(0, end - 6), end).map((e) => `${e[0].toFixed(2)} s  ${e[1]}`).reverse();
  }

  const teams = d.teams || {};
  player = Player.create({
    title: `${teams.A || "A"} (A, blue) v ${teams.B || "B"} (B, red)`,
    frames: frames.length,
    live: d.live,
    time: (i) => frames[i][0],
    setup,
    render,
    state: (i) => {
      if (i < 0 || i >= frames.length) return null;
      const s = decode(i);
      if (i === player.tick()) s.drawn = readBack();
      return s;
    },
    status,
    tree,
    graph: (key) => trees.graphs[key] || null,
    keys: names,
    log,
  });
  player.addToggle("th-beliefs", "beliefs (localiser pose, ball estimate)", showBeliefs, (on) => {
    showBeliefs = on;
  });

  window.taskhierLive = (message) => {
    const soccer = window.taskhierSoccer;
    if (message.kind === "frame") soccer.push(message.frame);
    else if (message.kind === "event") soccer.event(message.event);
    else if (message.kind === "tree") soccer.tree(message.robot, message.table);
  };

  window.taskhierSoccer = {
    push(f) {
      frames.push(f);
      player.grow(frames.length);
    },
    event(e) {
      events.push(e);
    },
    tree(name, table) {
      // a live tree: {nodes, trees: [ids]} with its own nodes, shown from the last frame on
      if (!frames.length) return;
      const base = trees.table.nodes.length;
      trees.table.nodes.push(...table.nodes);
      trees.table.trees.push(table.trees[0].map((id) => id + base));
      const entries = trees.robots[name] || (trees.robots[name] = []);
      entries.push([frames.length - 1, trees.table.trees.length - 1]);
    },
    graphs(graphs) {
      Object.assign(trees.graphs, graphs);
    },
  };
})();
