// Page latency benchmark, in headless Chromium: `npm run bench:page` (`BENCH_HASH='#mesh=converged'`:
// the page opened from that link, so on the converged mesh).
// Prints: first full result after load; slider release -> redrawn plots (median of 20 moves);
// the Lewinnek/AID map redraw; and the wasm side of `hipspine bench` next to the native one.
import { execFileSync } from 'node:child_process';
import { launch, openPage, setInput } from './harness.mjs';

const median = (xs) => { const s = [...xs].sort((a, b) => a - b); return s[Math.floor(s.length / 2)]; };

// The median of each part of the plans' breakdowns (www/app.js `page.breakdowns`): where a
// redraw's time went, from the request's send to the end of the page's drawing.
const PARTS = [
  ['wait_ms', 'wait before the worker takes it (queued behind a placement analysis, message)'],
  ['fit_ms', 'validation + radiograph fit'],
  ['solve_ms', 'motion solve (warm)'],
  ['reference_ms', 'normal-spine reference'],
  ['cup_ms', 'cup analysis (Eq. 11, map)'],
  ['view_ms', 'view: plots, frames, CSV, text'],
  ['to_js_ms', 'view -> JS value'],
  ['transfer_ms', 'worker -> page message'],
  ['page_ms', 'page: drawing and panels'],
  ['round_trip_ms', 'request sent to the worker -> drawn'],
  ['latency_ms', 'the edit (input event) -> drawn, in the page'],
];
function breakdown(list) {
  const out = {};
  for (const [k] of PARTS) out[k] = median(list.map((b) => b[k]));
  for (const name of Object.keys(list[0].render)) out['render.' + name] = median(list.map((b) => b.render[name] || 0));
  out.reference = [...new Set(list.map((b) => b.reference))].join('/');
  return out;
}
function printBreakdown(title, b) {
  console.log(`  ${title} (medians, ms; reference: ${b.reference})`);
  for (const [k, label] of PARTS) console.log(`    ${label.padEnd(78)} ${b[k].toFixed(1).padStart(7)}`);
  const r = Object.entries(b).filter(([k]) => k.startsWith('render.')).map(([k, v]) => `${k.slice(7)} ${v.toFixed(1)}`).join(', ');
  console.log(`      of the page's drawing: ${r}`);
}
const breakdownsSince = (page, n) => page.evaluate((k) => (window.hipspinePage.breakdowns || []).slice(k), n);
const breakdownCount = (page) => page.evaluate(() => (window.hipspinePage.breakdowns || []).length);

