// What every browser test shares: a real plansim-server on a free loopback
// port with its own data folder (as tests/http start it), Debian's chromium
// driven by puppeteer-core, a screenshot per test under the build folder, and
// exit code 77 (ctest's SKIP_RETURN_CODE) when chromium or node_modules is missing.
import { spawn } from 'node:child_process';
import fs from 'node:fs';
import net from 'node:net';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

export const SKIP = 77;
const source = process.env.PLANSIM_SOURCE_DIR || path.resolve(fileURLToPath(new URL('.', import.meta.url)), '../..');
const binary = process.env.PLANSIM_BINARY_DIR || path.join(source, 'build');
const chromium = process.env.PLANSIM_CHROMIUM || '/usr/bin/chromium';

function skip(why) {
  console.log(`SKIP: ${why}`);
  process.exit(SKIP);
}

function freePort() {
  return new Promise((resolve) => {
    const probe = net.createServer().listen(0, '127.0.0.1', () => {
      const { port } = probe.address();
      probe.close(() => resolve(port));
    });
  });
}

async function startServer(name, extra) {
  const dir = path.join(binary, 'test-artifacts/browser', `${name}-${process.pid}`);
  fs.rmSync(dir, { recursive: true, force: true });
  fs.mkdirSync(dir, { recursive: true });
  const port = await freePort();
  const log = fs.openSync(path.join(dir, 'server.log'), 'a');
  const server = spawn(path.join(binary, 'server/plansim-server'), ['--port', String(port), '--data', path.join(dir, 'data'),
    '--worlds', path.join(source, 'assets/worlds'), '--worlds', path.join(source, 'tests/mission/worlds'),
    '--log-level', 'warn', ...extra], { stdio: ['ignore', log, log] });
  const url = `http://127.0.0.1:${port}`;
  for (let i = 0; i < 100; ++i) {
    try {
      if ((await fetch(`${url}/health`)).ok) return { server, url, dir };
    } catch { /* not listening yet */ }
    await new Promise((resolve) => setTimeout(resolve, 50));
  }
  server.kill('SIGKILL');
  throw new Error(`plansim-server did not answer /health; see ${dir}/server.log`);
}

async function launchBrowser() {
  if (!fs.existsSync(chromium)) skip(`no chromium at ${chromium} (apt-get install chromium)`);
  let puppeteer;
  try {
    puppeteer = (await import('puppeteer-core')).default;
  } catch {
    skip('puppeteer-core is not installed: run `npm ci` in tests/browser (scripts/install-deps.sh does)');
  }
  try {
    // --no-sandbox: CI runs as root, where chromium's sandbox cannot start.
    return await puppeteer.launch({ executablePath: chromium, headless: true,
      args: ['--no-sandbox', '--disable-gpu', '--window-size=1400,1000', '--autoplay-policy=no-user-gesture-required'],
      defaultViewport: { width: 1400, height: 1000 } });
  } catch (error) {
    skip(`chromium cannot start: ${error.message.split('\n')[0]}`);
  }
}

export function check(condition, message) {
  if (!condition) throw new Error(`check failed: ${message}`);
}

// One of the numbers, printed against its target and never failed
// on: speed lives in benchmarks (`bench-web` runs these tests for their
// figures), and a timed check on a shared 2-core machine fails for noise.
export function measured(what, ms, target) {
  check(Number.isFinite(ms), `${what} was measured`);
  console.log(`${what}: ${ms.toFixed(0)} ms (target < ${target} ms: ${ms < target ? 'met' : 'NOT met'})`);
}

// The API, as a test posts to it beside the page.
export async function post(url, body) {
  const res = await fetch(url, { method: 'POST', headers: { 'Content-Type': 'application/json' }, body: JSON.stringify(body) });
  const json = await res.json();
  if (!res.ok) throw new Error(`POST ${url}: ${res.status} ${JSON.stringify(json)}`);
  return json;
}

// Runs `body({page, url, browser})`; screenshot, cleanup, exit status.
export async function browserTest(name, body, { serverFlags = [], fullPage = true } = {}) {
  const browser = await launchBrowser();
  const { server, url, dir } = await startServer(name, serverFlags);
  const page = await browser.newPage();
  const problems = [];
  page.on('pageerror', (error) => problems.push(`page error: ${error.message}`));
  // A 4xx the test provokes is logged as a failed load: only script errors count.
  page.on('console', (m) => {
    if (m.type() === 'error' && !m.text().startsWith('Failed to load resource')) problems.push(`console: ${m.text()}`);
  });
  let status = 0;
  try {
    await body({ page, url, browser });
    check(problems.length === 0, `no script error on the page: ${problems.join('; ')}`);
    console.log(`PASS ${name}`);
  } catch (error) {
    console.error(`FAIL ${name}: ${error.stack || error}\nserver log: ${dir}/server.log`);
    status = 1;
  } finally {
    const shot = path.join(binary, 'test-artifacts/browser', `${name}.png`);
    await page.screenshot({ path: shot, fullPage }).catch(() => {});
    console.log(`screenshot: ${shot}`);
    await browser.close();
    server.kill('SIGTERM');
    await new Promise((resolve) => server.once('exit', resolve));
    if (status === 0) fs.rmSync(dir, { recursive: true, force: true });
  }
  process.exit(status);
}

// Waits until the page's mission shows a final status.
export async function waitForEnd(page, timeout = 60000) {
  await page.waitForFunction(() => /^(succeeded|partially_succeeded|failed|cancelled|interrupted)$/
    .test(document.getElementById('view').dataset.status || ''), { timeout });
  return page.evaluate(() => document.getElementById('view').dataset.status);
}
