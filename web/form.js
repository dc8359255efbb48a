// The new mission form (/ui/new): a spec built from the world's own rooms and
// names; the API's 400/422 is shown beside the field it names.
import { api, ApiFailure } from './api.js';
import { clear, el } from './dom.js';
import { faultEditor } from './faults.js';

// "faults[1].door" → "faults[1]" → "faults": the nearest field the form shows.
function fieldElement(form, field) {
  for (let name = field; name; name = name.replace(/(\.[^.[\]]*|\[[0-9]+\])$/, '')) {
    const node = form.querySelector(`[data-field="${CSS.escape(name)}"]`);
    if (node) return node;
    if (!/[.[]/.test(name)) break;
  }
  return null;
}

export function showApiError(form, failure) {
  for (const old of form.querySelectorAll('.field-error')) old.remove();
  const error = failure instanceof ApiFailure ? failure.error : { message: String(failure) };
  const where = error.line ? ` (line ${error.line}, column ${error.column})` : '';
  const message = el('p', { class: 'field-error', role: 'alert', 'data-error-for': error.field || '' },
    `${error.message}${where}`);
  const field = error.field && fieldElement(form, error.field);
  if (field) (field.closest('label, fieldset') || field).after(message);
  else form.prepend(message);
}

function goalChoices(world) {
  // The exam reminder's goal: tell the students in each room.
  return world.rooms.map((room) => el('label', { class: 'goal' },
    el('input', { type: 'checkbox', name: 'goal', value: `(notified ${room.waypoint})` }),
    ` ${room.label || room.name} (notified ${room.waypoint})`));
}

function specOf(form, faults) {
  const v = (name) => form.elements[name].value;
  const spec = { world: v('world'), replan: { strategy: v('strategy'), max_replans: Number(v('max_replans')) } };
  const goals = [...form.querySelectorAll('input[name=goal]:checked')].map((g) => g.value);
  const typed = v('extra_goals').split('\n').map((g) => g.trim()).filter(Boolean);
  // A mission said in words makes its own goals (the API refuses both).
  if (v('text').trim()) spec.text = v('text');
  else if (goals.length + typed.length) spec.goals = [...goals, ...typed];
  if (faults.children.length) spec.faults = [...faults.children].map((f) => f.querySelector('.fault').fault());
  const [width, height] = v('size').split('x').map(Number);
  spec.render = { video: form.elements.video.checked, snapshot_every_s: Number(v('snapshot_every_s')),
    width, height, antialiasing: form.elements.antialiasing.checked };
  if (v('seed')) spec.seed = Number(v('seed'));
  if (v('problem').trim()) spec.problem = v('problem');
  if (v('domain').trim()) spec.domain = v('domain');
  return spec;
}

function faultList(world) {
  const list = el('ol', { class: 'faults' });
  const add = el('button', { type: 'button', onclick: () => {
    const row = el('li', {}, faultEditor(world, `faults[${list.children.length}]`, ['block_path', 'close_door', 'noise', 'motor', 'kidnap']),
      el('button', { type: 'button', class: 'remove', onclick: () => row.remove() }, 'remove'));
    list.append(row);
  } }, 'Add fault');
  return { list, add };
}

// "Say it": as the user types, the server reads the sentence
// (POST /missions/parse) and the goals it makes, or why it cannot, show
// beneath; the newest answer wins.
function sentenceField(form) {
  const text = el('textarea', { name: 'text', rows: 2,
    placeholder: 'Remind rooms 1, 3 and 5 that the exam ends in 15 minutes, then go back to the dock.' });
  const reading = el('div', { class: 'text-reading', 'aria-live': 'polite' });
  let timer = null;
  let asked = 0;
  text.addEventListener('input', () => {
    clearTimeout(timer);
    timer = setTimeout(async () => {
      const ask = ++asked;
      if (!text.value.trim()) return clear(reading);
      try {
        const { spec } = await api('/missions/parse', {
          method: 'POST', body: { world: form.elements.world.value, text: text.value } });
        if (ask !== asked) return;
        const order = (spec.goal_order || []).map(([a, b]) => el('li', { class: 'order' }, `${a} before ${b}`));
        clear(reading, el('ul', { class: 'understood' },
          (spec.from_text.understood || []).map((g) => el('li', {}, g)), order));
      } catch (failure) {
        if (ask !== asked) return;
        const error = failure instanceof ApiFailure ? failure.error : { message: String(failure) };
        const readings = (error.readings || []).map((r) => el('li', {}, r));
        clear(reading, el('p', { class: 'not-understood' }, error.message), el('ul', {}, readings));
      }
    }, 150);
  });
  return el('fieldset', { 'data-field': 'text' }, el('legend', {}, 'Say it (instead of picking goals)'), text, reading);
}

function field(label, name, control) {
  return el('label', { 'data-field': name }, `${label} `, control);
}

async function fillForWorld(form, body, worldName) {
  const world = await api(`/worlds/${encodeURIComponent(worldName)}`);
  const faults = faultList(world);
  clear(body, sentenceField(form),
    el('fieldset', { 'data-field': 'goals' }, el('legend', {}, 'Goals'), goalChoices(world),
      field('more goals, one a line', 'extra_goals', el('textarea', { name: 'extra_goals', rows: 2 }))),
    field('strategy', 'replan.strategy', el('select', { name: 'strategy' },
      ['on_failure', 'validate', 'none'].map((s) => el('option', { value: s }, s)))),
    field('max re-plans', 'replan.max_replans', el('input', { name: 'max_replans', type: 'number', value: 5 })),
    el('fieldset', { 'data-field': 'faults' }, el('legend', {}, 'Faults'), faults.list, faults.add),
    el('fieldset', { 'data-field': 'render' }, el('legend', {}, 'Render'),
      field('video', 'render.video', el('input', { name: 'video', type: 'checkbox' })),
      field('size', 'render.width', el('select', { name: 'size' },
        ['640x480', '1280x720'].map((size) => el('option', { value: size }, size.replace('x', ' × '))))),
      field('antialiasing', 'render.antialiasing', el('input', { name: 'antialiasing', type: 'checkbox', checked: true })),
      field('snapshot every (s, 0 none)', 'render.snapshot_every_s',
        el('input', { name: 'snapshot_every_s', type: 'number', step: 'any', value: 0 }))),
    field('seed', 'seed', el('input', { name: 'seed', type: 'number', placeholder: '1' })),
    el('details', {}, el('summary', {}, 'Own PDDL (domain and problem, both or neither)'),
      field('domain', 'domain', el('textarea', { name: 'domain', rows: 6 })),
      field('problem', 'problem', el('textarea', { name: 'problem', rows: 6 }))));
  return faults.list;
}

export async function showMissionForm(view) {
  const { worlds } = await api('/worlds');
  const worldSelect = el('select', { name: 'world' }, worlds.map((w) => el('option', { value: w.name }, w.name)));
  worldSelect.value = worlds.some((w) => w.name === 'campus') ? 'campus' : worlds[0]?.name;
  const body = el('div');
  const form = el('form', { class: 'new-mission' }, field('world', 'world', worldSelect), body,
    el('button', { type: 'submit' }, 'Start mission'));
  let faults = await fillForWorld(form, body, worldSelect.value);
  worldSelect.addEventListener('change', async () => { faults = await fillForWorld(form, body, worldSelect.value); });
  form.addEventListener('submit', async (e) => {
    e.preventDefault();
    try {
      const mission = await api('/missions', { method: 'POST', body: specOf(form, faults) });
      location.assign(`/ui/missions/${mission.id}`);
    } catch (failure) {
      showApiError(form, failure);
    }
  });
  clear(view, el('h1', {}, 'New mission'), form);
}
