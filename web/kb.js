// The mission's knowledge base (propositions, fluents, goals), read from the
// KB endpoints while the mission runs; after its end they serve its last
// state, which the page reads once more.
import { api } from './api.js';
import { clear, el } from './dom.js';

const RESOURCES = ['propositions', 'fluents', 'goals'];

function itemText(item) {
  if (typeof item === 'string') return item;
  return `${item.head} = ${item.value}`;  // a fluent
}

// The resource's own list (`propositions`, `fluents`, `goals`); a derived
// fact (from the domain's :derived rules, read-only) is marked as such.
function listOf(body, resource) {
  const items = body[resource] || [];
  const derived = new Set(body.derived || []);
  return el('ul', {}, items.map((i) => el('li', derived.has(i) ? { class: 'derived', title: 'derived: read-only' } : {},
    el('code', {}, itemText(i)))));
}

export function kbBrowser(id) {
  const panes = Object.fromEntries(RESOURCES.map((r) => [r, el('div', { class: `kb-${r}` })]));
  const note = el('p', { class: 'kb-note' });
  let timer = null;
  const refresh = async () => {
    try {
      const bodies = await Promise.all(RESOURCES.map((r) => api(`/missions/${id}/kb/${r}`)));
      RESOURCES.forEach((r, i) => clear(panes[r], listOf(bodies[i], r)));
      note.textContent = `read at ${new Date().toLocaleTimeString()}`;
    } catch (failure) {
      note.textContent = failure.message;
    }
  };
  refresh();
  return {
    node: el('div', { class: 'kb' }, note,
      RESOURCES.map((r) => el('details', { open: r !== 'fluents' }, el('summary', {}, r), panes[r]))),
    refreshSoon() {
      clearTimeout(timer);
      timer = setTimeout(refresh, 300);
    },
    async finished() {
      clearTimeout(timer);
      await refresh();
      note.textContent = `the mission has ended: its knowledge base as it was at the end (${note.textContent})`;
    },
  };
}
