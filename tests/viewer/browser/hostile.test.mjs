// Hostile traces in a real browser: no data from a trace may ever run as script or become markup.
//
// Three pages, each opened in headless Chromium, played, sought through and clicked on:
//  1. "names": a run of `mrpp simulate` on a map whose node names and map name, and a fleet whose
//     robot names, types and attributes, are script and markup payloads;
//  2. "strings": a hand-written trace with a payload in every string field of every event type
//     (header, map, robots, task, depart, arrive, complete, plan with fragments, critical,
//     deadlocks, deferrals, grants and queues, defer, collision, deadlock, an unknown type, the summary), which
//     `mrpp view` accepts since every field has the right type;
//  3. "everything": the same trace with a payload in every number field too, which `mrpp view`
//     refuses (a number field holding a string): it is put into the page of (2) directly, to
//     check that the page itself does not rely on the checker.
// For each: no dialog opens, no payload script runs (window.__pwned stays unset), no element or
// attribute beyond the page's own appears (no img/svg/iframe, no on* attribute, two scripts), and
// the payloads do show up, as text.
//
// Inputs (environment): MRPP_BINARY (the mrpp program), MRPP_CHROMIUM (the browser).
// Run by tests/viewer/browser/run.sh, which ctest calls as the test viewer_browser.

import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { after, before, test } from 'node:test';
import { pathToFileURL } from 'node:url';

import { chromium } from 'playwright-core';

const mrpp = process.env.MRPP_BINARY;
const executablePath = process.env.MRPP_CHROMIUM || '/usr/bin/chromium';
const CHROMIUM_ARGS = ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
                       '--disable-background-networking', '--disable-component-update', '--disable-sync'];

// Each payload sets window.__pwned and opens a dialog if it ever runs.
const PAYLOADS = [
  '<img src=x onerror="window.__pwned=1;alert(1)">',
  '"><script>window.__pwned=2;alert(2)</script>',
  "'><svg onload=\"window.__pwned=3;alert(3)\">",
  '</script><script>window.__pwned=4;alert(4)</script>',
  '<iframe src="javascript:window.top.__pwned=5;alert(5)"></iframe>',
  '${window.__pwned=6,alert(6)}',
  '" onmouseover="window.__pwned=7;alert(7)" x="',
  '<a href="javascript:alert(8)" onclick="window.__pwned=8">x</a>',
  '<!-- <style>*{display:none}</style>',
  '\u2028\u2029<details open ontoggle="window.__pwned=9;alert(9)">',
];
let next = 0;
let benign = false;  // for the baseline page: the same traces with plain text
/// A payload, made unique by `tag` (names must differ).
const hostile = (tag) => (benign ? `plain#${tag}` : `${PAYLOADS[next++ % PAYLOADS.length]}#${tag}`);

const work = fs.mkdtempSync(path.join(os.tmpdir(), 'mrpp-hostile-'));
const yaml = (s) => `'${s.replace(/'/g, "''")}'`;

/// 1. Hostile names through `mrpp simulate`: a ring of 12 nodes with a spur, three robots.
function namesPage() {
  const names = Array.from({ length: 12 }, (_, i) => hostile(`n${i}`));
  let map = `name: ${yaml(hostile('map'))}\nnodes:\n`;
  names.forEach((n, i) => {
    const a = (i * 2 * Math.PI) / names.length;
    const nbrs = [(i + 1) % names.length, (i + names.length - 1) % names.length];
    map += `- node:\n    name: ${yaml(n)}\n    pose: {position: {x: ${(10 * Math.cos(a)).toFixed(3)}, ` +
           `y: ${(10 * Math.sin(a)).toFixed(3)}}}\n    edges:\n` +
           nbrs.map((k) => `    - {node: ${yaml(names[k])}}\n`).join('');
  });
  fs.writeFileSync(path.join(work, 'names.tmap2'), map);
  const fleet = [0, 1, 2].map((i) => `- {name: ${yaml(hostile(`r${i}`))}, type: ${yaml(hostile('type'))}, ` +
                                     `attributes: [${yaml(hostile('attr'))}]}`).join('\n');
  fs.writeFileSync(path.join(work, 'fleet.yaml'), `${fleet}\n`);
  const trace = path.join(work, 'names.jsonl');
  execFileSync(mrpp, ['simulate', '--map', path.join(work, 'names.tmap2'), '--fleet', path.join(work, 'fleet.yaml'),
                      '--planner', 'fragment-space-time', '--duration', '600', '--seed', '3', '--trace', trace]);
  const page = path.join(work, 'names.html');
  execFileSync(mrpp, ['view', trace, '-o', page]);
  return { page, trace };
}

