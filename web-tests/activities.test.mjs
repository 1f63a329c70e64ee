// The activities panel (www/activities.js) in headless Chromium: each chosen activity solved in its
// own worker, its curves and stick figure drawn, the union's cup (computed in the core) on the card.
// Every wait is on the page's own state (window.hipspinePage.activities), never on time.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';
import { launch, openPage, screenshot, setInput, download } from './harness.mjs';

let browser;
before(async () => { browser = await launch(); });
after(async () => { await browser.close(); });

const CHOSEN = ['sit-to-stand', 'seated-reach', 'pick-up'];

// Waits until the union covers exactly `names`, every one solved for the current inputs, and
// (optionally) more unions than `after` were computed.
const waitUnion = (page, names, after = 0) => page.waitForFunction(([want, n]) => {
  const a = window.hipspinePage.activities;
  return a && a.union && a.waiting.length === 0 && !a.busy && a.unions > n &&
    JSON.stringify(a.union.activities) === JSON.stringify(want);
}, [names, after], { timeout: 600000 });

async function choose(page, names) {
  await page.$$eval('input[name=activity]', (els, want) => {
    for (const el of els) {
      if (el.checked !== want.includes(el.value)) { el.checked = want.includes(el.value); el.dispatchEvent(new Event('change', { bubbles: true })); }
    }
  }, names);
}

function cli(args) {
  const bin = process.env.HIPSPINE_CLI || path.resolve('target/debug/hipspine');
  return JSON.parse(execFileSync(bin, [...args, '--json'], { encoding: 'utf8' }));
}

test('the check-boxes are the schema\'s, sit-to-stand alone by default, and the default page is unchanged', async () => {
  const s = await openPage(browser);
  try {
    await s.page.waitForFunction(() => window.hipspinePage.solves >= 1 && window.hipspinePage.activities, null, { timeout: 120000 });
    const schema = await s.page.evaluate(() => wasm_bindgen.input_schema().activities);
    const boxes = await s.page.$$eval('input[name=activity]', (els) => els.map((e) => [e.value, e.checked]));
    assert.deepEqual(boxes, schema.choices.map((c) => [c.name, c.default_on]));
    assert.deepEqual(boxes.map((b) => b[0]), ['sit-to-stand', 'stand-to-sit', 'seated-reach', 'pick-up', 'low-chair']);
    assert.deepEqual(boxes.filter((b) => b[1]).map((b) => b[0]), ['sit-to-stand']);
    const a = await s.page.evaluate(() => window.hipspinePage.activities);
    assert.equal(a.union, null, 'sit-to-stand alone needs no union: the card is the plan\'s own');
    assert.equal(await s.page.isHidden('#panel-activities'), true);
    assert.equal(await s.page.isHidden('#act-union'), true);
    assert.deepEqual(s.consoleErrors, []);
  } finally { await s.close(); }
});

