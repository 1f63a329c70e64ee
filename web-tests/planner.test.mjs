// The planner page in headless Chromium: results as data from the page, not only pixels.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';
import { launch, openPage, screenshot, setInput, download } from './harness.mjs';

let browser;
before(async () => { browser = await launch(); });
after(async () => { await browser.close(); });

const waitSolves = (page, n) => page.waitForFunction((k) => window.hipspinePage.solves >= k, n, { timeout: 120000 });
const waitResponses = (page, n) => page.waitForFunction((k) => (window.hipspinePage.responses || 0) >= k, n, { timeout: 120000 });
const view = (page) => page.evaluate(() => window.hipspinePage.view);
const responses = (page) => page.evaluate(() => window.hipspinePage.responses || 0);

function cli(args) {
  const bin = process.env.HIPSPINE_CLI || path.resolve('target/debug/hipspine');
  return JSON.parse(execFileSync(bin, [...args, '--json'], { encoding: 'utf8' }));
}

test('the page loads, solves in a worker and shows a recommendation', async () => {
  const s = await openPage(browser);
  try {
    await waitSolves(s.page, 1);
    const v = await view(s.page);
    assert.equal(v.simulation.converged, true, v.simulation.status);
    assert.ok(await s.page.evaluate(() => window.hipspinePage.progressSeen > 0), 'no progress (iterations) was shown during the solve');
    assert.match(await s.page.textContent('#rec-orientation'), /^\d+\.\d° \/ \d+\.\d°$/);
    assert.match(await s.page.textContent('#rec-aid'), /^-?\d+\.\d°$/);
    assert.ok(v.cup.recommended.min_aid_deg >= v.cup.clinical.min_aid_deg - 1e-9);
    // the stem either side of the one entered (the schema's default): more stem anteversion, less
    // cup anteversion; the fact names both and the stem entered
    const stem = cli(['schema']).fields.find((f) => f.name === 'stem_anteversion_deg').default;
    const [lo, hi] = v.cup.stem_alternatives;
    assert.ok(lo.stem_anteversion_deg < stem && hi.stem_anteversion_deg > stem && stem - lo.stem_anteversion_deg === hi.stem_anteversion_deg - stem, `${lo.stem_anteversion_deg} ${stem} ${hi.stem_anteversion_deg}`);
    assert.ok(lo.recommended_anteversion_deg > v.cup.recommended.anteversion_deg && hi.recommended_anteversion_deg < v.cup.recommended.anteversion_deg);
    const fact = await s.page.textContent('#fact-stem');
    assert.ok(fact.includes(`stem anteversion of ${lo.stem_anteversion_deg}° `) && fact.includes(` ${hi.stem_anteversion_deg}° `) && fact.includes(`(${stem}° entered`), fact);
    for (const series of [v.simulation.pelvic_tilt_deg, v.simulation.hip_flexion_deg, v.cup.recommended.aid_deg]) {
      assert.ok(series.every(Number.isFinite), 'a plotted series holds a non-finite value');
    }
    // Determinism across platforms: the page's cold wasm solve against the native CLI's, same inputs.
    const native = cli(['aid', '--scenario', 'normal', '--inclination', '42', '--anteversion', '23']);
    assert.equal(native.aid_deg.length, v.cup.clinical.aid_deg.length);
    const worst = Math.max(...native.aid_deg.map((a, i) => Math.abs(a - v.cup.clinical.aid_deg[i])));
    assert.ok(worst < 1e-6, `wasm and native AID differ by ${worst}° (tolerance 1e-6°)`);
    console.log(`# wasm vs native: largest AID difference ${worst.toExponential(2)}° over ${native.aid_deg.length} samples`);
    await screenshot(s.page, 'planner-normal');
    assert.deepEqual(s.consoleErrors, []);
  } finally { await s.close(); }
});

