// The mesh choice (www/mesh.js, src/planner/schema_mesh.rs) in headless Chromium: a select in the
// "advanced" section built from the schema; the page plans the converged mesh (the default) first;
// choosing "paper" re-plans with the paper's transcription and lowers the peak hip flexion the card
// shows; the link carries `mesh=paper` and a page opened from it plans the paper's mesh again.
// Every wait is on the page's own state.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { launch, openPage } from './harness.mjs';

let browser;
before(async () => { browser = await launch(); });
after(async () => { await browser.close(); });

// Waits for a drawn plan of mesh `mesh` and returns its simulation and the card's motion line.
async function planOf(page, mesh) {
  await page.waitForFunction((m) => {
    const v = window.hipspinePage.view;
    return v && v.simulation.mesh === m && !window.hipspinePage.stale;
  }, mesh, { timeout: 600000 });
  return page.evaluate(() => ({ sim: window.hipspinePage.view.simulation, shown: document.getElementById('fact-motion').textContent }));
}

const shownPeak = (text) => Number(/peak hip flexion (-?[\d.]+)°/.exec(text)[1]);

test('the select is the schema\'s; the default is converged; choosing paper lowers the peak hip flexion shown; the link round-trips', async () => {
  const s = await openPage(browser);
  let link;
  try {
    const schema = await s.page.evaluate(() => wasm_bindgen.input_schema().mesh);
    assert.equal(schema.default, 'converged');
    const options = await s.page.$$eval(`#${schema.name} option`, (os) => os.map((o) => [o.value, o.textContent]));
    assert.deepEqual(options, schema.options.map((o) => [o.name, o.label]));
    assert.equal(await s.page.$eval(`#${schema.name}`, (e) => e.closest('.fields').dataset.section), schema.section);
    assert.equal(await s.page.$eval(`#${schema.name}`, (e) => e.value), schema.default);
    const conv = await planOf(s.page, 'converged');
    assert.equal(conv.sim.converged, true, conv.sim.message);
    assert.ok(!s.page.url().includes('mesh='), 'the default mesh is not written into the link');
    await s.page.$eval(`#${schema.name}`, (e) => { e.value = 'paper'; e.dispatchEvent(new Event('change', { bubbles: true })); });
    const paper = await planOf(s.page, 'paper');
    assert.equal(paper.sim.converged, true, paper.sim.message);
    assert.ok(conv.sim.peak_hip_flexion_deg - paper.sim.peak_hip_flexion_deg > 3,
      `paper ${paper.sim.peak_hip_flexion_deg}°, converged ${conv.sim.peak_hip_flexion_deg}°`);
    assert.ok(shownPeak(conv.shown) - shownPeak(paper.shown) > 3, `${paper.shown} → ${conv.shown}`);
    link = s.page.url();
    assert.ok(new URL(link).hash.includes('mesh=paper'), link);
    assert.deepEqual(s.consoleErrors, []);
  } finally { await s.close(); }
  // a page opened from the link plans the paper's mesh
  const r = await openPage(browser, { hash: new URL(link).hash });
  try {
    assert.equal(await r.page.$eval('#mesh', (e) => e.value), 'paper');
    const again = await planOf(r.page, 'paper');
    assert.equal(again.sim.converged, true);
    assert.deepEqual(r.consoleErrors, []);
  } finally { await r.close(); }
});

test('a link with an unknown mesh names it under the control and plans the default', async () => {
  const s = await openPage(browser, { hash: '#mesh=fine' });
  try {
    await planOf(s.page, 'converged');
    assert.equal(await s.page.$eval('#mesh', (e) => e.value), 'converged');
    const err = await s.page.$eval('#err-mesh', (e) => (e.hidden ? '' : e.textContent));
    assert.match(err, /fine/);
    assert.match(err, /paper, converged/);
  } finally { await s.close(); }
});
