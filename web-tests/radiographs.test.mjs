// The Radiographs section of the page (issue #14): the measurements are schema fields, fitted and
// planned in the worker; the panel shows the fit, the groups and the postures. Every wait is on
// the page's own state (counts of solves, responses, errors), never on time.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { launch, openPage, screenshot } from './harness.mjs';

let browser;
before(async () => { browser = await launch(); });
after(async () => { await browser.close(); });

const state = (page) => page.evaluate(() => window.hipspinePage);
const responses = (page) => page.evaluate(() => window.hipspinePage.responses || 0);
const waitResponses = (page, n) => page.waitForFunction((k) => (window.hipspinePage.responses || 0) >= k && !window.hipspinePage.busy, n, { timeout: 180000 });

// A stiff patient (ΔSS 8° < 10°, ΔLL 8°): the fit gives a stiffer spine than the normal one
// (tests/radiographs.rs plans the same patient natively).
const STIFF = { pt_standing_deg: 13.5, ll_standing_deg: 60, pt_sitting_deg: 21.5, ll_sitting_deg: 52 };

// Types `values` into their fields and fires one change (one plan for all of them, as a user
// tabbing through would get several, superseded).
async function enter(page, values) {
  const before = await responses(page);
  await page.evaluate((vals) => {
    const names = Object.keys(vals);
    for (const n of names) document.getElementById(n).value = String(vals[n]);
    const last = document.getElementById(names[names.length - 1]);
    last.dispatchEvent(new Event('change', { bubbles: true }));
  }, values);
  await waitResponses(page, before + 1);
}

test('a stiff patient\'s radiographs raise the recommended anteversion and change the plots', async () => {
  const s = await openPage(browser);
  try {
    await waitResponses(s.page, 1);
    const plain = await state(s.page);
    assert.equal(plain.view.simulation.converged, true);
    assert.equal(plain.view.radiographs, undefined, 'no radiographs entered: no fit in the view');
    assert.equal(await s.page.isHidden('#rad-details'), true);
    // the fields start empty (not measured), the model's value shown in grey
    const pi = await s.page.$eval('#pi_deg', (el) => [el.value, el.placeholder]);
    assert.equal(pi[0], '');
    assert.ok(Number(pi[1]) > 0, `placeholder ${pi[1]}`);
    // the section is the first of the controls and of the results
    assert.equal(await s.page.$eval('#controls fieldset', (f) => f.querySelector('legend').textContent), 'Radiographs');
    assert.equal(await s.page.$eval('#results article', (a) => a.id), 'panel-radiographs');

    await enter(s.page, STIFF);
    const stiff = await state(s.page);
    assert.equal(stiff.view.simulation.converged, true, stiff.view.simulation.status);
    const r = stiff.view.radiographs;
    assert.equal(r.hip_spine.group, '1B');
    assert.ok(r.fit.fitted_stiffness_factor > 1.2, `factor ${r.fit.fitted_stiffness_factor}`);
    assert.equal(r.fit.fitted_from, 'delta_ll');
    const rise = stiff.view.cup.recommended.anteversion_deg - plain.view.cup.recommended.anteversion_deg;
    assert.ok(rise > 0.3, `recommended anteversion rose by ${rise}°`);
    // the plots changed: the motion's curves and the frames drawn
    assert.notDeepEqual(stiff.view.plots.pelvic_tilt, plain.view.plots.pelvic_tilt);
    assert.notDeepEqual(stiff.view.plots.map, plain.view.plots.map);
    assert.ok(stiff.radiographs.drawn >= 1, 'the postures were not drawn');
    // the panel shows the fit, the comparison, the levels, the groups and the seated cup
    assert.equal(await s.page.isVisible('#rad-details'), true);
    assert.match(await s.page.textContent('#rad-summary'), /stiffness factor \d\.\d{3}/);
    assert.match(await s.page.textContent('#rad-group'), /group 1B .* category/);
    assert.match(await s.page.textContent('#rad-rule'), /The model recommends \d+\.\d°/);
    assert.match(await s.page.textContent('#rad-functional'), /seated.*anteversion \d+\.\d°/);
    assert.equal(await s.page.$$eval('#rad-compare tbody tr', (rows) => rows.length), r.fit.comparisons.length);
    assert.equal(await s.page.$$eval('#rad-levels tbody tr', (rows) => rows.length), 6);
    const frames = r.frames.frames.map((f) => f.figure.title);
    assert.deepEqual(frames, ['Standing', 'Seated']);
    const pt = r.frames.frames[1].angles.find((a) => a.name === 'PT');
    assert.equal(pt.measured_deg, 21.5);
    assert.ok(Math.abs(pt.model_deg - 21.5) < 2.0, `seated PT model ${pt.model_deg}`);
    // the solve was warm-started from the previous plan (the worker's session)
    assert.equal(stiff.view.simulation.warm_started, true);
    // and so was the normal-spine reference of the new postures (the dashed curves), from the
    // last one; the plan's breakdown says how each reference was obtained
    assert.equal(stiff.breakdowns.at(-1).reference, 'warm');
    await screenshot(s.page, 'radiographs-stiff');
    assert.deepEqual(s.consoleErrors, []);
  } finally { await s.close(); }
});

