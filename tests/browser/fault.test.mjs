// A fault injected from the mission page (the door of exam room 3 closed)
// shows on the map and in the event log; pause and resume work from the
// page too, holding the mission while it is poked.
import { browserTest, check, post } from './harness.mjs';

browserTest('fault', async ({ page, url }) => {
  const mission = await post(`${url}/missions`, { goals: ['(notified wp3)', '(notified wp4)', '(notified wp1)'], render: { video: false } });
  await page.goto(`${url}/ui/missions/${mission.id}`);
  await page.waitForSelector('.controls');
  // Only a running mission can be paused (409 while it is queued).
  await page.waitForFunction(() => /^(planning|executing|replanning)$/.test(document.getElementById('view').dataset.status),
    { timeout: 15000 });
  const pause = await page.$$('form.control button[type=submit]');
  await pause[1].click();  // Pause
  await page.waitForSelector('.events tr[data-type=mission_paused]', { timeout: 15000 });
  await page.select('.fault select[name=type]', 'close_door');
  await page.select('.fault select[name=door]', 'door3');
  await page.click('.fault ~ button[type=submit]');
  await page.waitForSelector('.control .done', { timeout: 5000 });
  await (await page.$$('form.control button[type=submit]'))[2].click();  // Resume
  await page.waitForSelector('.events tr[data-type=fault_injected]', { timeout: 15000 });
  await page.waitForSelector('.overlay .door.closed[data-door=door3]', { timeout: 5000 });
  const logged = await page.$eval('.events tr[data-type=fault_injected]', (r) => r.textContent);
  check(logged.includes('fault_injected'), `the log row: ${logged}`);
  await page.waitForSelector('.events tr[data-type=mission_resumed]', { timeout: 15000 });
  // The log's filter hides the fault rows and shows them again.
  await page.click('.log-filters input[name=fault]');
  check(await page.$eval('.events tr[data-type=fault_injected]', (r) => getComputedStyle(r).display) === 'none', 'filtered out');
  await page.click('.log-filters input[name=fault]');
  await page.click('form.control button[type=submit]');  // Cancel: the rest of the mission is not needed
});