const browser = await launch();
try {
  const t0 = Date.now();
  // BENCH_HASH='#mesh=converged': the same moves on the converged mesh (www/mesh.js)
  const s = await openPage(browser, { hash: process.env.BENCH_HASH || '' });
  await s.page.waitForFunction(() => window.hipspinePage.solves >= 1, null, { timeout: 120000 });
  const firstResultMs = Date.now() - t0;
  const loadToResult = await s.page.evaluate(() => performance.now());
  // where the first plan went: its own parts, and what came before its request was sent
  // (page load, the worker's start and the wasm module's instantiation)
  const firstPlan = (await breakdownsSince(s.page, 0))[0];

  const moves = [];
  const movesFrom = await breakdownCount(s.page);
  for (let i = 0; i < 20; i++) {
    const k = (1.05 + 0.05 * i).toFixed(2); // 1.05 … 2.00: one slider step (0.05) per move
    const before = await s.page.evaluate(() => window.hipspinePage.responses || 0);
    const t = await s.page.evaluate(() => performance.now());
    await setInput(s.page, '#stiffness_factor', k);
    await s.page.waitForFunction((n) => (window.hipspinePage.responses || 0) > n, before, { timeout: 60000 });
    const done = await s.page.evaluate(() => performance.now());
    moves.push(done - t);
  }
  const moveBreakdown = breakdown(await breakdownsSince(s.page, movesFrom));
  const unconverged = await s.page.evaluate(() => window.hipspinePage.unconverged || 0);
  const mapMs = await s.page.evaluate(() => {
    const v = window.hipspinePage.lastGood;
    const c = document.getElementById('plot-map');
    const t = performance.now();
    for (let i = 0; i < 10; i++) wasm_bindgen.draw_aid_map(c, v.plots.map);
    return (performance.now() - t) / 10;
  });
  // the placement panel (www/placement.js): technique change -> P field + robust cup computed
  // in the worker (round trip) and the map redrawn with the contours; 10 changes
  const placementMs = [];
  const placementDrawMs = [];
  await s.page.waitForFunction(() => (window.hipspinePage.placementResponses || 0) >= 1, null, { timeout: 120000 });
  for (let i = 0; i < 10; i++) {
    const t = ['robotic', 'navigation', 'freehand'][i % 3];
    const before = await s.page.evaluate(() => window.hipspinePage.placementResponses || 0);
    await s.page.selectOption('#placement-technique', t);
    await s.page.waitForFunction((n) => (window.hipspinePage.placementResponses || 0) > n, before, { timeout: 60000 });
    const [ms, draw] = await s.page.evaluate(() => [window.hipspinePage.placementMs, window.hipspinePage.placementDrawMs]);
    placementMs.push(ms);
    placementDrawMs.push(draw);
  }
  // a measured patient (issue #14): the radiographs entered once, then the seated LL edited one
  // degree at a time; each edit re-fits the stiffness and re-plans (warm) in the worker. Run
  // twice in the same page: first as before (each new normal-spine reference solved cold), then
  // as now (warm from the last reference), so the breakdowns stand side by side.
  // "As before": each new reference cold and the placement analysis sent as soon as a plan is
  // drawn (so it sits in the worker ahead of the next edit's plan).
  const radiographEdits = async (asBefore) => {
    await s.page.evaluate((b) => {
      if (b) { window.hipspinePage.warmReference = false; window.hipspinePage.placementSettleMs = 0; }
    }, asBefore);
    const enter = async (vals) => {
      const before = await s.page.evaluate(() => window.hipspinePage.responses || 0);
      const t = await s.page.evaluate(() => performance.now());
      await s.page.evaluate((v) => {
        const names = Object.keys(v);
        for (const n of names) document.getElementById(n).value = String(v[n]);
        document.getElementById(names[names.length - 1]).dispatchEvent(new Event('change', { bubbles: true }));
      }, vals);
      await s.page.waitForFunction((n) => (window.hipspinePage.responses || 0) > n && !window.hipspinePage.busy, before, { timeout: 180000 });
      return (await s.page.evaluate(() => performance.now())) - t;
    };
    await enter({ pt_standing_deg: 13.5, ll_standing_deg: 60, pt_sitting_deg: 21.5, ll_sitting_deg: 45 });
    const from = await breakdownCount(s.page);
    const ms = [];
    for (let i = 0; i < 10; i++) ms.push(await enter({ ll_sitting_deg: 44 - i }));
    const b = breakdown(await breakdownsSince(s.page, from));
    // back to no radiographs (every field empty) for the benchmarks below
    await enter({ pt_standing_deg: '', ll_standing_deg: '', pt_sitting_deg: '', ll_sitting_deg: '' });
    await s.page.evaluate(() => { delete window.hipspinePage.warmReference; delete window.hipspinePage.placementSettleMs; });
    return { ms, b };
  };
  const radiographBefore = await radiographEdits(true);
  const radiographNow = await radiographEdits(false);
  const radiographMoves = radiographNow.ms;
  if (process.env.BENCH_ONLY === 'radiographs') {
    const line = (name, r) => console.log(`  radiographs (${name}): seated LL edit -> redrawn  median ${median(r.ms).toFixed(0)} ms over ${r.ms.length} edits (min ${Math.min(...r.ms).toFixed(0)}, max ${Math.max(...r.ms).toFixed(0)})`);
    line('as before: reference cold, placement at once', radiographBefore);
    line('now: reference warm, placement once settled', radiographNow);
    console.log(`  (the harness's medians include playwright's polling; in the page, edit -> drawn: before ${radiographBefore.b.latency_ms.toFixed(0)} ms, now ${radiographNow.b.latency_ms.toFixed(0)} ms)`);
    printBreakdown('where a stiffness-slider redraw goes', moveBreakdown);
    printBreakdown('where a radiograph edit went before (reference cold, placement at once)', radiographBefore.b);
    printBreakdown('where a radiograph edit goes now (reference warm, placement once settled)', radiographNow.b);
    await s.close();
    await browser.close();
    process.exit(0);
  }
  // all five activities chosen (www/activities.js, one worker each): slider release -> every
  // activity re-solved (warm) and the union's card and plots redrawn
  const ALL = ['sit-to-stand', 'stand-to-sit', 'seated-reach', 'pick-up', 'low-chair'];
  const unionDone = (n) => s.page.waitForFunction((k) => {
    const a = window.hipspinePage.activities;
    return a && a.union && a.waiting.length === 0 && !a.busy && a.unions > k;
  }, n, { timeout: 600000 });
  await s.page.$$eval('input[name=activity]', (els) => { for (const el of els) { el.checked = true; el.dispatchEvent(new Event('change', { bubbles: true })); } });
  const tAll = await s.page.evaluate(() => performance.now());
  await unionDone(0);
  const allFirstMs = (await s.page.evaluate(() => performance.now())) - tAll;
  const coldByActivity = await s.page.evaluate(() => Object.fromEntries(Object.entries(window.hipspinePage.activities.views).map(([k, v]) => [k, v.ms])));
  const allMoves = [];
  const unionMs = []; // activity_union on the main thread (Eq. 11 over the union, its six maps)
  for (let i = 0; i < 10; i++) {
    const k = (1.5 + 0.05 * i).toFixed(2);
    const before = await s.page.evaluate(() => window.hipspinePage.activities.unions);
    const t = await s.page.evaluate(() => performance.now());
    await setInput(s.page, '#stiffness_factor', k);
    await unionDone(before);
    allMoves.push((await s.page.evaluate(() => performance.now())) - t);
    unionMs.push(await s.page.evaluate(() => window.hipspinePage.activities.union.ms));
  }
  const warmByActivity = await s.page.evaluate(() => {
    const out = {};
    for (const t of window.hipspinePage.activities.timings) if (t.warm) (out[t.activity] = out[t.activity] || []).push([t.ms, t.iterations]);
    return out;
  });
  const wasmBench = await s.page.evaluate(() => wasm_bindgen.run_benchmarks());
  await s.close();

  let native = null;
  try {
    // HIPSPINE_CLI: an already built binary (e.g. the test profile's target/debug/hipspine, opt-level 2)
    // instead of building the release one; the table then compares against that build
    native = process.env.HIPSPINE_CLI
      ? JSON.parse(execFileSync(process.env.HIPSPINE_CLI, ['bench', '--json'], { encoding: 'utf8' }))
      : JSON.parse(execFileSync('cargo', ['run', '--quiet', '--release', '--bin', 'hipspine', '--', 'bench', '--json'], { encoding: 'utf8' }));
  } catch (e) { console.log('native bench failed:', e.message); }

  console.log('Page latency in headless Chromium (targets in brackets)');
  console.log(`  first full result after load   ${firstResultMs.toFixed(0)} ms (navigation start to plotted: ${loadToResult.toFixed(0)} ms)  [< 2000 ms]`);
  if (firstPlan) {
    console.log(`    before the first request reached the worker (page load, worker start, wasm instantiation): ${(loadToResult - firstPlan.round_trip_ms + firstPlan.wait_ms).toFixed(0)} ms`);
    printBreakdown('the first plan', breakdown([firstPlan]));
  }
  console.log(`  slider move -> redrawn plots   median ${median(moves).toFixed(0)} ms over 20 moves (min ${Math.min(...moves).toFixed(0)}, max ${Math.max(...moves).toFixed(0)})  [< 300 ms]`);
 console.log(`  (of the 20 moves, ${unconverged} ended without convergence and kept the last good result)`);
  console.log(`  minimum-AID map redraw         ${mapMs.toFixed(1)} ms  [< 50 ms]`);
  console.log(`  radiographs: seated LL edit -> re-fit, re-plan, redrawn  median ${median(radiographMoves).toFixed(0)} ms over ${radiographMoves.length} edits (min ${Math.min(...radiographMoves).toFixed(0)}, max ${Math.max(...radiographMoves).toFixed(0)})  [<= 300 ms]`);
  printBreakdown('where a stiffness-slider redraw goes', moveBreakdown);
  console.log(`  radiographs, as before (each new normal-spine reference cold, placement at once): median ${median(radiographBefore.ms).toFixed(0)} ms (min ${Math.min(...radiographBefore.ms).toFixed(0)}, max ${Math.max(...radiographBefore.ms).toFixed(0)}), same page, same run`);
  printBreakdown('where a radiograph edit went before (reference cold, placement at once)', radiographBefore.b);
  printBreakdown('where a radiograph edit goes now (reference warm, placement once settled)', radiographNow.b);
  console.log(`  all five activities: first union ${allFirstMs.toFixed(0)} ms after choosing them (cold, one worker each)`);
  console.log(`  all five activities: slider move -> union redrawn  median ${median(allMoves).toFixed(0)} ms over ${allMoves.length} moves (min ${Math.min(...allMoves).toFixed(0)}, max ${Math.max(...allMoves).toFixed(0)})  [<= 600 ms]`);
  for (const [name, ms] of Object.entries(coldByActivity)) {
    const w = (warmByActivity[name] || []).map((x) => x[0]);
    const its = (warmByActivity[name] || []).map((x) => x[1]);
    console.log(`    ${name.padEnd(14)} cold ${ms.toFixed(0)} ms in its worker; warm median ${w.length ? median(w).toFixed(0) : '—'} ms over ${w.length} moves (iterations ${its.join(' ')})`);
  }
  console.log(`    the union (activity_union on the main thread: Eq. 11 over the union and its maps) median ${median(unionMs).toFixed(0)} ms (max ${Math.max(...unionMs).toFixed(0)})`);
  console.log(`  placement: P field + robust cup in the worker, round trip  median ${median(placementMs).toFixed(1)} ms over 10 technique changes (max ${Math.max(...placementMs).toFixed(1)}); map redraw with contours ${median(placementDrawMs).toFixed(1)} ms  [< 50 ms]`);
  console.log('\nSame benchmarks, native vs wasm (Chromium), one run, milliseconds');
  console.log('  benchmark'.padEnd(48) + 'native'.padStart(10) + 'wasm'.padStart(10) + '  ratio');
  for (const [name, w] of Object.entries(wasmBench)) {
    const n = native ? native[name] : undefined;
    const ratio = n ? (w / n).toFixed(2) : '';
    console.log('  ' + name.padEnd(46) + (n !== undefined ? n.toFixed(3) : '—').padStart(10) + w.toFixed(3).padStart(10) + '  ' + ratio);
  }
} finally {
  await browser.close();
}