test('a conflicting PI/PT/SS triple is refused by name and the last good result is kept', async () => {
  const s = await openPage(browser);
  try {
    await waitResponses(s.page, 1);
    await enter(s.page, STIFF);
    const good = await state(s.page);
    assert.equal(good.view.simulation.converged, true);
    const errorsBefore = good.errorsSeen || 0;
    await enter(s.page, { pi_deg: 55, pt_standing_deg: 10, ss_standing_deg: 30 });
    await s.page.waitForFunction((k) => (window.hipspinePage.errorsSeen || 0) > k, errorsBefore, { timeout: 180000 });
    const after = await state(s.page);
    assert.match(after.error, /^`pi_deg`: PI must equal PT \+ SS/);
    assert.ok(after.error.includes('pt_standing_deg') && after.error.includes('ss_standing_deg'), after.error);
    // shown under the field, in the page's words, and in the panel
    assert.equal(await s.page.isVisible('#err-pi_deg'), true);
    const shown = await s.page.textContent('#err-pi_deg');
    assert.match(shown, /pelvic tilt pt, standing/i);
    assert.equal(await s.page.getAttribute('#pi_deg', 'aria-invalid'), 'true');
    assert.equal(after.radiographs.refusal.field, 'pi_deg');
    assert.match(await s.page.textContent('#rad-refusal'), /^Refused \(Pelvic incidence PI\)/);
    // the last good result stays, marked stale
    assert.equal(after.stale, true);
    assert.deepEqual(after.lastGood.cup.recommended, good.lastGood.cup.recommended);
    assert.deepEqual(after.lastGoodRequest.radiographs, good.lastGoodRequest.radiographs);
    assert.equal(await s.page.$eval('#result-card', (c) => c.classList.contains('stale')), true);
  } finally { await s.close(); }
});

test('the URL fragment round-trips the radiographs', async () => {
  const s = await openPage(browser);
  let hash;
  let first;
  try {
    await waitResponses(s.page, 1);
    // a field left empty is not written into the link
    assert.ok(!(await s.page.evaluate(() => location.hash)).includes('pi_deg'));
    await enter(s.page, { ...STIFF, pfa_sitting_deg: 125, reference_tilt_deg: 5 });
    first = await state(s.page);
    assert.equal(first.view.simulation.converged, true);
    hash = await s.page.evaluate(() => location.hash);
    for (const [k, v] of Object.entries(STIFF)) assert.ok(hash.includes(`${k}=${v}`), `${k} missing from ${hash}`);
    assert.ok(!hash.includes('pi_deg='), `an empty field was written: ${hash}`);
  } finally { await s.close(); }
  const t = await openPage(browser, { hash });
  try {
    await waitResponses(t.page, 1);
    const again = await state(t.page);
    assert.deepEqual(again.lastGoodRequest.radiographs, first.lastGoodRequest.radiographs);
    assert.equal(again.lastGoodRequest.radiographs.pi_deg, null);
    assert.equal(again.lastGoodRequest.radiographs.reference_tilt_deg, 5);
    assert.equal(await t.page.$eval('#ll_sitting_deg', (el) => el.value), '52');
    const [a, b] = [again.view.radiographs, first.view.radiographs];
    assert.equal(a.hip_spine.group, b.hip_spine.group);
    assert.equal(a.fit.fitted_stiffness_factor, b.fit.fitted_stiffness_factor);
    assert.deepEqual(a.fit.comparisons, b.fit.comparisons);
    // the same plan: a cold solve here, a warm one there, within the solver's tolerance
    assert.ok(Math.abs(again.view.cup.recommended.anteversion_deg - first.view.cup.recommended.anteversion_deg) < 0.1);
    assert.deepEqual(t.consoleErrors, []);
  } finally { await t.close(); }
});

// Patient p0023 of `python3 scripts/generate_patients.py 1000 14`: a rise that needs the knee's
// full strength (tests/radiographs.rs plans the same patient natively). Opened from a link, so
// its first solve is the cold one every command gives.
const P0023 = { pi_deg: 39.5, pt_standing_deg: 21.6, ss_standing_deg: 18, ll_standing_deg: 42.4, pt_sitting_deg: 55.5, ss_sitting_deg: -15.9, ll_sitting_deg: 14.6 };

test('a strained motion is said in red in the motion fact, and an unstrained one is not', async () => {
  const hash = '#' + new URLSearchParams(Object.entries(P0023).map(([k, v]) => [k, String(v)])).toString();
  const s = await openPage(browser, { hash });
  try {
    await waitResponses(s.page, 1);
    const v = (await state(s.page)).view;
    assert.equal(v.simulation.converged, true, v.simulation.status);
    assert.equal(v.simulation.strained_joints[0][0], 'knee');
    const fact = await s.page.$eval('#fact-motion', (el) => [el.textContent, el.className]);
    assert.ok(fact[0].includes("Strained motion (peak torque as a share of the joint's strength in the model: knee"), fact[0]);
    assert.equal(fact[1], 'bad');
    assert.deepEqual(s.consoleErrors, []);
  } finally { await s.close(); }
  const t = await openPage(browser);
  try {
    await waitResponses(t.page, 1);
    assert.deepEqual((await state(t.page)).view.simulation.strained_joints, []);
    const fact = await t.page.$eval('#fact-motion', (el) => [el.textContent, el.className]);
    assert.ok(!fact[0].includes('Strained'), fact[0]);
    assert.equal(fact[1], '');
  } finally { await t.close(); }
});
