// A plan drawn two ways: as a Gantt chart per action (planned against what
// the dispatcher really did, failures in red, re-plans marked), and as
// ROSPlan's esterel plan graph (start/end nodes, duration, causal and
// interference edges) laid out by planned time.
import { svg } from './dom.js';

const WIDTH = 900;
const LABEL = 260;
const ROW = 24;

// The steps of plan `plan` as planned, on the mission's clock.
function plannedSteps(plan) {
  const nodes = plan.graph ? plan.graph.nodes : [];
  const steps = new Map();
  for (const n of nodes) {
    const s = steps.get(n.step) || { step: n.step, action: n.action };
    s[n.kind] = plan.sim_time + n.time;
    steps.set(n.step, s);
  }
  return [...steps.values()].sort((a, b) => a.step - b.step);
}

// actions: what was dispatched of this plan, by step: {start, end, failed}
export function drawGantt(plan, actions, replans, now) {
  const steps = plannedSteps(plan);
  const times = steps.flatMap((s) => [s.start, s.end]);
  for (const a of actions.values()) times.push(a.start, a.end ?? now);
  const t0 = Math.min(plan.sim_time, ...times);
  const t1 = Math.max(t0 + 1, ...times);
  const x = (t) => LABEL + ((t - t0) / (t1 - t0)) * (WIDTH - LABEL - 10);
  const rows = steps.map((s, i) => {
    const y = i * ROW + 20;
    const actual = actions.get(s.step);
    return svg('g', { class: 'step', 'data-step': s.step },
      svg('text', { x: 4, y: y + 14 }, s.action),
      svg('rect', { class: 'planned', x: x(s.start), y, width: Math.max(1, x(s.end) - x(s.start)), height: 8 }),
      actual && svg('rect', { class: actual.failed ? 'actual failed' : 'actual', x: x(actual.start), y: y + 10,
        width: Math.max(1, x(actual.end ?? now) - x(actual.start)), height: 8 }));
  });
  const height = steps.length * ROW + 30;
  const marks = replans.filter((t) => t >= t0 && t <= t1).map((t) => svg('g', { class: 'replan-mark' },
    svg('line', { x1: x(t), x2: x(t), y1: 0, y2: height }), svg('text', { x: x(t) + 2, y: 10 }, 're-plan')));
  const axis = [[t0, 'start'], [(t0 + t1) / 2, 'middle'], [t1, 'end']].map(([t, anchor]) =>
    svg('text', { class: 'axis', x: x(t), y: height - 2, 'text-anchor': anchor }, `${t.toFixed(0)} s`));
  return svg('svg', { class: 'gantt', width: WIDTH, height, viewBox: `0 0 ${WIDTH} ${height}` }, rows, marks, axis);
}

export function drawPlanGraph(plan) {
  if (!plan.graph) return svg('svg', { class: 'plan-graph', width: 10, height: 10 });
  const { nodes, edges } = plan.graph;
  const columns = [...new Set(nodes.map((n) => n.time))].sort((a, b) => a - b);
  const used = new Map();
  const place = new Map();
  for (const n of nodes) {
    const column = columns.indexOf(n.time);
    const row = used.get(column) || 0;
    used.set(column, row + 1);
    place.set(n.id, { x: 10 + column * 200, y: 10 + row * 46 });
  }
  const width = 10 + columns.length * 200;
  const height = 20 + Math.max(1, ...used.values()) * 46;
  const lines = edges.map((e) => {
    const a = place.get(e.from);
    const b = place.get(e.to);
    return svg('line', { class: `edge ${e.kind}`, x1: a.x + 180, y1: a.y + 16, x2: b.x, y2: b.y + 16 },
      svg('title', {}, `${e.kind} [${e.lower}, ${e.upper ?? '∞'}] ${e.reason || ''}`));
  });
  const boxes = nodes.map((n) => {
    const p = place.get(n.id);
    return svg('g', { class: `node ${n.kind}` }, svg('rect', { x: p.x, y: p.y, width: 180, height: 32, rx: 4 }),
      svg('text', { x: p.x + 4, y: p.y + 13 }, `${n.kind} ${n.action}`),
      svg('text', { x: p.x + 4, y: p.y + 27 }, `t = ${n.time.toFixed(1)}`));
  });
  return svg('svg', { class: 'plan-graph', width, height, viewBox: `0 0 ${width} ${height}` }, lines, boxes);
}
