// The replay viewer in a real browser: headless Chromium (Debian's /usr/bin/chromium) driven by
// playwright-core. Loads a page written by `mrpp view`, moves the time slider, reads the robots'
// positions from the page and checks them against positions computed here, independently, from
// the trace. Also: no network request, no script error, smooth playback, and a screenshot.
//
// Inputs (environment, or argv when run as `node replay.test.mjs HTML TRACE`):
//   MRPP_REPLAY_HTML  the page         MRPP_TRACE       the trace it was made from
//   MRPP_SCREENSHOT   where to save the screenshot (default build/replay.png)
//   MRPP_CHROMIUM     the browser (default /usr/bin/chromium)
// Run by tests/viewer/browser/run.sh, which ctest calls as the test viewer_browser.

import assert from 'node:assert/strict';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { after, before, test } from 'node:test';
import { pathToFileURL } from 'node:url';

import { chromium } from 'playwright-core';

const htmlPath = path.resolve(process.env.MRPP_REPLAY_HTML || process.argv[2] || '');
const tracePath = path.resolve(process.env.MRPP_TRACE || process.argv[3] || '');
const screenshotPath = path.resolve(process.env.MRPP_SCREENSHOT || 'build/replay.png');
const executablePath = process.env.MRPP_CHROMIUM || '/usr/bin/chromium';
// This machine has no network: keep Chromium from trying to reach anything.
const CHROMIUM_ARGS = ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
                       '--disable-background-networking', '--disable-component-update', '--disable-sync'];
const TOLERANCE = 1e-6;  // metres

// ------------------------------------------------------------------ the trace, read independently
const lines = fs.readFileSync(tracePath, 'utf8').split('\n').filter((l) => l.trim() !== '');
const records = lines.map((l) => JSON.parse(l));
const header = records[0];
const pose = new Map(header.map.nodes.map((n) => [n.name, { x: n.x, y: n.y }]));
const duration = Math.max(header.duration || 0, ...records.filter((e) => typeof e.t === 'number').map((e) => e.t));

/// Where each robot is at time t, by walking the trace from the start: at rest, the pose of its
/// node; on an edge, linearly interpolated between its depart and the arrive that follows.
function expectedPositions(t) {
  const out = {};
  for (const r of header.robots) out[r.name] = { node: r.start, x: pose.get(r.start).x, y: pose.get(r.start).y };
  const departs = new Map();  // robot -> index of its open depart
  records.forEach((e, i) => {
    if (typeof e.t !== 'number' || e.t > t) return;
    if (e.type === 'depart') departs.set(e.robot, i);
    if (e.type === 'arrive') {
      departs.delete(e.robot);
      out[e.robot] = { node: e.node, x: pose.get(e.node).x, y: pose.get(e.node).y };
    }
  });
  for (const [robot, i] of departs) {
    const d = records[i];
    const a = records.slice(i + 1).find((e) => e.type === 'arrive' && e.robot === robot);
    // A run may end with a robot still on an edge: then it moves at its nominal speed.
    const edge = header.map.edges.find((x) => x.from === d.from && x.to === d.to);
    const speed = Math.min(header.robots.find((r) => r.name === robot).speed, edge.max_speed);
    const arriveT = a ? a.t : d.t + edge.length / speed;
    const f = arriveT > d.t ? Math.min(1, (t - d.t) / (arriveT - d.t)) : 1;
    const p = pose.get(d.from);
    const q = pose.get(d.to);
    out[robot] = { from: d.from, to: d.to, x: p.x + (q.x - p.x) * f, y: p.y + (q.y - p.y) * f };
  }
  return out;
}