/// 2. A payload in every string field of every event type.
function stringsTrace() {
  const n = ['a', 'b', 'c', 'd'].map((k) => hostile(k));
  const r = [hostile('r0'), hostile('r1')];
  const header = {
    type: 'header', format: 'mrpp-trace/1', planner: hostile('planner'), seed: 1, duration: 60,
    note: hostile('header-extra'),
    map: {
      name: hostile('map'),
      nodes: n.map((name, i) => ({ name, x: 3 * i, y: i % 2 })),
      edges: [[0, 1], [1, 0], [1, 2], [2, 1], [2, 3], [3, 2]].map(([a, b]) => ({
        from: n[a], to: n[b], length: 3.2, max_speed: 1, restriction: hostile('restriction'),
      })),
    },
    robots: r.map((name, i) => ({ name, speed: 1, width: 0, type: hostile('type'), attributes: [hostile('attr')],
                                  start: n[i * 3] })),
  };
  const events = [
    { type: 'task', t: 0, robot: r[0], goal: n[2], start: n[0], optimal: 6.4 },
    { type: 'depart', t: 0, robot: r[0], from: n[0], to: n[1] },
    { type: 'plan', t: 0.5, fragments: { [r[0]]: [n[0], n[1], n[2]], [r[1]]: [n[3]] }, critical: [n[1]],
      deadlocks: [{ kind: hostile('kind'), robots: [r[1]] }], deferrals: { [r[1]]: n[2] }, note: hostile('plan'),
      grants: [{ corridor: hostile('corridor'), direction: 1, robots: [r[0]] }],
      queues: [{ corridor: hostile('queue'), direction: 0, robots: [r[1]] }] },
    { type: 'defer', t: 1, robot: r[1], to: n[2], why: hostile('defer') },
    { type: 'arrive', t: 4, robot: r[0], node: n[1] },
    { type: 'collision', t: 4, kind: hostile('collision'), robots: [r[0], r[1]] },
    { type: 'deadlock', t: 5, kind: hostile('deadlock'), robots: [r[0], r[1]] },
    { type: hostile('unknown-type'), t: 6, field: hostile('unknown-field') },
    { type: 'depart', t: 6, robot: r[0], from: n[1], to: n[2] },
    { type: 'arrive', t: 10, robot: r[0], node: n[2] },
    { type: 'complete', t: 10, robot: r[0], goal: n[2], executed: 6.4, optimal: 6.4 },
    { type: 'summary', throughput: 1, poe_task: 1, poe_avg: 1, collisions: { node: 1, edge: 0, crossing: 0 },
      plan_calls: 1, note: hostile('summary') },
  ];
  return [header, ...events];
}

/// 3. Every number field of the trace of (2) replaced by a payload as well.
function everythingTrace(records) {
  const numbers = (v) => {
    if (typeof v === 'number') return hostile('number');
    if (Array.isArray(v)) return v.map(numbers);
    if (v && typeof v === 'object') return Object.fromEntries(Object.entries(v).map(([k, x]) => [k, numbers(x)]));
    return v;
  };
  return records.map(numbers);
}

const jsonl = (records) => `${records.map((x) => JSON.stringify(x)).join('\n')}\n`;

function stringsPage(records) {
  const trace = path.join(work, 'strings.jsonl');
  fs.writeFileSync(trace, jsonl(records));
  const page = path.join(work, 'strings.html');
  execFileSync(mrpp, ['view', trace, '-o', page]);
  return { page, trace };
}

function everythingPage(stringsHtml, records) {
  const trace = path.join(work, 'everything.jsonl');
  fs.writeFileSync(trace, jsonl(records));
  // mrpp view refuses it: that is the checker's half of the defence.
  assert.throws(() => execFileSync(mrpp, ['view', trace, '-o', path.join(work, 'refused.html')], { stdio: 'pipe' }),
                (e) => e.status === 2 && /must be a number|missing number/.test(String(e.stderr)));
  // The page's half: embed it as mrpp view would (every '<' as \u003c) and open it anyway.
  const html = fs.readFileSync(stringsHtml, 'utf8');
  const open = '<script id="trace" type="application/x-ndjson">';
  const start = html.indexOf(open) + open.length;
  const end = html.indexOf('</script>', start);
  assert.ok(start > open.length && end > start);
  const page = path.join(work, 'everything.html');
  fs.writeFileSync(page, html.slice(0, start) + jsonl(records).replace(/</g, '\\u003c') + html.slice(end));
  return { page, trace };
}

// ------------------------------------------------------------------ the browser
let context;
let baseline;  // tag and attribute names of a benign page (the tiny strings trace without payloads)

before(async () => {
  assert.ok(mrpp && fs.existsSync(mrpp), 'set MRPP_BINARY to the mrpp program');
  context = await chromium.launchPersistentContext(fs.mkdtempSync(path.join(work, 'profile-')), {
    executablePath, headless: true, args: CHROMIUM_ARGS, viewport: { width: 1280, height: 800 },
  });
});

after(async () => {
  await context?.close();
  fs.rmSync(work, { recursive: true, force: true });
});

