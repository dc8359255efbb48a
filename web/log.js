// The event log: one row per event, appended as they come; the filters only
// hide rows (a CSS class on the table), so filtering costs no re-render.
import { el } from './dom.js';

const CATEGORIES = ['action', 'kb', 'sim', 'fault', 'mission'];

function category(type) {
  if (type.startsWith('action_') || type === 'precondition_false') return 'action';
  if (type.startsWith('fault_')) return 'fault';
  if (type.startsWith('sim_')) return 'sim';
  if (/^(fact|fluent|instance|metric|timed_literal)_|^goal_(added|removed)$/.test(type)) return 'kb';
  return 'mission';
}

function summary(data) {
  const main = data.action || data.fact || data.fluent || data.goal || data.detail || data.reason;
  const text = main ? `${main}${data.value !== undefined ? ` = ${data.value}` : ''}` : JSON.stringify(data);
  return text.length > 400 ? `${text.slice(0, 400)}…` : text;
}

export function eventLog() {
  const rows = el('tbody');
  const table = el('table', { class: 'events' },
    el('thead', {}, el('tr', {}, ['seq', 'sim', 'type', 'what'].map((h) => el('th', {}, h)))), rows);
  const filters = el('div', { class: 'log-filters' }, CATEGORIES.map((c) => el('label', {},
    el('input', { type: 'checkbox', checked: true, name: c,
      onchange: (e) => table.classList.toggle(`hide-${c}`, !e.target.checked) }), ` ${c}`)));
  return {
    node: el('div', {}, filters, el('div', { class: 'log-scroll' }, table)),
    category,
    add(e) {
      rows.append(el('tr', { class: category(e.type), 'data-seq': e.seq, 'data-type': e.type },
        el('td', { class: 'num' }, e.seq), el('td', { class: 'num' }, e.sim_time.toFixed(1)),
        el('td', {}, e.type), el('td', {}, summary(e.data))));
    },
  };
}
