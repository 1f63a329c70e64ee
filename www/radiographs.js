// The Radiographs panel: what the core fitted to the patient's radiographs (src/radiograph, the
// `radiographs` of a plan's view): the fitted spine, each measurement beside the model's, the
// Hip-Spine group beside the paper's category and the rule's target, the cup seated and in the
// reference frame, and the standing and seated postures drawn with their angles (plotters, in
// wasm). The measurements themselves are schema fields (section "radiographs"), built, read,
// sent and put in the link by app.js like every other input. No number about an input is here.
'use strict';

// State the page tests read: the last radiographs view drawn, how many times the frames were
// drawn, the refusal shown (null when none).
const radiographState = { view: null, drawn: 0, refusal: null, rendered: 0 };
window.hipspinePage.radiographs = radiographState;

function radFmt(x, d = 1) { return Number.isFinite(x) ? x.toFixed(d) : '—'; }
function radSigned(x, d = 1) { return Number.isFinite(x) ? (x >= 0 ? '+' : '') + x.toFixed(d) : '—'; }

function radLabel(name) {
  const f = SCHEMA && SCHEMA.fields.find((g) => g.name === name);
  return f ? f.label.replace(/ \(°\)$/, '') : name;
}

function radRows(body, rows) {
  body.replaceChildren(...rows.map((cells) => {
    const tr = document.createElement('tr');
    for (const c of cells) { const td = document.createElement('td'); td.textContent = c; tr.appendChild(td); }
    return tr;
  }));
}

window.onRadiographsRendered = (view) => {
  radiographState.rendered += 1;
  const r = view.radiographs;
  radiographState.view = r || null;
  if (!view.simulation.converged) return; // a stale iterate: the panel keeps the last good fit
  radiographState.refusal = null;
  $('rad-refusal').hidden = true;
  $('rad-details').hidden = !r;
  if (!r) {
    $('rad-summary').textContent = "No radiographs entered: the model's standard spine (enter the patient's measurements under Radiographs).";
    return;
  }
  const fit = r.fit;
  const from = fit.fitted_from === 'delta_ll' ? 'the change of lumbar lordosis standing − seated (ΔLL)' : 'the change of sacral slope standing − seated (ΔSS, less the thorax recline; no seated LL entered)';
  $('rad-summary').textContent = fit.fitted_stiffness_factor == null
    ? 'Radiographs entered, none seated: the pelvis and the standing spine follow them; the stiffness factor is the Spine slider\'s.'
    : `Fitted spine: stiffness factor ${radFmt(fit.fitted_stiffness_factor, 3)} (the Spine slider is not used while a seated measurement is entered).`;
  $('rad-fit').textContent = fit.fitted_stiffness_factor == null ? 'Stiffness not fitted: enter a seated LL, SS or PT.' : `Fitted to ${from}.`;
  const g = r.hip_spine;
  const src = (measured) => (measured ? 'measured' : 'model');
  $('rad-group').textContent = `Hip–Spine group ${g.group} (PI − LL ${radFmt(g.pi_minus_ll_deg)}°, ${src(g.pi_minus_ll_measured)}; ΔSS ${radFmt(g.delta_ss_deg)}°, ${src(g.delta_ss_measured)}), beside the paper's category ${view.category.label}.`;
  const rec = view.cup.recommended;
  const rule = g.rule;
  const target = rule.anteversion_deg ? `${rule.anteversion_deg[0]}–${rule.anteversion_deg[1]}° anteversion` : 'no anteversion target';
  const dep = r.rule_anteversion_departure_deg;
  $('rad-rule').textContent = `Rule for ${g.group}: ${rule.text} (${target}${rule.dual_mobility ? ', dual mobility' : ''}; ${rule.source}). ` +
    `The model recommends ${radFmt(rec.anteversion_deg)}°` + (dep == null ? '.' : dep === 0 ? ', inside the rule\'s range.' : `, ${radFmt(Math.abs(dep))}° ${dep > 0 ? 'above' : 'below'} the rule's range.`);
  $('rad-functional').textContent = `Functional cup seated (the recommended cup in the measured seated posture): inclination ${radFmt(r.functional_sitting_inclination_deg)}°, anteversion ${radFmt(r.functional_sitting_anteversion_deg)}° (standing ${radFmt(rec.inclination_deg)}° / ${radFmt(rec.anteversion_deg)}°).`;
  $('rad-reference').textContent = r.reference_anteversion_deg == null
    ? 'No reference pelvic tilt entered (table or navigation): the target is given for the standing pelvis.'
    : `In the reference frame (pelvic tilt ${radFmt(fit.reference_tilt_deg)}°): inclination ${radFmt(r.reference_inclination_deg)}°, anteversion ${radFmt(r.reference_anteversion_deg)}°.`;
  radRows($('rad-compare').querySelector('tbody'), fit.comparisons.map((c) => [radLabel(c.parameter), radFmt(c.measured), radFmt(c.model), radSigned(c.residual)]));
  radRows($('rad-levels').querySelector('tbody'), fit.sitting_lumbar_flexion_deg.map((v, i) => [r.lumbar_levels[i].replace('-', '–'), radFmt(v)]));
  try {
    wasm_bindgen.draw_radiograph_frames($('plot-radiograph-frames'), r.frames);
    radiographState.drawn += 1;
  } catch (e) {
    showError(String(e.message || e));
  }
};

// A refused plan (app.js shows the message under the field it names and keeps the last good
// result): said in the panel too, by the field's label, when it is a radiograph.
window.onPlanRefused = (message, field) => {
  const f = SCHEMA && field && SCHEMA.fields.find((g) => g.name === field);
  if (!f || f.section !== 'radiographs') return;
  radiographState.refusal = { field, message };
  $('rad-refusal').textContent = `Refused (${radLabel(field)}): ${humanize(message)} The last good result is kept.`;
  $('rad-refusal').hidden = false;
};
