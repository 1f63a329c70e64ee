// The two meshes side by side in one page (issue #17, www/mesh.js): `node web-tests/bench-mesh.mjs`.
// For each mesh, in one Chromium page: the cold plan after choosing it (for the paper's: the
// page's first plan after load), then 20 stiffness-slider moves 1.05 … 2.00 (release -> the plan
// drawn: warm re-solves in the worker). Prints the medians; every wait is on the page's state.
import { launch, openPage, setInput } from './harness.mjs';

const median = (xs) => { const s = [...xs].sort((a, b) => a - b); return s[Math.floor(s.length / 2)]; };
const browser = await launch();
try {
  const t0 = Date.now();
  const s = await openPage(browser);
  const drawn = (mesh, n) => s.page.waitForFunction(([m, k]) => {
    const p = window.hipspinePage;
    return (p.responses || 0) > k && p.view && p.view.simulation.mesh === m && !p.busy;
  }, [mesh, n], { timeout: 600000 });
  await drawn('paper', 0);
  const rows = [];
  for (const mesh of ['paper', 'converged']) {
    let cold;
    if (mesh === 'paper') {
      cold = Date.now() - t0; // load -> first plan
    } else {
      const back = await s.page.evaluate(() => window.hipspinePage.responses || 0);
      await setInput(s.page, '#stiffness_factor', '1');
      await drawn('paper', back);
      const before = await s.page.evaluate(() => window.hipspinePage.responses || 0);
      const t = await s.page.evaluate(() => performance.now());
      await s.page.$eval('#mesh', (e) => { e.value = 'converged'; e.dispatchEvent(new Event('change', { bubbles: true })); });
      await drawn('converged', before);
      cold = (await s.page.evaluate(() => performance.now())) - t;
    }
    const cold_solve = await s.page.evaluate(() => window.hipspinePage.view.simulation);
    const moves = [];
    const solves = [];
    const iterations = [];
    let warm = 0;
    for (let i = 0; i < 20; i++) {
      const k = (1.05 + 0.05 * i).toFixed(2);
      const before = await s.page.evaluate(() => window.hipspinePage.responses || 0);
      const t = await s.page.evaluate(() => performance.now());
      await setInput(s.page, '#stiffness_factor', k);
      await drawn(mesh, before);
      moves.push((await s.page.evaluate(() => performance.now())) - t);
      const sim = await s.page.evaluate(() => window.hipspinePage.view.simulation);
      solves.push(sim.solve_ms);
      iterations.push(sim.iterations);
      if (sim.warm_started) warm += 1;
      if (moves[moves.length - 1] > 5000) {
        const b = await s.page.evaluate(() => (window.hipspinePage.breakdowns || []).slice(-1)[0]);
        console.log(`  ${mesh}, stiffness ${k}: slow move, breakdown ${JSON.stringify(b && { wait: b.wait_ms, solve: b.solve_ms, reference: b.reference_ms, kind: b.reference, round_trip: b.round_trip_ms })}`);
      }
      if (!sim.warm_started || !sim.converged) console.log(`  ${mesh}, stiffness ${k}: ${moves[moves.length - 1].toFixed(0)} ms, ${sim.status}, ${sim.iterations} iterations, warm ${sim.warm_started}, peak ${sim.peak_hip_flexion_deg.toFixed(2)}°`);
    }
    rows.push({ mesh, cold, coldSolve: cold_solve.solve_ms, coldIterations: cold_solve.iterations, coldPeak: cold_solve.peak_hip_flexion_deg, move: median(moves), moveMax: Math.max(...moves), solve: median(solves), it: median(iterations), warm });
  }
  console.log('page, one Chromium page, both meshes (ms):');
  console.log('mesh        cold plan (solve, iterations, peak hip)     slider move -> drawn: median (max)   solve median, iterations median, warm');
  for (const r of rows) {
    console.log(`${r.mesh.padEnd(10)}  ${r.cold.toFixed(0).padStart(6)} (${r.coldSolve.toFixed(0)} ms, ${r.coldIterations} it., ${r.coldPeak.toFixed(2)}°)   ${r.move.toFixed(0).padStart(6)} (${r.moveMax.toFixed(0)})   ${r.solve.toFixed(0)} ms, ${r.it} it., ${r.warm}/20 warm`);
  }
  await s.close();
} finally {
  await browser.close();
}
