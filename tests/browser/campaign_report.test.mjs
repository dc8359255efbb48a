// A campaign's report page as a person opens it: a small study of the three
// re-planning strategies on the campus (real physics, faults drawn at random)
// runs on the server, then /campaigns/{id}/report.html shows a row per
// variant and the four plots, styled (its own inline style is allowed by the
// page's CSP). The screenshot is the README's picture of a report.
import { browserTest, check, post } from './harness.mjs';

const SEEDS = 3;

const campaign = {
  name: 'strategies, browser test',
  seed: 1,
  template: {
    world: 'campus',
    goals: ['(notified wp1)', '(notified wp2)'],
    faults: [
      { type: 'block_path', corridor: 'random', at: { uniform: [0, 30] }, probability: 0.8 },
      { type: 'noise', room: 'random', snr_db: { uniform: [-10, 10] }, probability: 0.5 },
    ],
  },
  seeds: { from: 1, count: SEEDS },
  variants: ['none', 'on_failure', 'validate'].map((strategy) => ({ name: strategy, patch: { replan: { strategy } } })),
};

browserTest('campaign_report', async ({ page, url }) => {
  const { id } = await post(`${url}/campaigns`, campaign);
  const t0 = Date.now();
  let state;
  do {
    await new Promise((resolve) => setTimeout(resolve, 500));
    state = await (await fetch(`${url}/campaigns/${id}`)).json();
  } while (state.status !== 'finished' && Date.now() - t0 < 200000);
  console.log(`campaign ${id}: ${state.status}, ${state.done}/${state.total} missions in ${Date.now() - t0} ms`);
  check(state.status === 'finished', `the campaign finished (${JSON.stringify(state)})`);

  await page.goto(`${url}/campaigns/${id}/report.html`);
  const shown = await page.evaluate(() => ({
    rows: [...document.querySelectorAll('table')[0].querySelectorAll('tr')].slice(1).map((r) => r.cells[0].textContent),
    plots: document.querySelectorAll('figure svg').length,
    styled: getComputedStyle(document.querySelector('td')).borderTopStyle,
  }));
  console.log(`report rows ${shown.rows.join(', ')}; ${shown.plots} plots; cell border ${shown.styled}`);
  check(shown.rows.join() === 'none,on_failure,validate', 'a row per variant, in the campaign\'s order');
  check(shown.plots === 4, 'the four plots are drawn');
  check(shown.styled === 'solid', 'the page\'s own style applies');
}, { serverFlags: ['--workers', '2'] });