/// Times worth checking: the ends, random ones, and exactly at / just after / halfway through
/// some departs and arrives.
function sampleTimes() {
  let seed = 12345;
  const rand = () => ((seed = (seed * 1103515245 + 12345) % 2147483648) / 2147483648);
  const times = [0, duration, duration / 2];
  for (let i = 0; i < 12; ++i) times.push(Math.round(rand() * duration * 1000) / 1000);
  const motion = records.filter((e) => e.type === 'depart' || e.type === 'arrive');
  for (let i = 0; i < 6 && motion.length; ++i) {
    const e = motion[Math.floor(rand() * motion.length)];
    times.push(e.t);
    if (e.type === 'depart') {
      const a = records.find((x, k) => k > records.indexOf(e) && x.type === 'arrive' && x.robot === e.robot);
      if (a) times.push((e.t + a.t) / 2, e.t + 0.001);
    }
  }
  return times.map((t) => Math.min(duration, Math.max(0, t)));
}

// ------------------------------------------------------------------ the browser
let context;
let page;
let userDataDir;
const requests = [];
const errors = [];
let openWallMs = 0;

before(async () => {
  assert.ok(fs.existsSync(htmlPath), `no replay page at ${htmlPath} (set MRPP_REPLAY_HTML)`);
  userDataDir = fs.mkdtempSync(path.join(os.tmpdir(), 'mrpp-chromium-'));
  context = await chromium.launchPersistentContext(userDataDir, {
    executablePath, headless: true, args: CHROMIUM_ARGS,
    viewport: { width: 1600, height: 900 }, deviceScaleFactor: 1,
  });
  page = context.pages()[0] || (await context.newPage());
  context.on('request', (r) => requests.push(r.url()));
  page.on('pageerror', (e) => errors.push(e.message));
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  const start = Date.now();
  await page.goto(pathToFileURL(htmlPath).href);
  await page.waitForFunction(() => window.mrppViewer && window.mrppViewer.ready, null, { timeout: 60000 });
  openWallMs = Date.now() - start;
});

after(async () => {
  await context?.close();
  if (userDataDir) fs.rmSync(userDataDir, { recursive: true, force: true });
});

test('the page opens, and says how big it is and how long that took', async () => {
  const info = await page.evaluate(() => ({
    timing: window.mrppViewer.timing, stats: window.mrppViewer.stats, duration: window.mrppViewer.duration,
  }));
  assert.equal(info.stats.nodes, header.map.nodes.length);
  assert.equal(info.stats.robots, header.robots.length);
  assert.equal(info.stats.events, records.length - 1 - (records.at(-1).type === 'summary' ? 1 : 0));
  assert.ok(Math.abs(info.duration - duration) < 1e-9);
  const mb = (n) => (n / 1e6).toFixed(2);
  console.log(`replay page: ${mb(fs.statSync(htmlPath).size)} MB (trace ${mb(fs.statSync(tracePath).size)} MB), ` +
              `${info.stats.nodes} nodes, ${info.stats.robots} robots, ${info.stats.events} events ` +
              `(${info.stats.motionEvents} depart/arrive, ${info.stats.planEvents} plan), ${duration} s simulated`);
  console.log(`open: first frame ${info.timing.firstFrameMs.toFixed(0)} ms after navigation start ` +
              `(script starts at ${info.timing.scriptStartMs.toFixed(0)} ms, JSON parse ${info.timing.parseMs.toFixed(0)} ms, ` +
              `index ${info.timing.indexMs.toFixed(0)} ms); ready ${openWallMs} ms after goto; ` +
              `load average ${os.loadavg()[0].toFixed(1)} on ${os.cpus().length} cores`);
});

test('the time slider moves the robots to where the trace puts them', async () => {
  const slider = page.locator('input[type=range]#time');
  assert.equal(await slider.count(), 1);
  assert.ok(Math.abs(Number(await slider.getAttribute('max')) - duration) < 1e-9);
  let checked = 0;
  for (const t of sampleTimes()) {
    await page.evaluate((value) => {
      const el = document.getElementById('time');
      el.value = String(value);
      el.dispatchEvent(new Event('input', { bubbles: true }));
    }, t);
    const { now, positions } = await page.evaluate(() => ({
      now: window.mrppViewer.time(), positions: window.mrppViewer.robotPositions(),
    }));
    assert.ok(Math.abs(now - t) < 1e-9, `slider set to ${t}, page at ${now}`);
    const want = expectedPositions(now);
    assert.deepEqual(Object.keys(positions).sort(), Object.keys(want).sort());
    for (const [name, w] of Object.entries(want)) {
      const got = positions[name];
      const where = `${name} at t=${now}: page ${JSON.stringify(got)}, trace ${JSON.stringify(w)}`;
      assert.ok(Math.hypot(got.x - w.x, got.y - w.y) <= TOLERANCE, where);
      if (w.node) assert.equal(got.node, w.node, where);
      else assert.deepEqual([got.from, got.to], [w.from, w.to], where);
      ++checked;
    }
  }
  console.log(`checked ${checked} robot positions at ${sampleTimes().length} slider times`);
});

