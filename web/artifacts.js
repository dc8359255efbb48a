// What a finished mission leaves: its video (played with Range requests),
// its snapshots, and every artifact (problems, plans, plan graphs, WAVs,
// transcript) to download; WAVs also play in place.
import { api, mediaUrl } from './api.js';
import { el } from './dom.js';

async function artifactItem(a) {
  if (a.removed_at) return el('li', {}, `${a.name} (removed at ${a.removed_at})`);
  const url = await mediaUrl(a.url);
  return el('li', { 'data-kind': a.kind }, el('a', { href: url, download: a.name }, a.name),
    ` ${a.kind} at ${a.sim_time.toFixed(1)} s`, a.kind === 'audio' ? el('audio', { controls: true, preload: 'none', src: url }) : '');
}

export async function finishedArtifacts(id) {
  const { artifacts } = await api(`/missions/${id}/artifacts`);
  const live = artifacts.filter((a) => !a.removed_at);
  const video = live.some((a) => a.kind === 'video')
    ? el('video', { class: 'mission-video', controls: true, preload: 'auto', src: await mediaUrl(`/missions/${id}/video`) })
    : el('p', {}, 'No video: the mission did not ask for one (render.video).');
  const shots = live.filter((a) => a.kind === 'snapshot');
  const gallery = el('div', { class: 'gallery' }, await Promise.all(shots.map(async (s) =>
    el('figure', {}, el('img', { src: await mediaUrl(s.url), alt: s.name, width: 240 }),
      el('figcaption', {}, `${s.sim_time.toFixed(1)} s`)))));
  const files = el('ul', { class: 'artifacts' }, await Promise.all(artifacts.map(artifactItem)));
  return [el('h2', {}, 'Video'), video, el('h2', {}, 'Snapshots'), gallery, el('h2', {}, 'Artifacts'), files];
}