test('stiffness and fusion change the motion and the recommendation; a preset matches the CLI', async () => {
  const s = await openPage(browser);
  try {
    await waitSolves(s.page, 1);
    const normal = await view(s.page);
    let n = await s.page.evaluate(() => window.hipspinePage.solves);

    await setInput(s.page, '#stiffness_factor', 1.5);
    await waitSolves(s.page, n + 1);
    const stiff = await view(s.page);
    assert.notDeepEqual(stiff.simulation.hip_flexion_deg, normal.simulation.hip_flexion_deg);
    assert.notEqual(stiff.cup.recommended.anteversion_deg, normal.cup.recommended.anteversion_deg);
    const before = await s.page.$eval('#plot-hip-flexion', (c) => c.toDataURL());

    n = await s.page.evaluate(() => window.hipspinePage.solves);
    await s.page.check('input[name=fused][value="S1-L5"]');
    await waitSolves(s.page, n + 1);
    const fused = await view(s.page);
    assert.notDeepEqual(fused.simulation.lumbar_lordosis_deg, stiff.simulation.lumbar_lordosis_deg);
    assert.notEqual(await s.page.$eval('#plot-hip-flexion', (c) => c.toDataURL()), before, 'the hip plot did not redraw');
    assert.ok(await s.page.$eval('#disc-S1-L5', (d) => d.classList.contains('fused')));
    await screenshot(s.page, 'planner-stiff-fused');

    n = await s.page.evaluate(() => window.hipspinePage.solves);
    await s.page.click('button[data-scenario="fusion-S1-L5-L4"]');
    await waitSolves(s.page, n + 1);
    const warm = await view(s.page);
    assert.equal(warm.simulation.scenario, 'fusion-S1-L5-L4');
    // the preset was warm-started from the last slider's solution; "Re-solve cold" solves it from
    // scratch, as the CLI does, and then the two agree to 0.05° (the bound)
    n = await s.page.evaluate(() => window.hipspinePage.solves);
    await s.page.click('#solve-cold');
    await waitSolves(s.page, n + 1);
    const preset = await view(s.page);
    assert.equal(preset.simulation.warm_started, false);
    const fromCli = cli(['optimize-cup', '--scenario', 'fusion-S1-L5-L4']);
    const dAnt = Math.abs(preset.cup.recommended.anteversion_deg - fromCli.recommended_anteversion_deg);
    const dAid = Math.abs(preset.cup.recommended.min_aid_deg - fromCli.min_aid_deg);
    assert.ok(dAnt < 0.05 && dAid < 0.05, `cold page ${preset.cup.recommended.anteversion_deg}°/${preset.cup.recommended.min_aid_deg}° vs CLI ${fromCli.recommended_anteversion_deg}°/${fromCli.min_aid_deg}°`);
    assert.equal(preset.category.label, fromCli.category.replace(/ \(.*\)$/, ''));
    console.log(`# preset fusion-S1-L5-L4: warm-started page vs CLI anteversion ${Math.abs(warm.cup.recommended.anteversion_deg - fromCli.recommended_anteversion_deg).toFixed(4)}°, ` +
      `min AID ${Math.abs(warm.cup.recommended.min_aid_deg - fromCli.min_aid_deg).toFixed(4)}°; cold ${dAnt.toExponential(1)}°, ${dAid.toExponential(1)}°`);
    await screenshot(s.page, 'planner-preset-fusion');
    assert.deepEqual(s.consoleErrors, []);
  } finally { await s.close(); }
});

test('an out-of-range value is refused beside its control and the last result is kept', async () => {
  const s = await openPage(browser);
  try {
    await waitSolves(s.page, 1);
    const good = await view(s.page);
    // the ranges are the schema's (the CLI prints it): a changed range needs no edit here
    const schema = cli(['schema']);
    const range = (name) => schema.fields.find((f) => f.name === name).range;
    const height = range('height_cm');
    const r = await responses(s.page);
    await setInput(s.page, '#height_cm', height.max + 70);
    await waitResponses(s.page, r + 1);
    const err = await s.page.textContent('#err-height_cm');
    assert.match(err, /^Height \(cm\): /, 'the field is named as its label reads');
    assert.ok(err.includes(`${height.min} and ${height.max}`), err);
    assert.ok(err.includes(String(height.max + 70)), err);
    assert.equal(await s.page.isVisible('#err-height_cm'), true);
    assert.equal(await s.page.getAttribute('#height_cm', 'aria-invalid'), 'true');
    assert.deepEqual((await view(s.page)).cup.recommended, good.cup.recommended, 'the last good result was replaced');
    assert.ok(await s.page.$eval('#result-card', (c) => c.classList.contains('stale')));
    await screenshot(s.page, 'planner-error');

    const r2 = await responses(s.page);
    await setInput(s.page, '#height_cm', 176);
    await waitResponses(s.page, r2 + 1);
    assert.equal(await s.page.isVisible('#err-height_cm'), false);
    assert.equal(await s.page.$eval('#result-card', (c) => c.classList.contains('stale')), false);

    // the seat: out of range is named beside its control; a higher chair lowers the anteversion
    const before = await view(s.page);
    const knee = range('sitting_knee_deg');
    const seat = Number(await s.page.inputValue('#sitting_knee_deg'));
    const r3 = await responses(s.page);
    await setInput(s.page, '#sitting_knee_deg', knee.max + 10);
    await waitResponses(s.page, r3 + 1);
    const kneeErr = await s.page.textContent('#err-sitting_knee_deg');
    assert.ok(kneeErr.startsWith('Seat: knee angle seated (°)') && kneeErr.includes(`${knee.min} and ${knee.max}`), kneeErr);
    const r4 = await responses(s.page);
    await setInput(s.page, '#sitting_knee_deg', 90);
    await waitResponses(s.page, r4 + 1);
    assert.equal(await s.page.isVisible('#err-sitting_knee_deg'), false);
    const higher = await view(s.page);
    // by how much: as tests/planner.rs checks it natively, the cup follows the peak hip flexion
    // by the implant's own 0.35–0.55° per degree (not a copy of the solve's difference)
    const peakDrop = before.simulation.peak_hip_flexion_deg - higher.simulation.peak_hip_flexion_deg;
    const cupDrop = before.cup.recommended.anteversion_deg - higher.cup.recommended.anteversion_deg;
    assert.ok(seat > 90 && peakDrop > 0.8 * (seat - 90) && cupDrop / peakDrop >= 0.35 && cupDrop / peakDrop <= 0.55,
      `seat ${seat}° → 90°: peak −${peakDrop}°, cup −${cupDrop}°`);
  } finally { await s.close(); }
});

