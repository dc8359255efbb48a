// A mission submitted through the form (a goal, a noisy room among its
// faults) runs to its end on its page, which updates from the event stream
// without a reload: the map's robot moves, the Gantt chart fills, the goal is
// achieved. Measures the mission page's first
// paint and how long live events take to reach it.
import { browserTest, check, measured, waitForEnd } from './harness.mjs';

const FIRST_PAINT_MS = 300;
const LATENCY_MS = 200;

function median(values) {
  const sorted = [...values].sort((a, b) => a - b);
  return sorted[Math.floor(sorted.length / 2)];
}

browserTest('mission_live', async ({ page, url }) => {
  await page.goto(`${url}/ui/new`);
  await page.waitForSelector('input[name=goal][value="(notified wp1)"]');
  await page.click('input[name=goal][value="(notified wp1)"]');
  // A noisy exam room 3, from the form's fault list: drawn on the map from the spec.
  await page.click('fieldset[data-field=faults] > button');
  await page.select('ol.faults select[name=type]', 'noise');
  await page.select('ol.faults select[name=room]', 'room3');
  await Promise.all([page.waitForNavigation(), page.click('form.new-mission button[type=submit]')]);
  check(/\/ui\/missions\/m[0-9]+$/.test(page.url()), `the form leads to the mission page: ${page.url()}`);
  await page.evaluate(() => { window.sameDocument = true; });
  check(await waitForEnd(page) === 'succeeded', 'the mission succeeds');
  check(await page.evaluate(() => window.sameDocument === true), 'the page was not reloaded');
  await page.waitForSelector('.goals .goal.achieved');
  check(await page.$('.overlay .robot[data-at="wp1"]'), 'the robot is drawn at wp1');
  check(await page.$('.overlay .room.noisy[data-room=room3]'), 'room 3 is drawn noisy');
  const spec = await page.$eval('pre.spec-text', (pre) => JSON.parse(pre.textContent));
  check(spec.faults.length === 1 && spec.faults[0].room === 'room3' && spec.faults[0].snr_db === -5,
    `the form's fault reached the spec: ${JSON.stringify(spec.faults)}`);
  check(await page.$$eval('.gantt rect.actual', (r) => r.length) > 0, 'the Gantt chart shows what ran');
  check(await page.$('.plan-graph .node'), 'the plan graph is drawn');
  check(await page.$('.events tr[data-type=mission_finished]'), 'the log ends with mission_finished');
  await page.waitForFunction(() => document.querySelector('.kb-note')?.textContent.includes('as it was at the end'));
  check(await page.$$eval('.kb-propositions li', (items) => items.some((i) => i.textContent === '(notified wp1)')),
    'after the end the knowledge base still shows its last state');

  const paint = await page.evaluate(() => ({
    fcp: performance.getEntriesByName('first-contentful-paint')[0]?.startTime,
    shown: performance.getEntriesByName('mission-shown')[0]?.startTime,
    latencies: window.plansimViewer.latencies.map((l) => l.ms),
  }));
  check(paint.latencies.length > 0, 'events arrived live');
  console.log(`live events: ${paint.latencies.length}, max ${Math.max(...paint.latencies)} ms; `
    + `the mission itself drawn at ${paint.shown.toFixed(0)} ms`);
  measured('mission page first contentful paint', paint.fcp, FIRST_PAINT_MS);
  measured('live event to the page, median', median(paint.latencies), LATENCY_MS);
});
