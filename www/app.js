// The page: reads the controls, sends them to the solver worker, draws what comes back.
// No model code lives here: the worker runs the wasm planner; plots are drawn by the wasm module
// (plotters on canvas) on this thread.
'use strict';

const $ = (id) => document.getElementById(id);
// The core's input schema (wasm input_schema(), src/planner/schema.rs): every field's name, path
// in the request, section, label, unit, range, default, step and help; the presets and the
// reference constants. Nothing numeric about an input is written in this file or in the HTML.
let SCHEMA = null;
let PRESETS = {};

// State the page tests read (data, not pixels).
const page = { ready: false, fsu: null, view: null, lastGood: null, lastGoodRequest: null, stale: false, error: null, solves: 0, timings: [], fragmentErrors: [] };
window.hipspinePage = page;
// for the page tests: the controls as a given schema builds them
page.buildControls = (schema) => buildControls(schema);

// ---------------------------------------------------------------- inputs

function readRequest() {
  const request = {};
  for (const f of SCHEMA.fields) {
    const raw = $(f.name).value;
    // an empty optional field is absent; an empty required one is NaN, refused by name in Rust
    const v = raw === '' ? (f.optional ? null : NaN) : Number(raw);
    let obj = request;
    for (const key of f.path.split('.')) obj = (obj[key] = obj[key] || {});
    obj[f.name] = v;
  }
  request.spine = request.spine || {};
  request.spine.fused = [...document.querySelectorAll('input[name=fused]:checked')].map((c) => c.value);
  if (window.requestExtras) window.requestExtras(request); // www/mesh.js: the choices that are not numbers
  return request;
}

// ---------------------------------------------------------------- controls from the schema

// Builds (or re-configures) every control from `schema`: a row with label and input per field in
// its section, its error line and its help; the fused-level checkboxes; the preset buttons.
function buildControls(schema) {
  SCHEMA = schema;
  PRESETS = Object.fromEntries(schema.presets.map((p) => [p.name, p]));
  for (const f of schema.fields) {
    let input = $(f.name);
    if (!input) {
      const box = document.querySelector(`.fields[data-section="${f.section}"]`);
      if (!box) throw new Error(`no section "${f.section}" on the page for the input ${f.name}`);
      const label = document.createElement('label');
      label.htmlFor = f.name;
      label.append(document.createTextNode('')); // the label's text, set below
      input = document.createElement('input');
      input.id = f.name;
      input.setAttribute('aria-describedby', `help-${f.name} err-${f.name}`);
      if (f.control === 'range') {
        input.type = 'range';
        const out = document.createElement('output');
        out.id = `${f.name}-value`;
        out.htmlFor = f.name;
        label.append(' ', out);
        box.append(label, input);
      } else {
        input.type = 'number';
        const row = document.createElement('div');
        row.className = 'row';
        row.append(label, input);
        box.append(row);
      }
      box.append(...fieldMessages(f.name));
    }
    const label = document.querySelector(`label[for="${f.name}"]`);
    label.firstChild.textContent = f.label;
    const [min, max] = fieldBounds(schema, f);
    input.min = String(min);
    input.max = String(max);
    input.step = String(f.step);
    // an optional field (a radiograph) starts empty, "not measured"; the value used then is grey
    input.value = f.optional ? '' : String(f.default);
    input.defaultValue = input.value;
    input.placeholder = f.optional ? String(f.default) : '';
    $(`help-${f.name}`).textContent = f.help;
    $(`help-${f.name}`).hidden = !f.help;
  }
  const toggles = $('fusion-toggles');
  for (const old of toggles.querySelectorAll('label.check')) old.remove();
  for (const level of schema.fusable_levels) {
    const label = document.createElement('label');
    label.className = 'check';
    const box = document.createElement('input');
    box.type = 'checkbox';
    box.name = 'fused';
    box.value = level;
    const sacrum = level.startsWith('S1') ? ' (sacrum)' : '';
    label.append(box, ` ${level.replace('-', '–')}${sacrum}`);
    toggles.append(label);
  }
  $('presets').replaceChildren(...schema.presets.map((p) => {
    const b = document.createElement('button');
    b.type = 'button';
    b.dataset.scenario = p.name;
    b.textContent = p.label;
    return b;
  }));
  if (window.onControlsBuilt) window.onControlsBuilt(schema); // www/mesh.js builds its select
}