test('panning and zooming leave the positions in map metres alone', async () => {
  await page.evaluate(() => window.mrppViewer.seek(window.mrppViewer.duration / 3));
  const before = await page.evaluate(() => window.mrppViewer.robotPositions());
  await page.mouse.move(500, 400);
  await page.mouse.wheel(0, -400);
  await page.mouse.down();
  await page.mouse.move(650, 450, { steps: 4 });
  await page.mouse.up();
  const afterMove = await page.evaluate(() => window.mrppViewer.robotPositions());
  assert.deepEqual(afterMove, before);
  await page.keyboard.press('f');  // fit again for what follows
});

test('playback is smooth', async () => {
  await page.evaluate(() => {
    window.mrppViewer.seek(600);
    document.getElementById('speed').value = '60';
    document.getElementById('speed').dispatchEvent(new Event('change'));
    window.mrppViewer.resetPerf();
    window.mrppViewer.play();
  });
  const wallStart = Date.now();
  await page.waitForTimeout(3000);
  const res = await page.evaluate(() => {
    window.mrppViewer.pause();
    return { perf: window.mrppViewer.perf(), now: window.mrppViewer.time() };
  });
  const wall = (Date.now() - wallStart) / 1000;
  const fps = res.perf.frames / wall;
  console.log(`playback at 60x: ${fps.toFixed(0)} frames/s, drawing ${res.perf.avgMs.toFixed(1)} ms per frame ` +
              `on average, ${res.perf.maxMs.toFixed(1)} ms at most; simulated ${(res.now - 600).toFixed(0)} s`);
  assert.ok(res.now > 600 + 30, 'time advanced while playing');
  assert.ok(fps >= 10, `only ${fps.toFixed(1)} frames/s`);
  assert.ok(res.perf.avgMs < 40, `drawing takes ${res.perf.avgMs.toFixed(1)} ms per frame`);
});

test('screenshot', async () => {
  // A moment with something to see: a robot stalled, or one waiting a while, else half way.
  const nextDepart = (robot, t) =>
    records.find((e) => e.type === 'depart' && e.robot === robot && e.t > t)?.t ?? Infinity;
  const stall = records.find((e) => e.type === 'deadlock' && e.kind === 'stall' && e.t > duration * 0.2 &&
                                    e.robots.every((r) => nextDepart(r, e.t) > e.t + 3));
  const defer = records.find((e) => e.type === 'defer' && e.t > duration * 0.2 && nextDepart(e.robot, e.t) > e.t + 6);
  const t = stall ? stall.t + 2 : defer ? defer.t + 4 : duration / 2;
  await page.evaluate((value) => window.mrppViewer.seek(value), Math.min(duration, t));
  fs.mkdirSync(path.dirname(screenshotPath), { recursive: true });
  await page.screenshot({ path: screenshotPath });
  assert.ok(fs.statSync(screenshotPath).size > 10000);
  console.log(`screenshot at t=${t.toFixed(1)} s: ${screenshotPath}`);
});

test('no network request and no script error', () => {
  const foreign = requests.filter((u) => !/^(file|data|blob|about):/.test(u));
  assert.deepEqual(foreign, [], 'the page asked the network for something');
  assert.ok(requests.some((u) => u.startsWith('file:')), 'the page itself was requested');
  assert.deepEqual(errors, []);
});
