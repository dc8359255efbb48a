// Issue 19, item 4: the form's sentence box shows the goals the server reads
// from it as the user types, and why it cannot when it cannot; the mission
// submitted from it runs those goals.
import { browserTest, check } from './harness.mjs';

browserTest('form_text', async ({ page, url }) => {
  await page.goto(`${url}/ui/new`);
  await page.waitForSelector('textarea[name=text]');
  await page.type('textarea[name=text]', 'Remind rooms 1 and 3 that the exam ends in 15 minutes, then go to the dock.');
  await page.waitForFunction(() => document.querySelectorAll('.text-reading .understood li:not(.order)').length === 3);
  const understood = await page.$$eval('.text-reading .understood li', (items) => items.map((i) => i.textContent));
  console.log(`understood: ${JSON.stringify(understood)}`);
  check(understood[0] === 'notify Room 1 (15 minutes)', 'room 1 is notified with the sentence\'s minutes');
  check(understood.some((t) => t === 'go to Dock'), 'the robot ends at the dock');
  check(understood.some((t) => t.includes('before (robot_at kenny dock)')), 'the dock comes after the rooms');

  await page.$eval('textarea[name=text]', (t) => { t.value = ''; });
  await page.type('textarea[name=text]', 'Notify room 9.');
  await page.waitForSelector('.text-reading .not-understood');
  const refused = await page.$eval('.text-reading .not-understood', (p) => p.textContent);
  console.log(`refused: ${refused}`);
  check(refused.includes('"room 9"') && refused.includes('room 5'), 'the refusal names room 9 and suggests room 5');

  await page.$eval('textarea[name=text]', (t) => { t.value = ''; });
  await page.type('textarea[name=text]', 'Notify room 1.');
  await page.waitForFunction(() => document.querySelector('.text-reading .understood li')?.textContent === 'notify Room 1 (5 minutes)');
  await page.click('form.new-mission button[type=submit]');
  await page.waitForFunction(() => location.pathname.startsWith('/ui/missions/'));
  const id = page.url().split('/').pop();
  const mission = await page.evaluate(async (path) => (await fetch(path)).json(), `/missions/${id}`);
  check(JSON.stringify(mission.spec.goals) === '["(notified wp1)"]', 'the mission runs the goal said');
  check(mission.spec.from_text.text === 'Notify room 1.', 'its record keeps the sentence');
});
