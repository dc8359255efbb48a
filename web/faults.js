// A fault as the API takes it (docs/architecture.md, "Faults"), edited with
// the fields its type needs and choices from the world's own names.
import { el } from './dom.js';

const FIELDS = {
  block_path: ['corridor'],
  close_door: ['door'],
  noise: ['room', 'snr_db'],
  motor: ['wheel', 'factor'],
  kidnap: ['to'],
  clear: ['fault'],
};

function choices(name, values, field) {
  return el('select', { name, 'data-field': field }, values.map((v) => el('option', { value: v }, v)));
}

function input(name, attrs, field) {
  return el('input', { name, 'data-field': field, ...attrs });
}

// The name the API gives a fault's field in its errors: "faults[0].door" in
// a spec, "door" in POST /faults.
function fieldName(prefix, key) {
  return prefix ? `${prefix}.${key}` : key;
}

function control(world, name, prefix) {
  const field = (key) => fieldName(prefix, key);
  switch (name) {
    case 'corridor': return choices(name, world.corridors.map((c) => c.name), field('from'));
    case 'door': return choices(name, world.doors.map((d) => d.name), field('door'));
    case 'room': return choices(name, world.rooms.map((r) => r.name), field('room'));
    case 'to': return choices(name, world.waypoints.map((w) => w.name), field('to'));
    case 'wheel': return choices(name, ['left', 'right'], field('wheel'));
    case 'snr_db': return input(name, { type: 'number', step: 'any', value: '-5' }, field('snr_db'));
    case 'factor': return input(name, { type: 'number', step: 'any', value: '0.3' }, field('factor'));
    default: return input(name, { placeholder: 'f1' }, field(name));
  }
}

// Fields for one fault; `field` is the name the API gives it in errors
// ("faults[0]" in a spec, "" for POST /faults). `types` limits the choice.
export function faultEditor(world, field, types = Object.keys(FIELDS)) {
  const specific = el('span', { class: 'fault-fields' });
  const type = choices('type', types, fieldName(field, 'type'));
  const at = input('at', { type: 'number', step: 'any', min: '0', placeholder: 'now' }, fieldName(field, 'at'));
  const showFields = () => specific.replaceChildren(...FIELDS[type.value].map((name) =>
    el('label', {}, `${name} `, control(world, name, field))));
  type.addEventListener('change', showFields);
  showFields();
  const editor = el('span', { class: 'fault', 'data-field': field || undefined },
    el('label', {}, 'type ', type), specific, el('label', {}, 'at ', at));
  editor.fault = () => faultOf(world, editor);
  return editor;
}

function faultOf(world, editor) {
  const value = (name) => editor.querySelector(`[name="${name}"]`)?.value;
  const fault = { type: value('type') };
  if (value('at')) fault.at = Number(value('at'));
  if (fault.type === 'block_path') {
    const corridor = world.corridors.find((c) => c.name === value('corridor'));
    fault.from = corridor.from;
    fault.to = corridor.to;
  }
  for (const name of ['door', 'room', 'to', 'wheel', 'fault']) if (value(name) !== undefined) fault[name] = value(name);
  for (const name of ['snr_db', 'factor']) if (value(name) !== undefined) fault[name] = Number(value(name));
  return fault;
}
