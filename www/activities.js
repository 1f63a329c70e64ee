// The activities panel (docs/activities.md): check-boxes for the motions the cup must survive
// (built from the core's schema, input_schema().activities), one Web Worker per chosen activity
// (each keeps its own warm start; the sit-to-stand is the page's own plan), each activity's
// hip-flexion and AID curves and stick figure, and the cup for their union on the card. The union
// is computed in the core (wasm activity_union, src/activity/view.rs), not here.
// Hooks into app.js: window.onSolveRequested (every request the page solves) and
// window.onPlanRendered (every drawn plan and cursor move).
'use strict';

const STS = 'sit-to-stand';
const actState = {
  built: false,
  chosen: [],
  workers: {}, // activity -> { worker, busy, inFlight: {id, key, sentAt, cold}, pending: {request, cold} }
  views: {}, // activity -> { view, key, ms }
  errors: {}, // activity -> message
  sts: null, // { simulation, frames, key }
  latestRequest: null,
  latestKey: null,
  nextId: 1,
  union: null,
};

// Everything a motion depends on (not the cup): a change here re-solves the activities.
function actMotionKey(request) {
  if (!request) return null;
  const a = Object.assign({}, request.activities || {});
  delete a.chosen;
  return JSON.stringify([request.patient, request.spine, request.motion, a, request.radiographs || null]);
}

// The state the page tests read (plain data).
function actPublish() {
  const views = {};
  for (const [name, v] of Object.entries(actState.views)) views[name] = Object.assign({ current: v.key === actState.latestKey, ms: v.ms }, v.view);
  page.activities = {
    chosen: actState.chosen.slice(),
    views,
    errors: Object.assign({}, actState.errors),
    union: actState.union,
    waiting: actWaiting(),
    busy: Object.values(actState.workers).some((w) => w.busy),
    unions: (page.activities && page.activities.unions) || 0,
    timings: (page.activities && page.activities.timings) || [],
  };
}

function actBuild() {
  if (actState.built || typeof SCHEMA === 'undefined' || !SCHEMA || !SCHEMA.activities) return actState.built;
  const c = SCHEMA.activities;
  const box = $('activity-toggles');
  $('activity-title').textContent = c.label;
  $('activity-help').textContent = c.help;
  // a link's chosen set (`activities=` in the fragment, written only when it is not the default)
  const fromLink = new URLSearchParams(location.hash.slice(1)).get('activities');
  const want = fromLink === null ? null : fromLink.split(',').filter(Boolean);
  if (want) {
    const unknown = want.filter((w) => !c.choices.some((a) => a.name === w));
    if (unknown.length && page.fragmentErrors) page.fragmentErrors.push(`\`activities\`: the link's activity ${unknown.join(', ')} is unknown and ignored; the activities are ${c.choices.map((a) => a.name).join(', ')}`);
  }
  for (const a of c.choices) {
    const label = document.createElement('label');
    label.className = 'check';
    label.title = a.help;
    const input = document.createElement('input');
    input.type = 'checkbox';
    input.name = 'activity';
    input.value = a.name;
    input.checked = want ? want.includes(a.name) : a.default_on;
    input.addEventListener('change', actChosenChanged);
    label.append(input, ' ' + a.label);
    box.append(label);
  }
  actState.chosen = actReadChosen();
  actState.built = true;
  // this script may load after app.js sent its first request (scripts run in order, but app.js's
  // start-up awaits the wasm module meanwhile): take the inputs as they stand
  if (!actState.latestRequest) {
    actSetRequest(readRequest());
    for (const a of actState.chosen) if (a !== STS) actSend(a, actState.latestRequest, false);
  }
  return true;
}

// The request the activities are solved for (the page's, with the chosen set); whether the motion
// inputs changed.
function actSetRequest(request) {
  const req = Object.assign({}, request, { activities: Object.assign({}, request.activities, { chosen: actState.chosen }) });
  const key = actMotionKey(req);
  const changed = key !== actState.latestKey;
  actState.latestRequest = req;
  actState.latestKey = key;
  return changed;
}

function actReadChosen() {
  return [...document.querySelectorAll('input[name=activity]:checked')].map((c) => c.value);
}

function actNewWorker() {
  let w;
  if (window.HIPSPINE_WORKER_SOURCE) {
    const url = URL.createObjectURL(new Blob([window.HIPSPINE_WORKER_SOURCE], { type: 'text/javascript' }));
    w = new Worker(url);
    w.postMessage({ kind: 'init', wasm: window.HIPSPINE_WASM });
  } else {
    w = new Worker('worker.js');
    w.postMessage({ kind: 'init', wasm: null });
  }
  return w;
}

