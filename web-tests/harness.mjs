// Shared set-up for the page tests: Debian's Chromium driven by playwright-core, the page served on
// loopback by our own server, every request and console message recorded.
import { chromium } from 'playwright-core';
import { startServer } from '../scripts/serve.mjs';
import fs from 'node:fs';
import path from 'node:path';

export const CHROMIUM_ARGS = ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
  '--disable-background-networking', '--disable-component-update', '--disable-sync', '--disable-dev-shm-usage'];
export const SCREENSHOTS = path.resolve('web-tests/screenshots');

/** Launches Chromium with `CHROMIUM_ARGS` and any `extraArgs` (a measurement's engine flags). */
export async function launch(extraArgs = []) {
  return chromium.launch({ executablePath: process.env.CHROMIUM || '/usr/bin/chromium', args: [...CHROMIUM_ARGS, ...extraArgs] });
}

/** Serves `root` on a free loopback port; opens a page recording requests, console errors and page errors. */
export async function openPage(browser, { root = 'www', hash = '', viewport = { width: 1280, height: 800 } } = {}) {
  const server = await startServer(root, 0);
  const base = `http://127.0.0.1:${server.address().port}/`;
  const context = await browser.newContext({ viewport });
  const page = await context.newPage();
  const requests = [];
  const consoleErrors = [];
  page.on('request', (r) => requests.push(r.url()));
  page.on('console', (m) => { if (m.type() === 'error') consoleErrors.push(m.text()); });
  page.on('pageerror', (e) => consoleErrors.push(String(e)));
  await page.goto(base + 'index.html' + hash);
  await page.waitForFunction(() => window.hipspinePage && window.hipspinePage.ready, null, { timeout: 120000 });
  const close = async () => { await context.close(); await new Promise((r) => server.close(r)); };
  return { page, base, requests, consoleErrors, close };
}

export async function screenshot(page, name) {
  fs.mkdirSync(SCREENSHOTS, { recursive: true });
  await page.screenshot({ path: path.join(SCREENSHOTS, name + '.png'), fullPage: true });
}

/** Sets a range/number input to a value and fires input + change, as a user's drag would. */
export async function setInput(page, selector, value) {
  await page.$eval(selector, (el, v) => {
    el.value = String(v);
    el.dispatchEvent(new Event('input', { bubbles: true }));
    el.dispatchEvent(new Event('change', { bubbles: true }));
  }, value);
}

/** Clicks `selector` and returns the bytes of the download named `name` (the wait is registered
 *  before the click, and for that file only: one click may download several). */
export async function download(page, selector, name) {
  const [d] = await Promise.all([
    page.waitForEvent('download', { predicate: (x) => x.suggestedFilename() === name }),
    page.click(selector),
  ]);
  return fs.readFileSync(await d.path());
}
