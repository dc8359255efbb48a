// The missions list: 1,000 missions (symbolic, so the workers clear them
// fast) render newest first with their badges, within the 500 ms,
// and the status filter narrows them.
import { browserTest, check, post } from './harness.mjs';

const MISSIONS = 1000;
const TARGET_MS = 500;

browserTest('list', async ({ page, url }) => {
  const t0 = Date.now();
  for (let i = 0; i < MISSIONS; i += 50)
    await Promise.all(Array.from({ length: 50 }, () => post(`${url}/missions`, { world: 'exam_symbolic', goals: ['(notified wp1)'] })));
  console.log(`${MISSIONS} missions posted in ${Date.now() - t0} ms`);
  // Measured once the workers are done: on 2 cores they would take the CPU the page is timed on.
  for (let health; (health = await (await fetch(`${url}/health`)).json()).queued + health.running > 0;)
    await new Promise((resolve) => setTimeout(resolve, 100));
  console.log(`${MISSIONS} missions run by ${Date.now() - t0} ms`);
  await page.goto(`${url}/`);
  await page.waitForFunction((n) => document.querySelectorAll('table.missions tbody tr').length === n, { timeout: 20000 }, MISSIONS);
  const rendered = await page.evaluate(() => Number(document.getElementById('view').dataset.renderMs));
  const ids = await page.$$eval('table.missions tbody tr', (rows) => rows.map((r) => r.dataset.id));
  check(ids[0] === 'm001000' && ids.at(-1) === 'm000001', `newest first: ${ids[0]} … ${ids.at(-1)}`);
  check(await page.$('table.missions .badge'), 'status badges');
  console.log(`list of ${MISSIONS} missions rendered in ${rendered.toFixed(1)} ms (target < ${TARGET_MS} ms)`);
  check(rendered < TARGET_MS, `${MISSIONS} missions render in < ${TARGET_MS} ms`);
  await page.select('select[name=status]', 'succeeded');
  await page.waitForFunction(() => {
    const rows = [...document.querySelectorAll('table.missions tbody tr')];
    return rows.length > 0 && rows.every((r) => r.dataset.status === 'succeeded');
  }, { timeout: 20000 });
}, { serverFlags: ['--queue', '2000'], fullPage: false });
