// The API's 400 for a field out of range shows next to that field of the form.
import { browserTest, check } from './harness.mjs';

browserTest('form_error', async ({ page, url }) => {
  await page.goto(`${url}/ui/new`);
  await page.waitForSelector('input[name=max_replans]');
  await page.$eval('input[name=max_replans]', (input) => { input.value = '5000'; });
  await page.click('form.new-mission button[type=submit]');
  await page.waitForSelector('.field-error');
  const placed = await page.$eval('.field-error', (error) => ({
    field: error.dataset.errorFor,
    text: error.textContent,
    besideIt: error.previousElementSibling?.dataset.field,
  }));
  console.log(`error shown: ${JSON.stringify(placed)}`);
  check(placed.field === 'replan.max_replans', 'the error names replan.max_replans');
  check(placed.besideIt === 'replan.max_replans', 'it is shown right after that field');
  check(page.url().endsWith('/ui/new'), 'no mission was made');
});
