// Text a mission brings is shown as text, never run: a problem whose comment
// holds <script>…</script> shows it verbatim in the mission's spec; an object
// named so is refused at submission (a PDDL name starts with a letter), the
// error quoting it; and a goal naming one comes back in the API's error,
// shown as text beside the field.
import fs from 'node:fs';
import path from 'node:path';
import { browserTest, check, post, waitForEnd } from './harness.mjs';

const source = process.env.PLANSIM_SOURCE_DIR || path.resolve(new URL('.', import.meta.url).pathname, '../..');
const SCRIPT = '<script>window.injected=true</script>';

async function noScriptRan(page) {
  const scripts = await page.$$eval('script', (list) => list.map((s) => s.getAttribute('src')));
  check(scripts.length === 1 && scripts[0] === '/web/app.js', `only the viewer's script: ${scripts}`);
  check(await page.evaluate(() => window.injected === undefined), 'the injected script did not run');
}

browserTest('pddl_text', async ({ page, url }) => {
  const pddl = (f) => fs.readFileSync(path.join(source, 'pddl/exam_reminder', f), 'utf8');
  const named = await fetch(`${url}/missions`, { method: 'POST', headers: { 'Content-Type': 'application/json' },
    body: JSON.stringify({ world: 'exam_symbolic', domain: pddl('domain_distance.pddl'),
      problem: pddl('problem_distance.pddl').replace('(:objects', `(:objects ${SCRIPT}`), goals: ['(notified wp1)'] }) });
  const refusal = await named.json();
  console.log(`an object named so: ${named.status} ${refusal.error.message}`);
  check(named.status === 422 && refusal.error.field === 'problem' && refusal.error.message.includes(SCRIPT),
    'the name is refused at submission, quoted');

  const mission = await post(`${url}/missions`, { world: 'exam_symbolic', domain: pddl('domain_distance.pddl'),
    problem: pddl('problem_distance.pddl').replace('(:objects', `; ${SCRIPT}\n  (:objects`), goals: ['(notified wp1)'] });
  await page.goto(`${url}/ui/missions/${mission.id}`);
  check(await waitForEnd(page) === 'succeeded', 'a comment is no part of the model');
  check((await page.$eval('pre.spec-text', (pre) => pre.textContent)).includes(SCRIPT), 'the spec shows it as text');
  await noScriptRan(page);

  await page.goto(`${url}/ui/new`);
  await page.waitForSelector('textarea[name=extra_goals]');
  await page.type('textarea[name=extra_goals]', `(notified ${SCRIPT})`);
  await page.click('form.new-mission button[type=submit]');
  await page.waitForSelector('.field-error');
  const error = await page.$eval('.field-error', (e) => e.textContent);
  console.log(`error shown: ${error}`);
  check(error.includes('<script>'), 'the error quotes the goal as text');
  await noScriptRan(page);
});