function actWorker(activity) {
  let slot = actState.workers[activity];
  if (slot) return slot;
  slot = { worker: actNewWorker(), busy: false, inFlight: null, pending: null };
  slot.worker.onmessage = (ev) => actOnMessage(activity, ev.data);
  slot.worker.onerror = (ev) => {
    ev.preventDefault();
    actState.errors[activity] = 'the solver of this activity stopped (' + (ev.message || 'worker error') + '); restarted';
    slot.worker.terminate();
    delete actState.workers[activity];
    const again = slot.inFlight ? { request: actState.latestRequest, cold: false } : null;
    if (again) actSend(activity, again.request, false);
    actUpdate();
  };
  actState.workers[activity] = slot;
  return slot;
}

// Sends `request` to the activity's worker; a newer request waits and supersedes an older one.
function actSend(activity, request, cold) {
  const slot = actWorker(activity);
  if (slot.busy) { slot.pending = { request, cold: cold || (slot.pending && slot.pending.cold) }; return; }
  slot.busy = true;
  slot.inFlight = { id: actState.nextId++, key: actMotionKey(request), sentAt: performance.now(), cold };
  slot.worker.postMessage({ kind: 'activity', id: slot.inFlight.id, activity, request, cold: cold === true });
}

function actOnMessage(activity, msg) {
  if (msg.kind === 'ready') return;
  const slot = actState.workers[activity];
  if (!slot) return;
  if (msg.kind === 'activity-progress') {
    $('activity-status').textContent = `Solving ${activity}… iteration ${msg.iteration}`;
    return;
  }
  if (msg.kind !== 'activity-result' && msg.kind !== 'activity-error') return;
  const sent = slot.inFlight;
  slot.busy = false;
  slot.inFlight = null;
  if (msg.kind === 'activity-result') {
    const ms = performance.now() - (sent ? sent.sentAt : performance.now());
    const v = msg.view;
    // a solve that did not converge does not replace a converged motion of the same inputs
    const old = actState.views[activity];
    if (v.converged || !old || old.key !== (sent && sent.key)) actState.views[activity] = { view: v, key: sent ? sent.key : null, ms };
    delete actState.errors[activity];
    if (page.activities) page.activities.timings.push({ activity, ms, warm: v.warm_started, iterations: v.iterations });
  } else {
    actState.errors[activity] = msg.message;
    if (msg.fatal) { slot.worker.terminate(); delete actState.workers[activity]; }
  }
  if (slot.pending && actState.workers[activity]) {
    const p = slot.pending;
    slot.pending = null;
    actSend(activity, p.request, p.cold);
  }
  actUpdate();
}

// The chosen activities not yet solved for the current inputs.
function actWaiting() {
  const out = [];
  for (const a of actState.chosen) {
    if (a === STS) {
      if (!actState.sts || (actState.sts.key !== actState.latestKey && !page.stale)) out.push(a);
    } else {
      const v = actState.views[a];
      const slot = actState.workers[a];
      if (actState.errors[a] && !(slot && slot.busy)) continue; // refused: named, not waited for
      if (!v || v.key !== actState.latestKey || (slot && slot.busy)) out.push(a);
    }
  }
  return out;
}

// The motions of the chosen activities, as the core's activity_union takes them.
function actMotions() {
  const out = [];
  for (const a of actState.chosen) {
    const v = a === STS ? actState.sts && actState.sts.simulation : actState.views[a] && actState.views[a].view;
    if (!v) continue;
    out.push({ activity: a, time_s: v.time_s, hip_flexion_deg: v.hip_flexion_deg, pelvic_tilt_deg: v.pelvic_tilt_deg, status: v.status, peak_hip_flexion_deg: v.peak_hip_flexion_deg });
  }
  return out;
}

function actOnlySts() {
  return actState.chosen.length === 1 && actState.chosen[0] === STS;
}