/// Opens a page, plays it, seeks through it, clicks what can be clicked, and reports what it saw.
async function exercise(file) {
  const page = await context.newPage();
  const dialogs = [];
  const errors = [];
  page.on('dialog', async (d) => { dialogs.push(d.message()); await d.dismiss(); });
  page.on('pageerror', (e) => errors.push(e.message));
  await page.goto(pathToFileURL(file).href);
  await page.waitForFunction(() => window.mrppViewer && window.mrppViewer.ready, null, { timeout: 30000 });
  const duration = await page.evaluate(() => window.mrppViewer.duration);
  for (const f of [0, 0.1, 0.3, 0.5, 0.8, 1]) {
    await page.evaluate((t) => window.mrppViewer.seek(t), f * (Number(duration) || 0));
  }
  await page.evaluate(() => window.mrppViewer.play());
  await page.waitForTimeout(400);
  await page.evaluate(() => window.mrppViewer.pause());
  for (const key of ['k', 'k', 'l', 'l', 'f', 'r']) await page.keyboard.press(key);
  await page.selectOption('#colour-mode', 'corridor');
  for (const sel of ['#incidents div', '#robots .goal', '#metrics td']) {
    for (const el of await page.$$(sel)) {
      await el.hover().catch(() => {});
      await el.click().catch(() => {});
    }
  }
  await page.mouse.move(300, 300);
  await page.evaluate(() => window.mrppViewer.seek(window.mrppViewer.duration));  // every incident listed
  await page.waitForTimeout(200);
  const seen = await page.evaluate(() => {
    const tags = new Set();
    const attrs = new Set();
    for (const el of document.querySelectorAll('*')) {
      tags.add(el.tagName.toLowerCase());
      for (const a of el.attributes) attrs.add(a.name.toLowerCase());
    }
    return {
      pwned: window.__pwned, tags: [...tags], attrs: [...attrs],
      scripts: document.scripts.length, styles: document.querySelectorAll('style').length, text: document.body.innerText, title: document.title,
    };
  });
  await page.close();
  return { ...seen, dialogs, errors };
}

function assertInert(seen, what) {
  assert.deepEqual(seen.dialogs, [], `${what}: a dialog opened`);
  assert.equal(seen.pwned, undefined, `${what}: a payload ran`);
  assert.equal(seen.scripts, 2, `${what}: a script element was added`);
  assert.equal(seen.styles, 1, `${what}: a style element was added`);
  for (const tag of ['img', 'svg', 'iframe', 'a', 'details']) {
    assert.ok(!seen.tags.includes(tag), `${what}: an injected <${tag}>`);
  }
  const extraTags = seen.tags.filter((t) => !baseline.tags.includes(t));
  assert.deepEqual(extraTags, [], `${what}: elements the page does not make`);
  const handlers = seen.attrs.filter((a) => a.startsWith('on'));
  assert.deepEqual(handlers, [], `${what}: event-handler attributes`);
  const extraAttrs = seen.attrs.filter((a) => !baseline.attrs.includes(a));
  assert.deepEqual(extraAttrs, [], `${what}: attributes the page does not set`);
}

test('a benign page sets the baseline', async () => {
  benign = true;
  const plain = stringsTrace();
  benign = false;
  const trace = path.join(work, 'plain.jsonl');
  fs.writeFileSync(trace, jsonl(plain));
  execFileSync(mrpp, ['view', trace, '-o', path.join(work, 'plain.html')]);
  baseline = await exercise(path.join(work, 'plain.html'));
  assert.deepEqual(baseline.errors, []);
  assert.ok(baseline.tags.includes('canvas') && baseline.attrs.includes('id'));
});

test('hostile names from mrpp simulate stay inert', async () => {
  const { page, trace } = namesPage();
  const seen = await exercise(page);
  assertInert(seen, 'names');
  assert.deepEqual(seen.errors, []);
  const header = JSON.parse(fs.readFileSync(trace, 'utf8').split('\n')[0]);
  assert.ok(seen.text.includes(header.robots[0].name), 'robot names are shown, as text');
  assert.ok(seen.text.includes(header.map.name), 'the map name is shown, as text');
});

test('a payload in every string field of every event type stays inert', async () => {
  const records = stringsTrace();
  const { page } = stringsPage(records);
  const seen = await exercise(page);
  assertInert(seen, 'strings');
  assert.deepEqual(seen.errors, []);
  assert.ok(seen.text.includes(records[0].robots[1].name), 'payload robot names are shown as text');
  const deadlock = records.find((x) => x.type === 'deadlock');
  assert.ok(seen.text.includes(deadlock.kind), 'payload deadlock kinds are shown as text');
  const plan = records.find((x) => x.type === 'plan');
  assert.ok(seen.text.includes(plan.grants[0].corridor), 'payload corridor grants are shown as text');
  assert.ok(seen.text.includes(plan.queues[0].corridor), 'payload corridor queues are shown as text');
});

test('a payload in every number field too: mrpp view refuses it, and the page alone stays inert', async () => {
  const strings = stringsPage(stringsTrace());
  const { page } = everythingPage(strings.page, everythingTrace(stringsTrace()));
  const seen = await exercise(page);
  assertInert(seen, 'everything');
});