// [min, max] of a field's control: a field below another one (the neck below the head) may go
// up to that one's top.
function fieldBounds(schema, f) {
  if (f.range.kind === 'closed') return [f.range.min, f.range.max];
  const other = schema.fields.find((g) => g.name === f.range.field);
  return [f.range.min, fieldBounds(schema, other)[1]];
}

// The plan's inputs live in the URL fragment (after '#'), which browsers never send to a server.
function writeFragment() {
  const p = new URLSearchParams();
  for (const f of SCHEMA.fields) if (!(f.optional && $(f.name).value === '')) p.set(f.name, $(f.name).value);
  p.set('fused', [...document.querySelectorAll('input[name=fused]:checked')].map((c) => c.value).join(','));
  if (window.fragmentExtras) for (const [k, v] of window.fragmentExtras()) p.set(k, v); // www/activities.js
  history.replaceState(null, '', '#' + p.toString());
}

// The two paragraphs under an input `name`: its error (`err-name`, an alert, hidden until there
// is one) and its help (`help-name`). Also used by www/mesh.js.
function fieldMessages(name) {
  const err = document.createElement('p');
  err.id = `err-${name}`;
  err.className = 'error';
  err.setAttribute('role', 'alert');
  err.hidden = true;
  const help = document.createElement('p');
  help.id = `help-${name}`;
  help.className = 'help';
  return [err, help];
}

function readFragment() {
  if (!location.hash || location.hash.length < 2) return;
  const p = new URLSearchParams(location.hash.slice(1));
  for (const f of SCHEMA.fields) {
    if (!p.has(f.name)) continue;
    const raw = p.get(f.name);
    if (f.control !== 'range') { $(f.name).value = raw; continue; } // validated in Rust; a bad value shows its error
    // A range slider would silently clamp or replace a bad value: refuse it by name instead.
    const v = Number(raw);
    const [min, max] = fieldBounds(SCHEMA, f);
    if (raw.trim() !== '' && Number.isFinite(v) && v >= min && v <= max) {
      $(f.name).value = raw;
    } else {
      $(f.name).value = String(f.default);
      page.fragmentErrors.push(`\`${f.name}\`: the link's value \`${raw}\` is not a number between ${min} and ${max}; the default (${f.default}) is planned instead`);
    }
  }
  // A link made before the seat was an input was computed with the legacy seat.
  if (!p.has('sitting_knee_deg')) $('sitting_knee_deg').value = String(SCHEMA.legacy_sitting_knee_deg);
  if (p.has('fused')) {
    const want = p.get('fused').split(',').filter(Boolean);
    const known = [...document.querySelectorAll('input[name=fused]')].map((c) => c.value);
    for (const c of document.querySelectorAll('input[name=fused]')) c.checked = want.includes(c.value);
    const unknown = want.filter((w) => !known.includes(w));
    if (unknown.length) page.fragmentErrors.push(`\`fused\`: the link's level ${unknown.join(', ')} is unknown and ignored; the levels are ${known.join(', ')}`);
  }
}

function applyPreset(name) {
  const p = PRESETS[name];
  $('stiffness_factor').value = p.stiffness_factor;
  for (const c of document.querySelectorAll('input[name=fused]')) c.checked = p.fused.includes(c.value);
  onInputsChanged();
}

function markPreset() {
  const req = readRequest();
  for (const b of document.querySelectorAll('.presets button')) {
    const p = PRESETS[b.dataset.scenario];
    const same = Math.abs(p.stiffness_factor - req.spine.stiffness_factor) < 1e-9 &&
      p.fused.length === req.spine.fused.length && p.fused.every((f) => req.spine.fused.includes(f));
    b.classList.toggle('active', same);
    b.setAttribute('aria-pressed', String(same));
  }
  for (const c of document.querySelectorAll('input[name=fused]')) {
    const disc = $('disc-' + c.value);
    if (disc) disc.classList.toggle('fused', c.checked);
  }
}