test('the map click sets the manual cup; keyboard moves the slider; the URL fragment reopens the plan', async () => {
  const s = await openPage(browser, { hash: '#stiffness_factor=1.5&fused=S1-L5&cup_anteversion_deg=20' });
  try {
    await waitSolves(s.page, 1);
    let v = await view(s.page);
    assert.equal(await s.page.inputValue('#stiffness_factor'), '1.5');
    assert.equal(await s.page.isChecked('input[name=fused][value="S1-L5"]'), true);
    assert.equal(v.cup.manual.anteversion_deg, 20);
    // the link has no seat: it was made when the knee was fixed (at 100°, tests/planner.rs says
    // where that is recorded), and reopens so
    assert.equal(await s.page.inputValue('#sitting_knee_deg'), String(cli(['schema']).legacy_sitting_knee_deg));

    let r = await responses(s.page);
    const box = await s.page.locator('#plot-map').boundingBox();
    await s.page.locator('#plot-map').click({ position: { x: box.width * 0.5, y: box.height * 0.4 } });
    await waitResponses(s.page, r + 1);
    v = await view(s.page);
    assert.notEqual(v.cup.manual.anteversion_deg, 20, 'the click did not change the manual orientation');
    assert.equal(Number(await s.page.inputValue('#cup_anteversion_deg')), v.cup.manual.anteversion_deg);
    assert.match(await s.page.evaluate(() => location.hash), /cup_anteversion_deg=/);

    r = await responses(s.page);
    await s.page.focus('#stiffness_factor');
    await s.page.keyboard.press('ArrowRight');
    await waitResponses(s.page, r + 1);
    assert.equal(await s.page.inputValue('#stiffness_factor'), '1.55');
    assert.match(await s.page.evaluate(() => location.hash), /stiffness_factor=1.55/);
  } finally { await s.close(); }
});

