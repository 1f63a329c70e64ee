// The mesh choice (issue #17; src/planner/schema_mesh.rs): a select in the "advanced" section,
// built from the core's schema (input_schema().mesh: its name, label, help, default and options),
// sent as the request's `motion.mesh`, and carried by the link as the fragment key `mesh` (written
// only when it is not the default, so a default link reads as before). Nothing about the options
// is written here: the words, labels and help all come from the schema.
'use strict';

const meshState = { built: false };

// Builds (or rebuilds) the select from `schema.mesh`; a link's `mesh=` picks the option (an
// unknown word is named under the control and the default is planned).
function meshBuild(schema) {
  const m = schema && schema.mesh;
  if (!m) return false;
  let select = document.getElementById(m.name);
  if (!select) {
    const box = document.querySelector(`.fields[data-section="${m.section}"]`);
    if (!box) throw new Error(`no section "${m.section}" on the page for the input ${m.name}`);
    const row = document.createElement('div');
    row.className = 'row';
    const label = document.createElement('label');
    label.htmlFor = m.name;
    select = document.createElement('select');
    select.id = m.name;
    select.setAttribute('aria-describedby', `help-${m.name} err-${m.name}`);
    row.append(label, select);
    box.append(row, ...fieldMessages(m.name)); // www/app.js
    select.addEventListener('change', () => {
      meshHelp(m);
      if (typeof onInputsChanged === 'function') onInputsChanged();
    });
  }
  document.querySelector(`label[for="${m.name}"]`).textContent = m.label;
  select.replaceChildren(...m.options.map((o) => {
    const opt = document.createElement('option');
    opt.value = o.name;
    opt.textContent = o.label;
    opt.title = o.help;
    return opt;
  }));
  select.value = m.default;
  const fromLink = new URLSearchParams(location.hash.slice(1)).get(m.name);
  if (fromLink !== null) {
    if (m.options.some((o) => o.name === fromLink)) select.value = fromLink;
    else if (typeof page !== 'undefined' && page.fragmentErrors) page.fragmentErrors.push(`\`${m.name}\`: the link's mesh \`${fromLink}\` is unknown; the mesh is one of ${m.options.map((o) => o.name).join(', ')}, and the default (${m.default}) is planned instead`);
  }
  meshHelp(m);
  meshState.built = true;
  return true;
}

// The help under the select: the choice's own help, then the chosen option's.
function meshHelp(m) {
  const select = document.getElementById(m.name);
  const chosen = m.options.find((o) => o.name === select.value);
  const help = document.getElementById(`help-${m.name}`);
  help.textContent = chosen ? `${m.help} ${chosen.label}: ${chosen.help}` : m.help;
}

// app.js readRequest: the request's motion.mesh.
window.requestExtras = (request) => {
  if (!meshState.built || typeof SCHEMA === 'undefined' || !SCHEMA) return;
  const m = SCHEMA.mesh;
  let obj = request;
  for (const key of m.path.split('.')) obj = (obj[key] = obj[key] || {});
  obj[m.name] = document.getElementById(m.name).value;
};

// app.js buildControls: build the select with the other controls.
window.onControlsBuilt = (schema) => meshBuild(schema);

// app.js writeFragment: the `mesh` key, only when not the default (after the other extras).
const meshPrevFragmentExtras = window.fragmentExtras;
window.fragmentExtras = () => {
  const rest = meshPrevFragmentExtras ? meshPrevFragmentExtras() : [];
  if (!meshState.built) return rest;
  const m = SCHEMA.mesh;
  const v = document.getElementById(m.name).value;
  return v === m.default ? rest : [...rest, [m.name, v]];
};

// This script may load after app.js built its controls (app.js awaits the wasm module meanwhile,
// so either order happens): build the select now if the schema is there.
// A link's converged mesh then re-plans (the first request went out without it).
if (typeof SCHEMA !== 'undefined' && SCHEMA && meshBuild(SCHEMA)) {
  if (document.getElementById(SCHEMA.mesh.name).value !== SCHEMA.mesh.default && typeof onInputsChanged === 'function') onInputsChanged();
}
