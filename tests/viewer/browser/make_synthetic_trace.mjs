#!/usr/bin/env node
// Writes a synthetic but plausible `mrpp-trace/1` trace (see docs/trace-format.md) for the replay
// viewer's browser test, for as long as `mrpp simulate` does not exist. It knows nothing of the
// library's planners: robots follow shortest paths, never enter a node another robot holds, defer
// when blocked, and back out of rows when a wait-for cycle forms. The trace obeys the holding and
// motion rules of the contract, so the viewer sees what a real run would give it.
//
// usage: node make_synthetic_trace.mjs --map FILE.tmap2 --out trace.jsonl
//                                      [--robots 10] [--duration 3600] [--seed 1]

import fs from 'node:fs';

function parseArgs(argv) {
  const opts = { robots: 10, duration: 3600, seed: 1, map: null, out: null };
  for (let i = 2; i < argv.length; i += 2) {
    const key = argv[i].replace(/^--/, '');
    if (!(key in opts) || i + 1 >= argv.length) throw new Error(`bad argument ${argv[i]}`);
    opts[key] = ['robots', 'duration', 'seed'].includes(key) ? Number(argv[i + 1]) : argv[i + 1];
  }
  if (!opts.map || !opts.out) throw new Error('--map and --out are required');
  return opts;
}

/// A crude reader for LCAS tmap2 files: node names, positions, edges and their actions. Good
/// enough for the maps in data/maps (no anchors on the node/edge lines it reads).
function readTmap2(file) {
  const lines = fs.readFileSync(file, 'utf8').split('\n');
  const nodes = [];
  let cur = null;
  let edge = null;
  let inPosition = false;
  let mapName = '';
  for (const line of lines) {
    let m;
    if ((m = /^name: (.*)$/.exec(line))) mapName = m[1].trim();
    if (line.startsWith('- meta:')) {
      cur = { name: null, x: 0, y: 0, edges: [] };
      nodes.push(cur);
      edge = null;
      inPosition = false;
      continue;
    }
    if (!cur) continue;
    if ((m = /^    - action: (\S+)/.exec(line))) {
      edge = { action: m[1], to: null, topVel: null };
      cur.edges.push(edge);
    } else if (edge && (m = /^      node: (\S+)/.exec(line))) {
      edge.to = m[1];
    } else if (edge && (m = /top_vel:\s*([0-9.eE+-]+)/.exec(line))) {
      edge.topVel = Number(m[1]);
    } else if ((m = /^    name: (\S+)/.exec(line))) {
      cur.name = m[1];
      edge = null;
    } else if (/^      position:/.test(line)) {
      inPosition = true;
    } else if (inPosition && (m = /^        ([xyz]): (\S+)/.exec(line))) {
      if (m[1] === 'x') cur.x = Number(m[2]);
      if (m[1] === 'y') cur.y = Number(m[2]);
      if (m[1] === 'z') inPosition = false;
    }
  }
  const index = new Map(nodes.map((n, i) => [n.name, i]));
  const edges = [];
  const seen = new Set();
  for (const [i, n] of nodes.entries()) {
    for (const e of n.edges) {
      const j = index.get(e.to);
      if (j === undefined || j === i || seen.has(`${i}>${j}`)) continue;
      seen.add(`${i}>${j}`);
      const length = Math.hypot(nodes[j].x - n.x, nodes[j].y - n.y);
      if (!(length > 0)) continue;
      // Rows are slow, headlands fast: the convention the viewer colours by.
      const maxSpeed = e.topVel ?? (e.action === 'row_traversal' ? 0.5 : 1.0);
      edges.push({ from: i, to: j, length, maxSpeed });
    }
  }
  return { name: mapName, nodes, edges };
}

