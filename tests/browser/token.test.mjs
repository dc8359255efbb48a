// A server with --token: the page opens, asks for the token when the API
// answers 401, keeps it in the tab's sessionStorage and sends it from then on:
// the mission page's event stream and its map (a blob) come with it.
import { browserTest, check, waitForEnd } from './harness.mjs';

const TOKEN = 's3cret-token';

browserTest('token', async ({ page, url }) => {
  await page.goto(`${url}/`);
  await page.waitForSelector('#token-form:not([hidden])', { timeout: 10000 });
  check(await page.$$eval('table.missions tbody tr', (rows) => rows.length) === 0, 'nothing listed without the token');
  await page.type('#token', TOKEN);
  await Promise.all([page.waitForNavigation(), page.click('#token-form button')]);
  await page.waitForFunction(() => document.querySelector('.total')?.textContent === '0 missions', { timeout: 10000 });
  check(await page.evaluate(() => sessionStorage.getItem('plansim.token')) === TOKEN, 'kept in sessionStorage');
  check(await page.evaluate(() => localStorage.length) === 0, 'nothing in localStorage');

  const created = await fetch(`${url}/missions`, { method: 'POST', body: JSON.stringify({ goals: ['(notified wp1)'] }),
    headers: { 'Content-Type': 'application/json', Authorization: `Bearer ${TOKEN}` } });
  const mission = await created.json();
  await page.goto(`${url}/ui/missions/${mission.id}`);
  check(await waitForEnd(page) === 'succeeded', 'the mission page follows it to its end');
  check((await page.$eval('.overlay image', (i) => i.getAttribute('href'))).startsWith('blob:'), 'the map came as a blob');
}, { serverFlags: ['--token', TOKEN] });
