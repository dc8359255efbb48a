// A mission that asks for a video: once it ends, the page's player loads it
// (with Range requests, straight from the API) and it plays.
import { browserTest, check, post, waitForEnd } from './harness.mjs';

browserTest('video', async ({ page, url }) => {
  const mission = await post(`${url}/missions`, { goals: ['(notified wp1)'], render: { video: true, width: 320, height: 240 } });
  await page.goto(`${url}/ui/missions/${mission.id}`);
  await waitForEnd(page, 90000);
  await page.waitForSelector('video.mission-video', { timeout: 10000 });
  await page.waitForFunction(() => document.querySelector('video.mission-video').readyState >= 2, { timeout: 15000 });
  const start = await page.evaluate(async () => {
    const video = document.querySelector('video.mission-video');
    video.muted = true;
    await video.play();
    return video.currentTime;
  });
  await page.waitForFunction((t) => document.querySelector('video.mission-video').currentTime > t + 0.3, { timeout: 10000 }, start);
  const state = await page.evaluate(() => {
    const v = document.querySelector('video.mission-video');
    return { readyState: v.readyState, currentTime: v.currentTime, duration: v.duration };
  });
  console.log(`video: readyState ${state.readyState}, currentTime ${state.currentTime.toFixed(2)} s of ${state.duration.toFixed(2)} s`);
  check(state.readyState >= 2, 'the video has data');
});