function actUpdate() {
  const waiting = actWaiting();
  const show = !actOnlySts() && actState.chosen.length > 0;
  $('panel-activities').hidden = !show;
  $('act-union').hidden = !show;
  if (!show) { actState.union = null; actPublish(); return; }
  const errs = Object.entries(actState.errors).filter(([a]) => actState.chosen.includes(a));
  if (waiting.length === 0 && actState.latestRequest) {
    try {
      const t0 = performance.now();
      actState.union = wasm_bindgen.activity_union(actState.latestRequest, actMotions());
      actState.union.ms = performance.now() - t0;
      actState.union.key = actState.latestKey;
      page.activities.unions = (page.activities.unions || 0) + 1;
    } catch (e) {
      actState.union = null;
      errs.push(['union', String(e.message || e)]);
    }
  }
  actPublish();
  const u = actState.union;
  const stale = waiting.length > 0;
  $('act-union').classList.toggle('stale', stale || !u);
  $('activity-status').textContent = (stale ? `Solving ${waiting.join(', ')}…` : (u ? `All ${actState.chosen.length} activities solved.` : '')) +
    errs.map(([a, m]) => ` ${a}: ${typeof humanize === 'function' ? humanize(m) : m}`).join('');
  $('activity-status').className = 'status' + (errs.length ? ' bad' : '');
  actRender(Number($('scrubber').value));
}

// The activities' part of the page's JSON export: the chosen set, each solved motion's status and
// peak, and the union's cup (its plots left out: the export is the answer, not the drawing).
// Null when only sit-to-stand is chosen (the plan's own cup is the answer then).
function actExport() {
  if (actOnlySts() || !actState.chosen.length) return null;
  const motions = {};
  for (const name of actState.chosen) {
    // sit-to-stand is the plan's own motion (also exported whole as `simulation`)
    const held = name === STS ? actState.sts : actState.views[name];
    const v = held && (name === STS ? held.simulation : held.view);
    if (!v) continue;
    motions[name] = { status: v.status, converged: v.converged, iterations: v.iterations, segments: v.segments, mesh: v.mesh, peak_hip_flexion_deg: v.peak_hip_flexion_deg, summary: v.summary || null, computed_from_current_inputs: held.key === actState.latestKey };
  }
  let union = null;
  if (actState.union) {
    const { plots, ms, key, ...rest } = actState.union;
    union = Object.assign(rest, { computed_from_current_inputs: key === actState.latestKey });
  }
  return { chosen: actState.chosen.slice(), motions, union };
}

const actFmt = (x, d = 1) => (Number.isFinite(x) ? x.toFixed(d) : '—');

function actRender(cursor) {
  const u = actState.union;
  if (!u || $('panel-activities').hidden) return;
  const withCursor = (spec) => Object.assign({}, spec, { cursor_percent: cursor });
  drawPlot(wasm_bindgen.draw_time_series, 'act-plot-hip', withCursor(u.plots.hip_flexion));
  drawPlot(wasm_bindgen.draw_time_series, 'act-plot-aid', withCursor(u.plots.aid));
  $('act-union-summary').textContent = u.summary;
  $('act-union-binding').textContent = u.binding_text;
  $('act-union-summary').classList.toggle('bad', u.min_aid_deg <= 0);
  const nc = u.not_converged.length ? `Not converged (last iterate used): ${u.not_converged.join(', ')}.` : '';
  $('act-union-note').textContent = nc;
  const body = $('act-per-activity').querySelector('tbody');
  body.replaceChildren(...u.per_activity.map((p) => {
    const tr = document.createElement('tr');
    tr.dataset.activity = p.activity;
    for (const c of [p.activity, actFmt(p.recommended_inclination_deg), actFmt(p.recommended_anteversion_deg), actFmt(p.min_aid_deg, 2), actFmt(p.min_aid_on_union_deg, 2), actFmt(p.peak_hip_flexion_deg), p.status]) {
      const td = document.createElement('td');
      td.textContent = c;
      tr.append(td);
    }
    return tr;
  }));
  actDrawSticks(cursor);
  actDrawMaps(u.plots.maps);
}

// The minimum-AID maps from the core (src/activity/view.rs): the union's, then each activity's.
// The maps do not depend on the instant, so they are drawn once per union.
function actDrawMaps(maps) {
  if (actState.mapsDrawn === maps) return;
  const box = $('act-maps');
  box.replaceChildren(...maps.map((m, i) => {
    const canvas = document.createElement('canvas');
    canvas.id = `act-map-${i}`;
    canvas.width = 560;
    canvas.height = 420;
    canvas.setAttribute('aria-label', m.title);
    return canvas;
  }));
  maps.forEach((m, i) => drawPlot(wasm_bindgen.draw_aid_map, `act-map-${i}`, m));
  actState.mapsDrawn = maps;
}

