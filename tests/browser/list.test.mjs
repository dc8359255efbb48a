// The missions list: 1,000 missions (symbolic ones, those the workers did
// not reach cancelled) render newest first with their badges, timed against
// the 500 ms, and the status filter narrows them.
import { browserTest, check, measured, post } from './harness.mjs';

const MISSIONS = 1000;
const TARGET_MS = 500;

browserTest('list', async ({ page, url }) => {
  const t0 = Date.now();
  for (let i = 0; i < MISSIONS; i += 50)
    await Promise.all(Array.from({ length: 50 }, () => post(`${url}/missions`, { world: 'exam_symbolic', goals: ['(notified wp1)'] })));
  console.log(`${MISSIONS} missions posted in ${Date.now() - t0} ms`);
  // Those still queued are cancelled and the page is timed once the workers
  // are idle: on 2 cores running them would take the CPU the page is timed on.
  for (let n = 1; n <= MISSIONS; n += 50)
    await Promise.all(Array.from({ length: 50 }, (_, i) =>
      fetch(`${url}/missions/m${String(n + i).padStart(6, '0')}/cancel`, { method: 'POST' })));
  for (let health; (health = await (await fetch(`${url}/health`)).json()).queued + health.running > 0;)
    await new Promise((resolve) => setTimeout(resolve, 100));
  console.log(`the rest cancelled, workers idle at ${Date.now() - t0} ms`);
  await page.goto(`${url}/`);
  await page.waitForFunction((n) => document.querySelectorAll('table.missions tbody tr').length === n, { timeout: 20000 }, MISSIONS);
  const rendered = await page.evaluate(() => Number(document.getElementById('view').dataset.renderMs));
  const ids = await page.$$eval('table.missions tbody tr', (rows) => rows.map((r) => r.dataset.id));
  check(ids[0] === 'm001000' && ids.at(-1) === 'm000001', `newest first: ${ids[0]} … ${ids.at(-1)}`);
  check(await page.$('table.missions .badge'), 'status badges');
  measured(`list of ${MISSIONS} missions rendered (DOM and layout)`, rendered, TARGET_MS);
  await page.select('select[name=status]', 'cancelled');
  await page.waitForFunction(() => {
    const rows = [...document.querySelectorAll('table.missions tbody tr')];
    return rows.length > 0 && rows.length < 1000 && rows.every((r) => r.dataset.status === 'cancelled');
  }, { timeout: 20000 });
}, { serverFlags: ['--queue', '2000'], fullPage: false });
