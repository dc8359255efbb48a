// The missions list (/): newest first, filtered by status and world, kept
// current by polling (one request a second, whatever the number of missions).
import { api } from './api.js';
import { badge, clear, el, seconds } from './dom.js';

const STATUSES = ['queued', 'planning', 'executing', 'replanning', 'succeeded',
  'partially_succeeded', 'failed', 'cancelled', 'interrupted'];
const POLL_MS = 1000;

function wallDuration(m) {
  if (!m.started_at) return null;
  const end = m.finished_at ? Date.parse(m.finished_at) : Date.now();
  return (end - Date.parse(m.started_at)) / 1000;
}

function achieved(goals) {
  const done = goals.filter((g) => g.status === 'achieved').length;
  return `${done}/${goals.length}`;
}

function missionRow(m) {
  return el('tr', { 'data-id': m.id, 'data-status': m.status },
    el('td', {}, el('a', { href: `/ui/missions/${m.id}` }, m.id)),
    el('td', {}, badge(m.status)),
    el('td', {}, m.world),
    el('td', { class: 'num' }, achieved(m.goals)),
    el('td', { class: 'num' }, m.replans),
    el('td', { class: 'num' }, seconds(m.sim_duration)),
    el('td', { class: 'num' }, seconds(wallDuration(m))),
    el('td', {}, m.created_at));
}

function filterForm(onChange) {
  const status = el('select', { name: 'status', onchange: onChange },
    el('option', { value: '' }, 'any status'), STATUSES.map((s) => el('option', { value: s }, s)));
  const world = el('input', { name: 'world', placeholder: 'world', onchange: onChange });
  return el('form', { class: 'filters', onsubmit: (e) => { e.preventDefault(); onChange(); } },
    el('label', {}, 'Status ', status), el('label', {}, 'World ', world));
}

export function renderMissions(body, missions) {
  const rows = document.createDocumentFragment();
  for (const m of missions) rows.append(missionRow(m));
  body.replaceChildren(rows);
}

export function showMissionList(view) {
  const body = el('tbody');
  const total = el('p', { class: 'total' });
  let filters;
  let shown = '';
  const refresh = async () => {
    const query = new URLSearchParams({ limit: '1000' });
    for (const [k, v] of new FormData(filters)) if (v) query.set(k, v);
    const list = await api(`/missions?${query}`);
    const text = JSON.stringify(list);
    if (text === shown) return;  // unchanged: keep the rows (and the reader's place)
    shown = text;
    const started = performance.now();
    renderMissions(body, list.missions);
    total.textContent = `${list.total} missions`;
    body.getBoundingClientRect();  // the layout, due at the next frame anyway, done now so it is timed
    view.dataset.renderMs = (performance.now() - started).toFixed(1);
  };
  filters = filterForm(refresh);
  clear(view, el('h1', {}, 'Missions'), filters, total,
    el('table', { class: 'missions' },
      el('thead', {}, el('tr', {}, ['id', 'status', 'world', 'goals', 're-plans', 'sim', 'wall', 'created']
        .map((h) => el('th', {}, h)))), body));
  const poll = () => refresh().catch(() => {}).finally(() => setTimeout(poll, POLL_MS));
  poll();
}