// One stick figure per chosen activity at the shared instant (% of each motion).
function actDrawSticks(cursor) {
  const box = $('act-sticks');
  const want = actState.chosen;
  for (const c of [...box.querySelectorAll('figure')]) if (!want.includes(c.dataset.activity)) c.remove();
  for (const a of want) {
    let fig = box.querySelector(`figure[data-activity="${a}"]`);
    if (!fig) {
      fig = document.createElement('figure');
      fig.dataset.activity = a;
      const canvas = document.createElement('canvas');
      canvas.id = 'act-stick-' + a;
      canvas.width = 260;
      canvas.height = 240;
      canvas.setAttribute('aria-label', `Stick figure of ${a} at the selected instant`);
      const cap = document.createElement('figcaption');
      fig.append(canvas, cap);
      box.append(fig);
    }
    const v = a === STS ? page.lastGood && { frames: page.lastGood.frames, percent_motion: page.lastGood.simulation.percent_motion, summary: `${STS}: peak hip flexion ${actFmt(page.lastGood.simulation.peak_hip_flexion_deg)}°` }
      : actState.views[a] && actState.views[a].view;
    if (!v) continue;
    const pm = v.percent_motion;
    let k = 0;
    for (let i = 1; i < pm.length; i++) if (Math.abs(pm[i] - cursor) < Math.abs(pm[k] - cursor)) k = i;
    const spec = Object.assign({}, v.frames.template, { points: v.frames.points[k], critical: false, title: `${a}, ${actFmt(pm[k], 0)} %` });
    drawPlot(wasm_bindgen.draw_stick_figure, 'act-stick-' + a, spec);
    // a strained motion's sentence (written by the core) follows the summary, in red
    const cap = fig.querySelector('figcaption');
    cap.textContent = v.strained_text ? `${v.summary} ${v.strained_text}` : v.summary;
    cap.className = v.strained_text ? 'bad' : '';
  }
}

// The fragment's `activities` key (app.js writeFragment asks): only when not the default set.
window.fragmentExtras = () => {
  if (!actState.built) return [];
  const def = SCHEMA.activities.choices.filter((a) => a.default_on).map((a) => a.name);
  return JSON.stringify(actState.chosen) === JSON.stringify(def) ? [] : [['activities', actState.chosen.join(',')]];
};

function actChosenChanged() {
  actState.chosen = actReadChosen();
  if (typeof writeFragment === 'function') writeFragment();
  if (actState.latestRequest) {
    actSetRequest(actState.latestRequest);
    for (const a of actState.chosen) {
      if (a === STS) continue;
      const v = actState.views[a];
      const slot = actState.workers[a];
      if ((!v || v.key !== actState.latestKey) && !(slot && slot.busy)) actSend(a, actState.latestRequest, false);
    }
  }
  actUpdate();
}

// app.js: every request the page solves (slider moves, presets, "Re-solve cold").
const actPrevSolveRequested = window.onSolveRequested;
window.onSolveRequested = (request, cold) => {
  if (actPrevSolveRequested) actPrevSolveRequested(request, cold);
  if (!actBuild()) return;
  actState.chosen = actReadChosen();
  const motionChanged = actSetRequest(request);
  const key = actState.latestKey;
  for (const a of actState.chosen) {
    if (a === STS) continue;
    const v = actState.views[a];
    // a cup-only change keeps each activity's motion (the union is re-optimised with the new cup)
    const slot = actState.workers[a];
    const sameInFlight = slot && slot.busy && slot.inFlight && slot.inFlight.key === key;
    if (cold || motionChanged || ((!v || v.key !== key) && !sameInFlight)) actSend(a, actState.latestRequest, cold);
  }
  actUpdate();
};

// app.js: after every render (a new plan, or the cursor moved).
const actPrevPlanRendered = window.onPlanRendered;
window.onPlanRendered = (view, request) => {
  if (actPrevPlanRendered) actPrevPlanRendered(view, request);
  if (!actBuild()) return;
  if (actState.sts && actState.sts.view === view) { actRender(Number($('scrubber').value)); return; }
  actState.sts = { view, simulation: view.simulation, frames: view.frames, key: actMotionKey(request) };
  actUpdate();
};

// Loaded after app.js had already built its controls (app.js awaits the wasm module meanwhile, so
// either order happens): build the check-boxes now; otherwise the first request builds them.
actBuild();