test('exports: JSON, CSV and PNG files are valid; the print view has the plots', async () => {
  const s = await openPage(browser);
  try {
    await waitSolves(s.page, 1);
    // Each export waits for ITS file by name: the PNG export downloads one file per plot, and a
    // later wait must not receive one of those.
    const grab = (selector, name) => download(s.page, selector, name);
    const json = JSON.parse((await grab('#export-json', 'hipspine-plan.json')).toString('utf8'));
    assert.ok(json.inputs && json.simulation && json.cup && json.category);
    const csv = (await grab('#export-csv', 'hipspine-trajectories.csv')).toString('utf8').trim().split('\n');
    assert.ok(csv.length > 10);
    const cols = csv[0].split(',').length;
    assert.ok(csv.every((l) => l.split(',').length === cols));
    assert.ok(csv.slice(1).every((l) => l.split(',').every((x) => Number.isFinite(Number(x)))));
    // the PNG export: every plot's file, whatever order their encoders finish in
    const pngNames = ['pelvic-tilt', 'lumbar-lordosis', 'hip-flexion', 'aid', 'map', 'stick', 'fsu-canvas'].map((n) => `hipspine-${n}.png`);
    const pngs = new Map();
    const allPngs = new Promise((resolve) => {
      const on = (d) => {
        if (pngNames.includes(d.suggestedFilename())) pngs.set(d.suggestedFilename(), d);
        if (pngs.size === pngNames.length) { s.page.off('download', on); resolve(); }
      };
      s.page.on('download', on);
    });
    await s.page.click('#export-png');
    await allPngs;
    for (const [name, d] of pngs) {
      const png = fs.readFileSync(await d.path());
      assert.equal(png.subarray(1, 4).toString('ascii'), 'PNG', name);
    }
    await s.page.emulateMedia({ media: 'print' });
    assert.equal(await s.page.isVisible('#controls'), false);
    assert.equal(await s.page.isVisible('#plot-aid'), true);
    // the printout names what it was computed from, as the controls do not print
    assert.equal(await s.page.isVisible('#print-inputs'), true);
    assert.match(await s.page.textContent('#print-inputs-text'), /Patient: Height \(cm\) 176, Body mass \(kg\) 61\.62\. Spine: Spinal stiffness factor 1, Fused levels none\..*Head diameter \(mm\) 28/);
    await s.page.emulateMedia({ media: 'screen' });
    assert.equal(await s.page.isVisible('#print-inputs'), false);
    // a refused input does not relabel the exported result: its inputs are the result's own
    const r = await responses(s.page);
    await setInput(s.page, '#height_cm', 999);
    await waitResponses(s.page, r + 1);
    const kept = JSON.parse((await grab('#export-json', 'hipspine-plan.json')).toString('utf8'));
    assert.equal(kept.inputs.patient.height_cm, 176);
    assert.match(await s.page.textContent('#print-inputs-text'), /Height \(cm\) 176,/);
    await screenshot(s.page, 'planner-print');
  } finally { await s.close(); }
});

test('a link with a value the page cannot use says so, and keeps saying so after the first result', async () => {
  const s = await openPage(browser, { hash: '#stiffness_factor=abc&fused=XX-L9,S1-L5' });
  try {
    await waitSolves(s.page, 1);
    const v = await view(s.page);
    assert.equal(v.simulation.converged, true);
    // not silently planned as some other spine: named, with the value used instead
    const stiff = await s.page.textContent('#err-stiffness_factor');
    const k = cli(['schema']).fields.find((f) => f.name === 'stiffness_factor');
    assert.ok(stiff.includes(`Spinal stiffness factor: the link's value \`abc\` is not a number between ${k.range.min} and ${k.range.max}; the default (${k.default}) is planned instead`), stiff);
    assert.match(await s.page.textContent('#err-fused'), /XX-L9 is unknown and ignored/);
    assert.equal(await s.page.isVisible('#err-fused'), true);
    assert.match(await s.page.textContent('#status'), /link had a value that could not be used/);
    // the user's next input clears the link's messages
    const n = await s.page.evaluate(() => window.hipspinePage.solves);
    await s.page.click('button[data-scenario="stiff"]');
    await waitSolves(s.page, n + 1);
    assert.equal(await s.page.isVisible('#err-stiffness_factor'), false);
    assert.equal(await s.page.isVisible('#err-fused'), false);
  } finally { await s.close(); }
});

test('when every orientation impinges the card says there is no safe cup instead of recommending one', async () => {
  const s = await openPage(browser);
  try {
    await waitSolves(s.page, 1);
    assert.equal(await s.page.isVisible('#rec-warning'), false);
    assert.match(await s.page.textContent('#category-text'), /^N: normal/);
    // the optimum balances the two rim contacts: both are named
    assert.match(await s.page.textContent('#rec-when'), /^anterior at \d+ % and posterior at \d+ % of the motion, balanced \(\d+\.\d° and \d+\.\d°\)$/);
    let r = await responses(s.page);
    await setInput(s.page, '#head_diameter_mm', 22);
    await waitResponses(s.page, r + 1);
    r = await responses(s.page);
    await setInput(s.page, '#neck_diameter_mm', 20);
    await waitResponses(s.page, r + 1);
    const v = await view(s.page);
    assert.ok(v.cup.recommended.min_aid_deg <= 0, `expected impingement, got ${v.cup.recommended.min_aid_deg}`);
    // an implant change re-analyses the same motion: no solve time to report
    assert.match(await s.page.textContent('#fact-solver'), /the motion reused from the last solve/);
    // the optimiser takes the top of the allowed inclination, and says why
    assert.match(await s.page.textContent('#rec-notes'), /top of the range you allow \(45°\)/);
    assert.equal(await s.page.isVisible('#rec-warning'), true);
    assert.match(await s.page.textContent('#rec-warning'), /No cup orientation in the searched range \(inclination 40–45°, anteversion 0–50°\) avoids impingement/);
    assert.match(await s.page.textContent('#rec-label'), /least-impinging cup.*still impinges/);
    // every sentence on the card is the core's (view.answer), placed as it came
    assert.equal(await s.page.textContent('#rec-warning'), v.answer.warning);
    assert.equal(await s.page.textContent('#category-text'), v.answer.category_text);
    for (const f of v.answer.facts) assert.equal(await s.page.textContent(`#fact-${f.id}`), f.text, f.id);
    // a reversed inclination range is the pair's fault, named under the pair
    r = await responses(s.page);
    await setInput(s.page, '#inclination_min_deg', 46);
    await waitResponses(s.page, r + 1);
    assert.equal(await s.page.isVisible('#err-inclination_range'), true);
    assert.match(await s.page.textContent('#err-inclination_range'), /from \(46°\) must not be above to \(45°\)/);
    assert.equal(await s.page.isVisible('#err-inclination_max_deg'), false);
  } finally { await s.close(); }
});

