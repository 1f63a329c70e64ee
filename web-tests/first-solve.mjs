// The first cold solve of a fresh page against later cold solves in the same worker, in headless
// Chromium: `node web-tests/first-solve.mjs [extra Chromium flags]` (the page must be built:
// `bash scripts/build-wasm.sh`). A development measurement, not a test (docs/sit-to-stand.md,
// "Why the first solve is slower"). For each of `RUNS` (default 2) fresh browser contexts it opens the page
// on its defaults, waits for the first plan, then presses "Re-solve cold" three times, and
// prints each plan's motion-solve time (ms) from the page's own breakdowns, with the time before
// the first request reached the worker (page load, worker start, wasm instantiation).
import { launch, openPage } from './harness.mjs';

const extra = process.argv.slice(2);
const runs = Number(process.env.RUNS || 2);
const browser = await launch(extra);
const responses = (page) => page.evaluate(() => window.hipspinePage.responses || 0);
try {
  for (let r = 0; r < runs; r++) {
    const t0 = Date.now();
    const { page, close } = await openPage(browser);
    await page.waitForFunction(() => window.hipspinePage.solves >= 1, null, { timeout: 120000 });
    const firstMs = Date.now() - t0;
    const nav = await page.evaluate(() => performance.now());
    const first = await page.evaluate(() => window.hipspinePage.breakdowns[0]);
    const later = [];
    for (let k = 0; k < 3; k++) {
      const before = await responses(page);
      await page.click('#solve-cold');
      await page.waitForFunction((n) => (window.hipspinePage.responses || 0) > n, before, { timeout: 120000 });
      const bs = await page.evaluate(() => window.hipspinePage.breakdowns);
      later.push(bs[bs.length - 1].solve_ms);
    }
    console.log(`${extra.join(' ') || '(default flags)'}, context ${r + 1}: first result ${firstMs} ms; before the first request reached the worker ${(nav - first.round_trip_ms + first.wait_ms).toFixed(0)} ms; first cold solve ${first.solve_ms.toFixed(0)} ms; then cold re-solves in the same worker ${later.map((x) => x.toFixed(0)).join(', ')} ms`);
    await close();
  }
} finally {
  await browser.close();
}