/// Mulberry32: small, seedable, good enough for a test fixture.
function rng(seed) {
  let a = seed >>> 0;
  return () => {
    a = (a + 0x6d2b79f5) >>> 0;
    let t = a;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
}

/// The largest strongly connected component (Tarjan, iterative), as a Set of node indices.
function largestScc(n, out) {
  const index = new Array(n).fill(-1);
  const low = new Array(n).fill(0);
  const onStack = new Array(n).fill(false);
  const stack = [];
  let counter = 0;
  let best = [];
  for (let s = 0; s < n; ++s) {
    if (index[s] >= 0) continue;
    const work = [[s, 0]];
    index[s] = low[s] = counter++;
    stack.push(s);
    onStack[s] = true;
    while (work.length) {
      const top = work[work.length - 1];
      const [v, k] = top;
      if (k < out[v].length) {
        top[1]++;
        const w = out[v][k].to;
        if (index[w] < 0) {
          index[w] = low[w] = counter++;
          stack.push(w);
          onStack[w] = true;
          work.push([w, 0]);
        } else if (onStack[w]) {
          low[v] = Math.min(low[v], index[w]);
        }
      } else {
        work.pop();
        if (work.length) {
          const u = work[work.length - 1][0];
          low[u] = Math.min(low[u], low[v]);
        }
        if (low[v] === index[v]) {
          const comp = [];
          let w;
          do {
            w = stack.pop();
            onStack[w] = false;
            comp.push(w);
          } while (w !== v);
          if (comp.length > best.length) best = comp;
        }
      }
    }
  }
  return new Set(best);
}

function main() {
  const opts = parseArgs(process.argv);
  const raw = readTmap2(opts.map);
  const rand = rng(opts.seed);
  const n = raw.nodes.length;
  const out0 = Array.from({ length: n }, () => []);
  for (const e of raw.edges) out0[e.from].push(e);
  const keep = largestScc(n, out0);
  const nodes = raw.nodes.filter((_, i) => keep.has(i));
  const remap = new Map([...keep].sort((a, b) => a - b).map((old, i) => [old, i]));
  const edges = raw.edges
    .filter((e) => keep.has(e.from) && keep.has(e.to))
    .map((e) => ({ ...e, from: remap.get(e.from), to: remap.get(e.to) }));
  const N = nodes.length;
  const out = Array.from({ length: N }, () => []);
  const nbrs = Array.from({ length: N }, () => new Set());
  for (const e of edges) {
    out[e.from].push(e);
    nbrs[e.from].add(e.to);
    nbrs[e.to].add(e.from);
  }
  const degree = nbrs.map((s) => s.size);
  // Corridors: connected stretches of nodes of undirected degree <= 2 (rows, dead ends). One
  // robot at a time may be inside a corridor, so robots never meet head-on in a row.
  const corridorOf = new Int32Array(N).fill(-1);
  let corridorCount = 0;
  for (let v = 0; v < N; ++v) {
    if (degree[v] > 2 || corridorOf[v] >= 0) continue;
    const stack = [v];
    corridorOf[v] = corridorCount;
    while (stack.length) {
      const u = stack.pop();
      for (const w of nbrs[u]) {
        if (degree[w] <= 2 && corridorOf[w] < 0) {
          corridorOf[w] = corridorCount;
          stack.push(w);
        }
      }
    }
    ++corridorCount;
  }
  const owner = new Map();  // corridor -> robot inside it (or entering it)
  const robotSpeed = 0.8;
  const travelMs = (e) => Math.ceil((e.length / Math.min(robotSpeed, e.maxSpeed)) * 1000);

  /// Dijkstra by travel time; `blocked(v)` gives an extra cost (Infinity forbids the node).
  function shortest(src, dst, blocked = () => 0) {
    const dist = new Float64Array(N).fill(Infinity);
    const prev = new Int32Array(N).fill(-1);
    const done = new Uint8Array(N);
    dist[src] = 0;
    const heap = [[0, src]];
    const push = (item) => {
      heap.push(item);
      let i = heap.length - 1;
      while (i > 0) {
        const p = (i - 1) >> 1;
        if (heap[p][0] <= heap[i][0]) break;
        [heap[p], heap[i]] = [heap[i], heap[p]];
        i = p;
      }
    };
    const pop = () => {
      const top = heap[0];
      const last = heap.pop();
      if (heap.length) {
        heap[0] = last;
        let i = 0;
        for (;;) {
          const l = 2 * i + 1;
          const r = l + 1;
          let m = i;
          if (l < heap.length && heap[l][0] < heap[m][0]) m = l;
          if (r < heap.length && heap[r][0] < heap[m][0]) m = r;
          if (m === i) break;
          [heap[m], heap[i]] = [heap[i], heap[m]];
          i = m;
        }
      }
      return top;
    };
    while (heap.length) {
      const [d, v] = pop();
      if (done[v]) continue;
      done[v] = 1;
      if (v === dst) break;
      for (const e of out[v]) {
        const extra = e.to === dst ? 0 : blocked(e.to);
        if (extra === Infinity) continue;
        const nd = d + travelMs(e) + extra;
        if (nd < dist[e.to]) {
          dist[e.to] = nd;
          prev[e.to] = v;
          push([nd, e.to]);
        }
      }
    }
    if (dist[dst] === Infinity) return null;
    const path = [dst];
    while (path[path.length - 1] !== src) path.push(prev[path[path.length - 1]]);
    return path.reverse();
  }
  const edgeOf = (a, b) => out[a].find((e) => e.to === b);
  const pathLength = (p) => p.slice(1).reduce((s, v, i) => s + edgeOf(p[i], v).length, 0);

  const events = [];
  const r3 = (ms) => ms / 1000;
  const emit = (ev) => events.push(ev);
  const held = new Map();  // node -> robot index
  const robots = [];
  const names = [];
  const starts = [];
  for (let r = 0; r < opts.robots; ++r) {
    let s;
    do s = Math.floor(rand() * N);
    while (held.has(s) || (corridorOf[s] >= 0 && owner.has(corridorOf[s])));
    held.set(s, r);
    if (corridorOf[s] >= 0) owner.set(corridorOf[s], r);
    names.push(`r${r}`);
    starts.push(s);
    robots.push({
      at: s, moving: null, goal: null, path: [], executed: 0, optimal: 0,
      waitSince: null, deferredTo: null, stallReported: false, taskAt: 0,
    });
  }
  const goals = new Set();
  const rowNodes = [...Array(N).keys()].filter((v) => degree[v] <= 2);
  const otherNodes = [...Array(N).keys()].filter((v) => degree[v] > 2);

  function assign(r, T, goal = null) {
    const rb = robots[r];
    if (goal === null) {
      do {
        const pool = rand() < 0.85 ? rowNodes : otherNodes;
        goal = pool[Math.floor(rand() * pool.length)];
      } while (goal === rb.at || goals.has(goal) || held.has(goal) ||
               (corridorOf[goal] >= 0 && corridorOf[goal] !== corridorOf[rb.at] &&
                (owner.has(corridorOf[goal]) ||
                 [...goals].some((g) => corridorOf[g] === corridorOf[goal]))));
    }
    if (rb.goal !== null) goals.delete(rb.goal);
    const path = shortest(rb.at, goal);
    rb.goal = goal;
    goals.add(goal);
    rb.path = path.slice(1);
    rb.optimal = pathLength(path);
    rb.executed = 0;
    rb.taskAt = T;
    emit({ type: 'task', t: r3(T), robot: names[r], goal: nodes[goal].name,
           start: nodes[rb.at].name, optimal: +rb.optimal.toFixed(3) });
  }

  const durMs = opts.duration * 1000;
  const dt = 100;
  for (let r = 0; r < robots.length; ++r) assign(r, 0);
  let nextPlan = 0;
  const deadlockEpisodes = new Set();
  for (let T = 0; T <= durMs; T += dt) {
    // Arrivals in (T - dt, T], in time order.
    const arriving = robots
      .map((rb, r) => [rb, r])
      .filter(([rb]) => rb.moving && rb.moving.arrive <= T)
      .sort((a, b) => a[0].moving.arrive - b[0].moving.arrive || a[1] - b[1]);
    for (const [rb, r] of arriving) {
      const { from, to, arrive, length } = rb.moving;
      emit({ type: 'arrive', t: r3(arrive), robot: names[r], node: nodes[to].name });
      held.delete(from);
      const left = corridorOf[from];
      if (left >= 0 && corridorOf[to] !== left && owner.get(left) === r) owner.delete(left);
      rb.at = to;
      rb.moving = null;
      rb.executed += length;
      if (rb.path.length && rb.path[0] === to) rb.path.shift();
      if (to === rb.goal && rb.path.length === 0) {
        emit({ type: 'complete', t: r3(arrive), robot: names[r], goal: nodes[to].name,
               executed: +rb.executed.toFixed(3), optimal: +rb.optimal.toFixed(3) });
        goals.delete(rb.goal);
        rb.goal = null;
      }
    }
    // New tasks: a short dwell (picking, unloading) after each completion.
    for (const [r, rb] of robots.entries()) {
      if (!rb.moving && rb.goal === null && (rb.dwellUntil ??= T + 2000 + Math.floor(rand() * 8000)) <= T) {
        rb.dwellUntil = undefined;
        assign(r, T);
      }
    }
    // Departures, in robot order; a robot defers when the next node is held.
    for (const [r, rb] of robots.entries()) {
      if (rb.moving || rb.goal === null || rb.path.length === 0) continue;
      const next = rb.path[0];
      const c = corridorOf[next];
      const lockedOut = c >= 0 && corridorOf[rb.at] !== c && owner.has(c) && owner.get(c) !== r;
      rb.blockedBy = held.has(next) ? held.get(next) : lockedOut ? owner.get(c) : -1;
      if (rb.blockedBy >= 0) {
        if (rb.waitSince === null) rb.waitSince = T;
        if (rb.deferredTo !== next) {
          rb.deferredTo = next;
          emit({ type: 'defer', t: r3(T), robot: names[r], to: nodes[next].name });
        }
        // After a few seconds, look for a way round the robots in the way.
        if (T - rb.waitSince >= 4000 && (T - rb.waitSince) % 2000 === 0) {
          const alt = shortest(rb.at, rb.goal, (v) => (held.has(v) ? Infinity : 0));
          if (alt && alt.length > 1 && !held.has(alt[1])) rb.path = alt.slice(1);
        }
        continue;
      }
      const e = edgeOf(rb.at, next);
      const delay = rand() < 0.05 ? Math.floor(rand() * 1500) : 0;
      rb.moving = { from: rb.at, to: next, arrive: T + travelMs(e) + delay, length: e.length };
      held.set(next, r);
      if (c >= 0) owner.set(c, r);
      rb.waitSince = null;
      rb.deferredTo = null;
      rb.stallReported = false;
      emit({ type: 'depart', t: r3(T), robot: names[r], from: nodes[rb.at].name,
             to: nodes[next].name });
    }
    // Wait-for cycles: report, then back one robot out to a free junction.
    const waitsFor = robots.map((rb) =>
      !rb.moving && rb.waitSince !== null && rb.path.length ? rb.blockedBy : -1);
    for (let r = 0; r < robots.length; ++r) {
      const seen = [];
      let v = r;
      while (v >= 0 && !seen.includes(v)) {
        seen.push(v);
        v = waitsFor[v];
      }
      if (v < 0 || v !== r) continue;
      const cycle = seen;
      const key = [...cycle].sort().join(',');
      if (!deadlockEpisodes.has(key)) {
        deadlockEpisodes.add(key);
        emit({ type: 'deadlock', t: r3(T), robots: cycle.map((i) => names[i]), kind: 'cycle' });
      }
      // The robot that waited least and can back out goes to the nearest free junction.
      const order = [...cycle].sort((a, b) => robots[b].waitSince - robots[a].waitSince);
      for (const victim of order) {
        const rb = robots[victim];
        const queue = [rb.at];
        const from = new Map([[rb.at, -1]]);
        let target = null;
        while (queue.length) {
          const v2 = queue.shift();
          if (v2 !== rb.at && degree[v2] > 2 && !goals.has(v2)) {
            target = v2;
            break;
          }
          for (const e of out[v2]) {
            if (!from.has(e.to) && !held.has(e.to)) {
              from.set(e.to, v2);
              queue.push(e.to);
            }
          }
        }
        if (target === null) continue;
        assign(victim, T, target);
        const back = [target];
        while (from.get(back[back.length - 1]) !== rb.at) back.push(from.get(back[back.length - 1]));
        rb.path = back.reverse();
        rb.waitSince = T;
        deadlockEpisodes.delete(key);
        break;
      }
      break;
    }
    for (const [r, rb] of robots.entries()) {
      if (rb.waitSince !== null && !rb.stallReported && T - rb.waitSince >= 30000) {
        rb.stallReported = true;
        emit({ type: 'deadlock', t: r3(T), robots: [names[r]], kind: 'stall' });
      }
    }
    // One planning instance a second: each robot's fragment (the free stretch of its path it may
    // drive now) and the critical points (junctions on more than one robot's way).
    if (T >= nextPlan) {
      nextPlan += 1000;
      const fragments = {};
      const use = new Map();
      for (const [r, rb] of robots.entries()) {
        const frag = [rb.moving ? rb.moving.to : rb.at];
        for (const v of rb.path) {
          if (frag.includes(v)) continue;
          if (held.has(v) && held.get(v) !== r) break;
          frag.push(v);
          if (frag.length >= 6) break;
        }
        fragments[names[r]] = frag.map((v) => nodes[v].name);
        for (const v of rb.path.slice(0, 12)) {
          if (degree[v] > 2) use.set(v, (use.get(v) ?? new Set()).add(r));
        }
      }
      const critical = [...use].filter(([, s]) => s.size > 1).map(([v]) => nodes[v].name);
      emit({ type: 'plan', t: r3(T), fragments, critical });
    }
  }

  const completes = events.filter((e) => e.type === 'complete' && e.t <= opts.duration);
  const sumEx = completes.reduce((s, e) => s + e.executed, 0);
  const sumOpt = completes.reduce((s, e) => s + e.optimal, 0);
  const poeTask = completes.length
    ? completes.reduce((s, e) => s + (e.optimal > 0 ? e.executed / e.optimal : 1), 0) / completes.length
    : 0;
  const header = {
    type: 'header', format: 'mrpp-trace/1', planner: 'synthetic', seed: opts.seed,
    duration: opts.duration,
    map: {
      name: raw.name,
      nodes: nodes.map((v) => ({ name: v.name, x: v.x, y: v.y })),
      edges: edges.map((e) => ({ from: nodes[e.from].name, to: nodes[e.to].name,
                                 length: +e.length.toFixed(4), max_speed: e.maxSpeed })),
    },
    robots: names.map((name, r) => ({ name, speed: robotSpeed, start: nodes[starts[r]].name })),
  };
  const summary = {
    type: 'summary', throughput: completes.length, poe_task: +poeTask.toFixed(4),
    poe_avg: sumOpt > 0 ? +(sumEx / sumOpt).toFixed(4) : 0,
    collisions: { node: 0, edge: 0, crossing: 0 },
    plan_calls: events.filter((e) => e.type === 'plan').length,
  };
  const text = [header, ...events, summary].map((o) => JSON.stringify(o)).join('\n') + '\n';
  fs.writeFileSync(opts.out, text);
}

main();