test('no request leaves 127.0.0.1 during a session, and the layout fits a tablet', async () => {
  const s = await openPage(browser, { viewport: { width: 820, height: 1180 } });
  try {
    await waitSolves(s.page, 1);
    let n = await s.page.evaluate(() => window.hipspinePage.solves);
    await s.page.click('button[data-scenario="stiff"]');
    await waitSolves(s.page, n + 1);
    const origin = new URL(s.base).origin;
    const foreign = s.requests.filter((u) => !u.startsWith(origin + '/') && !u.startsWith('blob:') && !u.startsWith('data:'));
    assert.deepEqual(foreign, []);
    const overflow = await s.page.evaluate(() => document.documentElement.scrollWidth - window.innerWidth);
    assert.ok(overflow <= 1, `the page is ${overflow}px wider than a tablet`);
    await screenshot(s.page, 'planner-tablet');
  } finally { await s.close(); }
});

test('the single-file build works from a file:// URL with no server', async () => {
  const file = path.resolve('dist/hipspine-planner.html');
  assert.ok(fs.existsSync(file), 'run scripts/build-dist.mjs first');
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
    const v = await page.evaluate(() => window.hipspinePage.view);
    assert.equal(v.simulation.converged, true);
    assert.deepEqual(requests.filter((u) => !u.startsWith('file://') && !u.startsWith('blob:') && !u.startsWith('data:')), []);
    assert.deepEqual(errors, []);
    await screenshot(page, 'single-file');
  } finally { await context.close(); }
});

test('a panic in the solver becomes a readable error, and the page recovers on the next input', async () => {
  const s = await openPage(browser);
  try {
    await waitSolves(s.page, 1);
    const r = await responses(s.page);
    await s.page.evaluate(() => { window.hipspinePage.debugPanicNext = true; });
    await setInput(s.page, '#cup_anteversion_deg', 24);
    await waitResponses(s.page, r + 1);
    assert.match(await s.page.textContent('#status'), /internal error in the solver.*restarted/);
    const n = await s.page.evaluate(() => window.hipspinePage.solves);
    await setInput(s.page, '#cup_anteversion_deg', 25);
    await waitSolves(s.page, n + 1);
    const v = await view(s.page);
    assert.equal(v.cup.manual.anteversion_deg, 25);
    assert.equal(v.simulation.converged, true);
  } finally { await s.close(); }
});

test('determinism across platforms: the whole Table 10 in wasm equals the native CLI\'s within 1e-9°', async () => {
  const s = await openPage(browser);
  try {
    const wasmRows = await s.page.evaluate(() => wasm_bindgen.table10_rows()); // a test-exports build
    const bin = process.env.HIPSPINE_CLI || path.resolve('target/debug/hipspine');
    // table10_rows solves the core's default settings, the paper's mesh: the CLI's `--mesh paper`
    const nativeRows = JSON.parse(execFileSync(bin, ['table10', '--mesh', 'paper', '--json'], { encoding: 'utf8' }));
    assert.equal(wasmRows.length, nativeRows.length);
    let worst = 0;
    nativeRows.forEach((row, i) => {
      for (const [key, want] of Object.entries(row)) {
        const got = wasmRows[i][key];
        if (typeof want === 'number') {
          worst = Math.max(worst, Math.abs(got - want));
          assert.ok(Math.abs(got - want) <= 1e-9, `${row.scenario} ${key}: wasm ${got}, native ${want}`);
        } else {
          assert.deepEqual(got, want, `${row.scenario} ${key}`);
        }
      }
    });
    console.log(`# Table 10 wasm vs native: largest difference ${worst.toExponential(2)} over ${nativeRows.length} rows`);
  } finally { await s.close(); }
});