// ---------------------------------------------------------------- errors and status

function setStatus(text, kind = '') {
  const s = $('status');
  s.textContent = text;
  s.className = 'status' + (kind ? ' ' + kind : '');
}

// Clears the messages of the last request; a bad value in a link stays named until the user
// changes an input.
function clearErrors() {
  for (const el of document.querySelectorAll('.error')) { el.textContent = ''; el.hidden = true; }
  for (const el of document.querySelectorAll('[aria-invalid]')) el.removeAttribute('aria-invalid');
  for (const e of page.fragmentErrors) showError(e);
}

// The label a clinician reads for a field id ("Neck diameter (mm)" for neck_diameter_mm).
function fieldLabel(id) {
  if (id === 'fused') return $('fusion-title').textContent.trim();
  for (const f of SCHEMA ? SCHEMA.fields : []) {
    if (f.name === id) return f.label;
    if (f.rule && f.rule.error_field === id) return f.rule.label;
  }
  return null;
}

// Rust names fields by their ids and prints an empty field as NaN: say it in the page's words.
function humanize(message) {
  return message
    .replace(/`([a-z_]+)`/g, (all, id) => fieldLabel(id) || all)
    .replace(/\b([a-z]+(?:_[a-z]+)+)\b/g, (all, id) => { const l = fieldLabel(id); return l ? l.toLowerCase() : all; })
    .replace(/got NaN\b/g, 'got an empty or non-numeric value')
    .replace(/\s?\bdeg\b/g, '°')
    .replace(/([^.\s])\s*$/, '$1.');
}

