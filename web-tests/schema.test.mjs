// The page's controls against the core's input schema (src/planner/schema.rs): every control is
// what the schema says, the page holds no range or default of its own, and a changed schema
// changes the control with no other edit.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';
import { launch, openPage } from './harness.mjs';

let browser;
before(async () => { browser = await launch(); });
after(async () => { await browser.close(); });

function cliSchema() {
  const bin = process.env.HIPSPINE_CLI || path.resolve('target/debug/hipspine');
  return JSON.parse(execFileSync(bin, ['schema', '--json'], { encoding: 'utf8' }));
}

// What the page shows for each schema field: its control's attributes, label and help.
const rendered = (page, schema) => page.evaluate((schema) => schema.fields.map((f) => {
  const el = document.getElementById(f.name);
  if (!el) return { name: f.name, missing: true };
  const label = document.querySelector(`label[for="${f.name}"]`);
  return {
    name: f.name,
    type: el.type,
    // an optional field (a radiograph) is empty, the value used then its placeholder
    min: Number(el.min), max: Number(el.max), step: Number(el.step), value: el.value === '' ? null : Number(el.value),
    placeholder: el.placeholder === '' ? null : Number(el.placeholder),
    label: label ? label.firstChild.textContent : null,
    help: document.getElementById(`help-${f.name}`)?.textContent ?? null,
    section: el.closest('.fields')?.dataset.section ?? null,
  };
}), schema);

function expected(schema, f) {
  const bounds = (g) => g.range.kind === 'closed' ? [g.range.min, g.range.max] : [g.range.min, bounds(schema.fields.find((h) => h.name === g.range.field))[1]];
  const [min, max] = bounds(f);
  return {
    name: f.name, type: f.control === 'range' ? 'range' : 'number', min, max, step: f.step,
    value: f.optional ? null : f.default, placeholder: f.optional ? f.default : null, label: f.label, help: f.help, section: f.section,
  };
}

test('every control, preset and fused level is the schema\'s, and the wasm schema is the CLI\'s', async () => {
  const s = await openPage(browser);
  try {
    const schema = cliSchema();
    const fromWasm = await s.page.evaluate(() => wasm_bindgen.input_schema());
    assert.deepEqual(fromWasm, schema, 'the page and the CLI were built from different schemas');
    assert.deepEqual(await rendered(s.page, schema), schema.fields.map((f) => expected(schema, f)));
    // the neck is below the head (0 < neck < head), not the 5–20 mm the page once had
    const neck = schema.fields.find((f) => f.name === 'neck_diameter_mm');
    assert.deepEqual(neck.range, { kind: 'below_field', min: 0, field: 'head_diameter_mm' });
    // every input of the controls panel is a schema field, a fused level or an activity: none has numbers of its own
    const inputs = await s.page.$$eval('#controls input', (els) => els.map((e) => (e.type === 'checkbox' ? `${e.name}:${e.value}` : e.id)));
    const activities = schema.activities.choices.map((c) => `activity:${c.name}`);
    assert.deepEqual(inputs.sort(), [...schema.fields.map((f) => f.name), ...schema.fusable_levels.map((l) => `fused:${l}`), ...activities].sort());
    const presets = await s.page.$$eval('.presets button', (bs) => bs.map((b) => [b.dataset.scenario, b.textContent]));
    assert.deepEqual(presets, schema.presets.map((p) => [p.name, p.label]));
  } finally { await s.close(); }
});

test('the HTML and the page script write no input range or default of their own', () => {
  const html = fs.readFileSync('www/index.html', 'utf8');
  // the only numeric input attributes are the instant scrubber's (0–100 % of the motion, a view control)
  const numeric = [...html.matchAll(/<input[^>]*>/g)].map((m) => m[0]).filter((t) => /\b(min|max|step|value)=/.test(t));
  assert.deepEqual(numeric, ['<input id="scrubber" type="range" min="0" max="100" step="1" value="0">']);
  const schema = cliSchema();
  // every script of the page (not only app.js): the panels build their controls from the schema too
  for (const file of fs.readdirSync('www').filter((n) => n.endsWith('.js'))) {
    const js = fs.readFileSync(`www/${file}`, 'utf8');
    for (const f of schema.fields) {
      // e.g. `$('head_diameter_mm').value = '28'` or `min: 22`: a field name beside one of its numbers
      const numbers = [f.default, ...(f.range.kind === 'closed' ? [f.range.min, f.range.max] : [])];
      for (const n of numbers) {
        const twin = new RegExp(`\\b${f.name}[^\\n]{0,40}[=:(,]\\s*'?${String(n).replace('.', '\\.')}\\b`);
        assert.doesNotMatch(js, twin, `www/${file} writes ${n} for ${f.name}`);
      }
    }
  }
  const js = fs.readFileSync('www/app.js', 'utf8');
  for (const literal of ['42°/23°', '0–50°', '30–50°', "= '100'", 'below 10°']) assert.ok(!js.includes(literal), `www/app.js has ${literal}`);
});

test('a changed range in the schema changes the page control, with no other edit', async () => {
  const s = await openPage(browser);
  try {
    const schema = cliSchema();
    const modified = structuredClone(schema);
    const head = modified.fields.find((f) => f.name === 'head_diameter_mm');
    head.range.max = 36;
    head.default = 32;
    head.label = 'Head (mm), test copy';
    await s.page.evaluate((sc) => window.hipspinePage.buildControls(sc), modified);
    const got = await rendered(s.page, modified);
    assert.deepEqual(got, modified.fields.map((f) => expected(modified, f)));
    const h = got.find((f) => f.name === 'head_diameter_mm');
    assert.deepEqual([h.max, h.value, h.label], [36, 32, 'Head (mm), test copy']);
    // the neck goes up to the head's top: it follows the head's range too
    assert.equal(got.find((f) => f.name === 'neck_diameter_mm').max, 36);
  } finally { await s.close(); }
});
