// The mission's knowledge base (propositions, fluents, goals), read from the
// KB endpoints while the mission runs. They close with the mission, so after
// its end the page keeps the last state it read and says so.
import { api } from './api.js';
import { clear, el } from './dom.js';

const RESOURCES = ['propositions', 'fluents', 'goals'];

function itemText(item) {
  if (typeof item === 'string') return item;
  return `${item.head} = ${item.value}`;  // a fluent
}

function listOf(body) {
  const items = Object.values(body).find(Array.isArray) || [];
  return el('ul', {}, items.map((i) => el('li', {}, el('code', {}, itemText(i)))));
}

export function kbBrowser(id) {
  const panes = Object.fromEntries(RESOURCES.map((r) => [r, el('div', { class: `kb-${r}` })]));
  const note = el('p', { class: 'kb-note' });
  let timer = null;
  const refresh = async () => {
    try {
      const bodies = await Promise.all(RESOURCES.map((r) => api(`/missions/${id}/kb/${r}`)));
      RESOURCES.forEach((r, i) => clear(panes[r], listOf(bodies[i])));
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
    finished() {
      clearTimeout(timer);
      note.textContent = `${note.textContent ? `${note.textContent}: ` : ''}the mission has ended, so its knowledge base is closed; `
        + 'this is the last state the page read (the problem of each plan is under Plan).';
    },
  };
}