test('choosing activities shows their curves, stick figures and the union recommendation; the union is never worse than a single-activity plan', async () => {
  const s = await openPage(browser);
  try {
    await s.page.waitForFunction(() => window.hipspinePage.solves >= 1, null, { timeout: 120000 });
    await choose(s.page, CHOSEN);
    await waitUnion(s.page, CHOSEN);
    const a = await s.page.evaluate(() => window.hipspinePage.activities);
    const u = a.union;
    for (const name of ['seated-reach', 'pick-up']) {
      assert.equal(a.views[name].converged, true, `${name}: ${a.views[name].status}`);
      assert.equal(a.views[name].activity, name);
    }
    // each chosen activity's hip-flexion and AID curve, named by the activity
    assert.deepEqual(u.plots.hip_flexion.series.map((x) => x.name), CHOSEN);
    assert.deepEqual(u.plots.aid.series.map((x) => x.name), CHOSEN);
    for (const x of [...u.plots.hip_flexion.series, ...u.plots.aid.series]) assert.ok(x.values_deg.length > 10 && x.values_deg.every(Number.isFinite));
    // the union's AID curves are at its cup: their lowest point is its minimum AID
    const lowest = Math.min(...u.plots.aid.series.flatMap((x) => x.values_deg));
    assert.ok(Math.abs(lowest - u.min_aid_deg) < 1e-9, `${lowest} vs ${u.min_aid_deg}`);
    // never worse than any single activity's own plan evaluated on the union
    assert.deepEqual(u.per_activity.map((p) => p.activity), CHOSEN);
    for (const p of u.per_activity) {
      assert.ok(u.min_aid_deg >= p.min_aid_on_union_deg - 1e-9, `${p.activity}'s own cup leaves ${p.min_aid_on_union_deg}° on the union, the union's ${u.min_aid_deg}°`);
      assert.ok(p.min_aid_deg >= u.min_aid_deg - 1e-9);
    }
    // the binding activity and instant on both rim sides, on the card
    assert.ok(CHOSEN.includes(u.binding.activity));
    assert.ok(u.anterior && u.posterior, 'both rim sides are reported');
    assert.equal(await s.page.isVisible('#act-union'), true);
    const card = await s.page.textContent('#act-union');
    assert.ok(card.includes(u.binding.activity), card);
    assert.match(await s.page.textContent('#act-union-summary'), new RegExp(`anteversion ${u.anteversion_deg.toFixed(1)}°`));
    assert.match(await s.page.textContent('#act-union-binding'), /rim in (sit-to-stand|seated-reach|pick-up) at \d+ %/);
    assert.deepEqual(await s.page.$$eval('#act-per-activity tbody tr', (rs) => rs.map((r) => r.dataset.activity)), CHOSEN);
    // one stick figure per chosen activity
    assert.deepEqual(await s.page.$$eval('#act-sticks canvas', (cs) => cs.map((c) => c.id)), CHOSEN.map((n) => 'act-stick-' + n));
    // the minimum-AID maps: the union's and each activity's, drawn; the union's cell is the
    // worst activity's, and the union's map marks its cup
    assert.deepEqual(u.plots.maps.map((m) => m.title), ['Minimum AID over every chosen activity', ...CHOSEN.map((n) => `Minimum AID: ${n}`)]);
    assert.equal(await s.page.$$eval('#act-maps canvas', (cs) => cs.length), CHOSEN.length + 1);
    const [um, ...per] = u.plots.maps;
    for (let k = 0; k < um.min_aid_deg.length; k += 97) assert.ok(Math.abs(um.min_aid_deg[k] - Math.min(...per.map((m) => m.min_aid_deg[k]))) < 1e-9, `cell ${k}`);
    assert.ok(Math.abs(um.optimum.anteversion_deg - u.anteversion_deg) < 1e-12);
    // the union is the native CLI's (cold solves on both sides, same inputs)
    const native = cli(['optimize-cup', '--activities', CHOSEN.join(',')]);
    assert.equal(native.binding_activity, u.binding.activity);
    assert.ok(Math.abs(native.recommended_anteversion_deg - u.anteversion_deg) < 0.05, `CLI ${native.recommended_anteversion_deg}°, page ${u.anteversion_deg}°`);
    assert.ok(Math.abs(native.min_aid_deg - u.min_aid_deg) < 0.05, `CLI ${native.min_aid_deg}°, page ${u.min_aid_deg}°`);
    console.log(`# union of ${CHOSEN.join(', ')}: ${u.inclination_deg.toFixed(1)}°/${u.anteversion_deg.toFixed(2)}°, min AID ${u.min_aid_deg.toFixed(2)}° (CLI ${native.recommended_anteversion_deg.toFixed(2)}°, ${native.min_aid_deg.toFixed(2)}°)`);
    await screenshot(s.page, 'activities');
    // the JSON export carries the union's cup, where it binds and each motion's answer, not its plots
    const exported = JSON.parse((await download(s.page, '#export-json', 'hipspine-plan.json')).toString('utf8'));
    assert.deepEqual(exported.activities.chosen, CHOSEN);
    assert.deepEqual(Object.keys(exported.activities.motions), CHOSEN);
    for (const name of CHOSEN.slice(1)) assert.equal(exported.activities.motions[name].peak_hip_flexion_deg, a.views[name].peak_hip_flexion_deg, name);
    assert.equal(exported.activities.motions['sit-to-stand'].peak_hip_flexion_deg, exported.simulation.peak_hip_flexion_deg);
    for (const name of CHOSEN) assert.equal(exported.activities.motions[name].computed_from_current_inputs, true, name);
    // one mesh for the whole union: every motion on the page's (the converged one by default)
    for (const name of CHOSEN) assert.equal(exported.activities.motions[name].mesh, 'converged', name);
    const eu = exported.activities.union;
    assert.equal(eu.anteversion_deg, u.anteversion_deg);
    assert.equal(eu.min_aid_deg, u.min_aid_deg);
    assert.equal(eu.binding.activity, u.binding.activity);
    assert.deepEqual(eu.per_activity, u.per_activity);
    assert.equal(eu.computed_from_current_inputs, true);
    assert.equal(eu.plots, undefined);
    // unchecking one leaves the union of the others (no new solve needed)
    const n = a.unions;
    await choose(s.page, ['sit-to-stand', 'pick-up']);
    await waitUnion(s.page, ['sit-to-stand', 'pick-up'], n);
    assert.deepEqual(await s.page.$$eval('#act-sticks canvas', (cs) => cs.map((c) => c.id)), ['act-stick-sit-to-stand', 'act-stick-pick-up']);
    assert.deepEqual(s.consoleErrors, []);
  } finally { await s.close(); }
});