// Rust errors read "`field`: message"; show them beside the control that owns the field.
function showError(message) {
  const m = /^`([^`]+)`: (.*)$/s.exec(message);
  const field = m ? m[1].replace(/\[\d+\]$/, '').replace(/^fused_levels$/, 'fused') : null;
  const target = field && $('err-' + field);
  if (target) {
    target.textContent = humanize(message);
    target.hidden = false;
    const input = $(field);
    if (input) input.setAttribute('aria-invalid', 'true');
  }
  page.error = message;
  return target ? field : null;
}

// ---------------------------------------------------------------- the worker

let worker = null;
let busy = false;
let pending = null;
let nextId = 1;
let inFlight = null;
let pendingCold = false;
let pendingAt = 0; // when the pending request was made (the latency's start)

function startWorker() {
  if (window.HIPSPINE_WORKER_SOURCE) {
    const url = URL.createObjectURL(new Blob([window.HIPSPINE_WORKER_SOURCE], { type: 'text/javascript' }));
    worker = new Worker(url);
    worker.postMessage({ kind: 'init', wasm: window.HIPSPINE_WASM });
  } else {
    worker = new Worker('worker.js');
    worker.postMessage({ kind: 'init', wasm: null });
  }
  worker.onmessage = (ev) => onWorkerMessage(ev.data);
  worker.onerror = (ev) => {
    setStatus('The solver stopped unexpectedly (' + (ev.message || 'worker error') + '); restarting it.', 'bad');
    ev.preventDefault();
    worker.terminate();
    busy = false;
    startWorker();
    if (inFlight) { pending = pending || inFlight.request; }
    pump();
  };
}

// `cold`: forget the session first (a cold solve, the same as the CLI's; "Re-solve cold").
function requestSolve(request, cold = false) {
  if (window.onSolveRequested) window.onSolveRequested(request, cold); // www/activities.js
  pending = request; // a newer request supersedes any not yet sent
  pendingAt = performance.now();
  pendingCold = pendingCold || cold;
  pump();
}

function pump() {
  if (busy || !pending || !worker) return;
  const request = pending;
  pending = null;
  busy = true;
  page.busy = true;
  inFlight = { id: nextId++, request, requestedAt: pendingAt, sentAt: performance.now(), sentAtAbs: performance.timeOrigin + performance.now() };
  if (page.debugPanicNext === true) {
    // the page tests' deliberate panic (a build with test exports only), in place of this plan
    worker.postMessage({ kind: 'panic', id: inFlight.id });
  } else {
    // page.warmReference = false (the latency benchmark's side-by-side) solves each new
    // normal-spine reference cold, as before; otherwise warm (the default)
    worker.postMessage({ kind: 'plan', id: inFlight.id, request, cold: pendingCold, warmReference: page.warmReference !== false });
  }
  page.debugPanicNext = false;
  pendingCold = false;
}

function onWorkerMessage(msg) {
  if (msg.kind === 'ready') { return; }
  // the placement panel's answers (www/placement.js) are not plan responses
  if (msg.kind === 'placement' || msg.kind === 'placement-error') {
    if (msg.ms != null) (page.placementWorkerMs = page.placementWorkerMs || []).push(msg.ms); // its time in the worker
    if (window.onPlacementMessage) window.onPlacementMessage(msg);
    return;
  }
  if (!['progress', 'result', 'error'].includes(msg.kind)) return; // (worker.js lists its messages)
  if (msg.kind === 'progress') {
    page.progressSeen = (page.progressSeen || 0) + 1;
    setStatus(`Solving the sit-to-stand… iteration ${msg.iteration}`);
    return;
  }
  const started = inFlight ? inFlight.sentAt : performance.now();
  busy = false;
  page.busy = pending !== null;
  if (msg.memoryBytes) page.workerMemoryBytes = msg.memoryBytes;
  page.responses = (page.responses || 0) + 1;
  if (msg.kind === 'result') {
    const receivedAt = performance.timeOrigin + performance.now();
    const sim = msg.view.simulation;
    page.timings.push(performance.now() - started);
    renderTimes = {};
    if (sim.converged || !page.lastGood) {
      page.solves += 1;
      page.view = msg.view;
      if (sim.converged) { page.lastGood = msg.view; page.lastGoodRequest = inFlight ? inFlight.request : null; }
      page.error = null;
      clearErrors();
      render(msg.view);
    }
    if (sim.converged) {
      page.stale = false;
      const linkNote = page.fragmentErrors.length ? ' The link had a value that could not be used: see the message under its control.' : '';
      setStatus(`Done: ${sim.reused_motion ? 'cup re-analysed on the same motion' : `solved in ${sim.iterations} iterations, ${sim.solve_ms.toFixed(0)} ms${sim.warm_started ? ' (warm start)' : ''}`}.${linkNote}`, linkNote ? 'bad' : '');
    } else {
      // A solve that did not converge never replaces a good result: keep the last one, marked stale.
      page.stale = true;
      page.unconverged = (page.unconverged || 0) + 1;
      const kept = page.lastGood ? ' The last good result is kept (marked stale).' : ' The plots show its last iterate: do not use them for planning.';
      setStatus(`The motion solve did not converge (${sim.status}): ${sim.message}.${kept}`, 'bad');
    }
    $('result-card').classList.toggle('stale', !sim.converged);
    // where this plan's time went (web-tests/bench-page.mjs prints it): the wait before the
    // worker took it, the core's parts, the conversion and transfer, and this thread's drawing
    const t = msg.timings;
    if (t && inFlight) {
      page.breakdowns = page.breakdowns || [];
      page.breakdowns.push(Object.assign({}, t, {
        wait_ms: t.started_at - inFlight.sentAtAbs,
        transfer_ms: receivedAt - t.posted_at,
        render: renderTimes,
        page_ms: performance.now() - (receivedAt - performance.timeOrigin),
        round_trip_ms: performance.now() - started,
        // the edit (the input's event) -> this plan drawn, what the user waits
        latency_ms: performance.now() - inFlight.requestedAt,
      }));
    }
  } else if (msg.kind === 'error') {
    if (msg.fatal) { worker.terminate(); startWorker(); }
    page.stale = true;
    page.errorsSeen = (page.errorsSeen || 0) + 1;
    clearErrors();
    const field = showError(msg.message);
    if (window.onPlanRefused) window.onPlanRefused(msg.message, field); // www/radiographs.js
    setStatus((field ? 'Input not accepted: ' : 'Error: ') + humanize(msg.message) + (page.lastGood ? ' The last good result is kept (marked stale).' : ''), 'bad');
    $('result-card').classList.toggle('stale', !!page.lastGood);
  }
  pump();
}

// ---------------------------------------------------------------- drawing

function fmt(x, d = 1) { return Number.isFinite(x) ? x.toFixed(d) : '—'; }

function drawPlot(fn, canvasId, spec) {
  try { return fn($(canvasId), spec); } catch (e) { showError(String(e.message || e)); return null; }
}

let mapLayout = null;

// The drawing time of each part of the last render (ms), for the latency benchmark.
let renderTimes = {};
function timed(name, fn) {
  const t0 = performance.now();
  const out = fn();
  renderTimes[name] = (renderTimes[name] || 0) + performance.now() - t0;
  return out;
}

function render(view) {
  const cursor = Number($('scrubber').value);
  const withCursor = (spec) => Object.assign({}, spec, { cursor_percent: cursor });
  timed('time_series', () => {
    drawPlot(wasm_bindgen.draw_time_series, 'plot-pelvic-tilt', withCursor(view.plots.pelvic_tilt));
    drawPlot(wasm_bindgen.draw_time_series, 'plot-lumbar-lordosis', withCursor(view.plots.lumbar_lordosis));
    drawPlot(wasm_bindgen.draw_time_series, 'plot-hip-flexion', withCursor(view.plots.hip_flexion));
    drawPlot(wasm_bindgen.draw_time_series, 'plot-aid', withCursor(view.plots.aid));
  });
  timed('map', () => { mapLayout = drawPlot(wasm_bindgen.draw_aid_map, 'plot-map', view.plots.map); });
  timed('stick', () => drawStick(view, cursor));
  timed('card', () => fillCard(view));
  timed('placement', () => { if (window.onPlanRendered) window.onPlanRendered(view, inFlight ? inFlight.request : null); });
  timed('radiographs', () => { if (window.onRadiographsRendered) window.onRadiographsRendered(view); }); // www/radiographs.js
  timed('inputs_text', () => { $('print-inputs-text').textContent = inputsText(view === page.lastGood ? page.lastGoodRequest : null); });
}

function frameIndex(view, percent) {
  const pm = view.simulation.percent_motion;
  let best = 0;
  for (let i = 1; i < pm.length; i++) if (Math.abs(pm[i] - percent) < Math.abs(pm[best] - percent)) best = i;
  return best;
}

function drawStick(view, percent) {
  const k = frameIndex(view, percent);
  const critical = frameIndex(view, view.cup.recommended.critical_percent) === k;
  const spec = Object.assign({}, view.frames.template, {
    points: view.frames.points[k],
    critical,
    title: `${fmt(view.simulation.percent_motion[k], 0)} % of the motion`,
  });
  drawPlot(wasm_bindgen.draw_stick_figure, 'plot-stick', spec);
  $('scrubber-value').textContent = `${fmt(view.simulation.percent_motion[k], 0)} %`;
}

// The card and the facts: every sentence comes from the core (`view.answer`, src/planner/answer.rs);
// the page only places them.
function fillCard(view) {
  const a = view.answer;
  const r = view.cup.recommended;
  $('rec-orientation').textContent = a.orientation;
  $('rec-aid').textContent = a.min_aid;
  $('rec-aid').classList.toggle('bad', r.min_aid_deg <= 0);
  $('rec-when').textContent = a.when;
  $('rec-label').textContent = a.label;
  $('rec-warning').hidden = a.warning == null;
  $('rec-warning').textContent = a.warning || '';
  $('rec-notes').replaceChildren(...a.notes.map((t) => { const li = document.createElement('li'); li.textContent = t; return li; }));
  $('category').textContent = a.category_label;
  $('category-text').textContent = a.category_text;
  for (const f of a.facts) {
    const el = $(`fact-${f.id}`);
    if (!el) continue;
    el.textContent = f.text;
    el.className = f.bad ? 'bad' : '';
  }
}

// What the plan was computed from, for the printed report (the controls do not print): every
// field of the schema by its label, section by section.
function inputsText(req) {
  if (!req) return '—';
  const value = (f) => f.path.split('.').reduce((o, k) => (o ? o[k] : undefined), req)?.[f.name];
  const sections = [];
  for (const f of SCHEMA.fields) {
    if (value(f) == null) continue; // an optional field left empty (a radiograph not measured)
    const legend = document.querySelector(`.fields[data-section="${f.section}"]`)?.closest('fieldset')?.querySelector('legend')?.textContent || f.section;
    let s = sections.find((x) => x.legend === legend);
    if (!s) sections.push(s = { legend, items: [] });
    s.items.push(`${f.label} ${value(f)}`);
  }
  const spine = sections.find((x) => x.legend === 'Spine');
  const fused = `${fieldLabel('fused')} ${req.spine.fused.length ? req.spine.fused.join(', ') : 'none'}`;
  if (spine) spine.items.push(fused); else sections.push({ legend: 'Spine', items: [fused] });
  return sections.map((x) => `${x.legend}: ${x.items.join(', ')}.`).join(' ');
}

function drawSpineUnit() {
  drawnStiffness = $('stiffness_factor').value;
  const stiffness = Number(drawnStiffness);
  $('stiffness_factor-value').textContent = Number.isFinite(stiffness) ? stiffness.toFixed(2) : '—';
  try {
    const result = wasm_bindgen.draw_spine_unit($('fsu-canvas'), stiffness);
    page.fsu = result;
    const body = $('fsu-table').querySelector('tbody');
    body.replaceChildren();
    for (const row of result.table7.rows) {
      const tr = document.createElement('tr');
      const cells = [
        `${row.moment_nm} N·m`,
        fmt(row.flexion_deg), fmt(row.paper_flexion_deg), `${row.experiment_flexion_deg[0]}–${row.experiment_flexion_deg[1]}`,
        fmt(row.extension_deg), fmt(row.paper_extension_deg), `${row.experiment_extension_deg[0]}–${row.experiment_extension_deg[1]}`,
      ];
      cells.forEach((c, i) => {
        const td = document.createElement('td');
        td.textContent = c;
        if (i === 1) td.className = row.flexion_inside ? 'inside' : 'outside';
        if (i === 4) td.className = row.extension_inside ? 'inside' : 'outside';
        tr.appendChild(td);
      });
      body.appendChild(tr);
    }
  } catch (e) {
    showError(String(e.message || e));
  }
}

// ---------------------------------------------------------------- exports

function download(name, blob) {
  const a = document.createElement('a');
  a.href = URL.createObjectURL(blob);
  a.download = name;
  document.body.appendChild(a);
  a.click();
  setTimeout(() => { URL.revokeObjectURL(a.href); a.remove(); }, 1000);
}

function exportJson() {
  if (!page.lastGood) return;
  // the inputs the shown result was computed from, not the fields as they stand (one may be refused)
  const out = { inputs: page.lastGoodRequest, simulation: page.lastGood.simulation, cup: page.lastGood.cup, category: page.lastGood.category, radiographs: page.lastGood.radiographs };
  // the other panels' answers, when shown: the chosen activities' union cup, the placement analysis
  const activities = typeof actExport === 'function' ? actExport() : null;
  if (activities) out.activities = activities;
  if (page.placement && page.placementFor === page.lastGood) { const { map, ...rest } = page.placement; out.placement = rest; }
  download('hipspine-plan.json', new Blob([JSON.stringify(out, null, 2)], { type: 'application/json' }));
}

function exportCsv() {
  if (!page.lastGood) return;
  download('hipspine-trajectories.csv', new Blob([page.lastGood.csv], { type: 'text/csv' }));
}

function exportPng() {
  for (const id of ['plot-pelvic-tilt', 'plot-lumbar-lordosis', 'plot-hip-flexion', 'plot-aid', 'plot-map', 'plot-stick', 'fsu-canvas']) {
    $(id).toBlob((b) => b && download(`hipspine-${id.replace('plot-', '')}.png`, b), 'image/png');
  }
}

// ---------------------------------------------------------------- wiring

let drawnStiffness = null;
function onInputsChanged() {
  page.fragmentErrors = [];
  requestSolve(readRequest()); // first: the worker starts while this thread updates the rest
  markPreset();
  writeFragment();
  if ($('stiffness_factor').value !== drawnStiffness) drawSpineUnit(); // only when it changed
}

let playing = null;
function togglePlay() {
  if (playing) { clearInterval(playing); playing = null; $('play').textContent = 'Play'; return; }
  $('play').textContent = 'Pause';
  playing = setInterval(() => {
    const s = $('scrubber');
    const v = (Number(s.value) + 2) % 102;
    s.value = Math.min(v, 100);
    if (page.lastGood) render(page.lastGood);
    if (v >= 100) togglePlay();
  }, 60);
}

async function main() {
  // The solver's worker loads its own copy of the module: started first, that load runs beside
  // this thread's (the first plan request waits in the worker's queue until it is ready).
  startWorker();
  try {
    await wasm_bindgen({ module_or_path: window.HIPSPINE_WASM || 'pkg/hipspine_bg.wasm' });
  } catch (e) {
    setStatus('The model could not be loaded: ' + (e.message || e), 'bad');
    return;
  }
  buildControls(wasm_bindgen.input_schema());
  readFragment();
  for (const el of document.querySelectorAll('#controls input')) {
    el.addEventListener(el.type === 'range' ? 'input' : 'change', onInputsChanged);
  }
  for (const b of document.querySelectorAll('.presets button')) b.addEventListener('click', () => applyPreset(b.dataset.scenario));
  $('scrubber').addEventListener('input', () => page.lastGood && render(page.lastGood));
  $('play').addEventListener('click', togglePlay);
  $('goto-critical').addEventListener('click', () => {
    if (!page.lastGood) return;
    $('scrubber').value = Math.round(page.lastGood.cup.recommended.critical_percent);
    render(page.lastGood);
  });
  $('plot-map').addEventListener('click', (ev) => {
    if (!mapLayout) return;
    const c = $('plot-map');
    const rect = c.getBoundingClientRect();
    const px = (ev.clientX - rect.left) * (c.width / rect.width);
    const py = (ev.clientY - rect.top) * (c.height / rect.height);
    const hit = wasm_bindgen.map_pixel_to_orientation(mapLayout, px, py);
    if (!hit) return;
    $('cup_inclination_deg').value = hit.inclination_deg.toFixed(1);
    $('cup_anteversion_deg').value = hit.anteversion_deg.toFixed(1);
    onInputsChanged();
  });
  $('export-json').addEventListener('click', exportJson);
  $('export-csv').addEventListener('click', exportCsv);
  $('export-png').addEventListener('click', exportPng);
  $('print-report').addEventListener('click', () => window.print());
  $('solve-cold').addEventListener('click', () => requestSolve(readRequest(), true));
  $('copy-link').addEventListener('click', async () => {
    writeFragment();
    try { await navigator.clipboard.writeText(location.href); setStatus('Link copied: it carries the inputs in the fragment only.'); } catch { setStatus('Copy the address bar: it carries the inputs.'); }
  });
  markPreset();
  drawSpineUnit();
  page.ready = true; // the page is usable; page.solves counts the plans drawn
  setStatus('Solving the sit-to-stand…');
  clearErrors(); // names the link's unusable values, if any
  requestSolve(readRequest());
}

main();
