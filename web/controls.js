// What the page may do to a running mission: cancel, pause/resume, inject a
// fault, add or remove a fact or goal, render a snapshot now. Each answer of
// the API, an error included, shows beside the control that asked.
import { api } from './api.js';
import { el } from './dom.js';
import { faultEditor } from './faults.js';
import { showApiError } from './form.js';

function done(form, text) {
  for (const old of form.querySelectorAll('.field-error, .done')) old.remove();
  form.append(el('span', { class: 'done', role: 'status' }, text));
}

async function answer(form, run) {
  try {
    done(form, await run());
  } catch (failure) {
    showApiError(form, failure);
  }
}

function action(label, run) {
  const form = el('form', { class: 'control' }, el('button', { type: 'submit' }, label));
  form.addEventListener('submit', (e) => {
    e.preventDefault();
    answer(form, run);
  });
  return form;
}

function kbUpdate(id, item) {
  const text = el('input', { name: item, 'data-field': item, size: 22,
    placeholder: item === 'fact' ? '(visited wp2)' : '(notified wp2)' });
  const send = (method) => async () => {
    await api(`/missions/${id}/kb/${item}s`, { method, body: { [item]: text.value } });
    return `${method === 'POST' ? 'added' : 'removed'} ${text.value}`;
  };
  const form = action(`Add ${item}`, send('POST'));
  form.prepend(text);
  form.append(el('button', { type: 'button', onclick: () => answer(form, send('DELETE')) }, `Remove ${item}`));
  return form;
}

export function controls(page, world) {
  const id = page.id;
  const post = (path, body) => api(`/missions/${id}/${path}`, { method: 'POST', body });
  const fault = faultEditor(world, '');
  const inject = action('Inject fault', async () => {
    const answer = await post('faults', fault.fault());
    return `injected ${answer.fault.id}`;
  });
  inject.prepend(fault);
  return el('section', { class: 'controls' },
    action('Cancel', async () => { await post('cancel'); return 'cancelling'; }),
    action('Pause', async () => { await post('pause'); return 'paused'; }),
    action('Resume', async () => { await post('resume'); return 'resumed'; }),
    action('Snapshot now', async () => {
      const shot = await post('snapshots');
      page.showSnapshot(shot);
      return `snapshot ${shot.n} at ${shot.sim_time.toFixed(1)} s`;
    }),
    inject, kbUpdate(id, 'fact'), kbUpdate(id, 'goal'));
}