test('changing the spine re-solves every chosen activity, each warm-started in its own worker', async () => {
  const s = await openPage(browser);
  try {
    await s.page.waitForFunction(() => window.hipspinePage.solves >= 1, null, { timeout: 120000 });
    const names = ['sit-to-stand', 'stand-to-sit', 'pick-up'];
    await choose(s.page, names);
    await waitUnion(s.page, names);
    const before = await s.page.evaluate(() => window.hipspinePage.activities);
    await setInput(s.page, '#stiffness_factor', 1.5);
    await waitUnion(s.page, names, before.unions);
    const after = await s.page.evaluate(() => window.hipspinePage.activities);
    for (const n of ['stand-to-sit', 'pick-up']) {
      assert.equal(after.views[n].current, true);
      assert.equal(after.views[n].converged, true, `${n}: ${after.views[n].status}`);
      assert.equal(after.views[n].warm_started, true, `${n} was not warm-started`);
      assert.notEqual(after.views[n].peak_hip_flexion_deg, before.views[n].peak_hip_flexion_deg);
    }
    // the sit-to-stand of the union is the page's own plan for the new spine
    assert.equal(await s.page.evaluate(() => window.hipspinePage.view.simulation.scenario), 'stiff');
    const sts = after.union.plots.hip_flexion.series.find((x) => x.name === 'sit-to-stand').values_deg;
    const page = await s.page.evaluate(() => window.hipspinePage.view.simulation.hip_flexion_deg);
    assert.deepEqual(sts.map((v) => v.toFixed(9)), page.map((v) => v.toFixed(9)));
    // a refused activity input is named beside its control
    await setInput(s.page, '#low_chair_knee_deg', 130);
    await s.page.waitForFunction(() => !document.getElementById('err-low_chair_knee_deg').hidden, null, { timeout: 120000 });
    assert.match(await s.page.textContent('#err-low_chair_knee_deg'), /Low chair: knee angle seated.*between 60 and 120/);
    assert.deepEqual(s.consoleErrors, []);
  } finally { await s.close(); }
});

test('a link carries the chosen activities; an unknown one is named, not silently dropped', async () => {
  const s = await openPage(browser, { hash: '#activities=sit-to-stand,pick-up,jump' });
  try {
    const names = ['sit-to-stand', 'pick-up'];
    await waitUnion(s.page, names);
    const boxes = await s.page.$$eval('input[name=activity]:checked', (els) => els.map((e) => e.value));
    assert.deepEqual(boxes, names);
    const errs = await s.page.evaluate(() => window.hipspinePage.fragmentErrors);
    assert.ok(errs.some((e) => /`activities`.*jump.*unknown/.test(e)), JSON.stringify(errs));
    // choosing another writes it into the fragment; the default set writes nothing
    await choose(s.page, ['sit-to-stand', 'pick-up', 'stand-to-sit']);
    assert.match(await s.page.evaluate(() => location.hash), /activities=sit-to-stand%2Cstand-to-sit%2Cpick-up/);
    await choose(s.page, ['sit-to-stand']);
    assert.doesNotMatch(await s.page.evaluate(() => location.hash), /activities=/);
  } finally { await s.close(); }
});

test('the single-file offline build covers the activities', async () => {
  const file = path.resolve('dist/hipspine-planner.html');
  assert.ok(fs.existsSync(file), 'run scripts/build-dist.mjs first');
  assert.ok(fs.readFileSync(file, 'utf8').includes('activity_union'), 'the single file has no activities code');
  const context = await browser.newContext({ viewport: { width: 1280, height: 800 } });
  const page = await context.newPage();
  const requests = [];
  const errors = [];
  page.on('request', (r) => requests.push(r.url()));
  page.on('pageerror', (e) => errors.push(String(e)));
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  try {
    await page.goto('file://' + file);
    await page.waitForFunction(() => window.hipspinePage && window.hipspinePage.solves >= 1, null, { timeout: 120000 });
    const names = ['sit-to-stand', 'low-chair'];
    await choose(page, names);
    await waitUnion(page, names);
    const a = await page.evaluate(() => window.hipspinePage.activities);
    assert.equal(a.views['low-chair'].converged, true);
    assert.deepEqual(a.union.activities, names);
    assert.deepEqual(requests.filter((u) => !u.startsWith('file://') && !u.startsWith('blob:') && !u.startsWith('data:')), []);
    assert.deepEqual(errors, []);
  } finally { await context.close(); }
});

test('a strained activity says so in red under its stick figure', async () => {
  // Patient p0023 of `python3 scripts/generate_patients.py 1000 14`: its stand-to-sit needs the
  // knee's full strength (tests/activities.rs plans the same natively)
  const p0023 = { pi_deg: 39.5, pt_standing_deg: 21.6, ss_standing_deg: 18, ll_standing_deg: 42.4, pt_sitting_deg: 55.5, ss_sitting_deg: -15.9, ll_sitting_deg: 14.6 };
  const hash = '#' + new URLSearchParams([...Object.entries(p0023).map(([k, v]) => [k, String(v)]), ['activities', 'sit-to-stand,stand-to-sit']]).toString();
  const s = await openPage(browser, { hash });
  try {
    await waitUnion(s.page, ['sit-to-stand', 'stand-to-sit']);
    const cap = await s.page.$eval('#act-sticks figure[data-activity="stand-to-sit"] figcaption', (el) => [el.textContent, el.className]);
    assert.ok(cap[0].includes("Strained motion (peak torque as a share of the joint's strength in the model: knee"), cap[0]);
    assert.equal(cap[1], 'bad');
    assert.deepEqual(s.consoleErrors, []);
  } finally { await s.close(); }
});
