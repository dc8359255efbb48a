// The mission page (/ui/missions/{id}): the stored events first, then the
// live stream, each event folded into one state that the map, the timeline,
// the log, the goals and the KB are drawn from.
import { api, mediaUrl, streamEvents } from './api.js';
import { badge, clear, el, seconds } from './dom.js';
import { createMap } from './map.js';
import { drawGantt, drawPlanGraph } from './timeline.js';
import { eventLog } from './log.js';
import { controls } from './controls.js';
import { finishedArtifacts } from './artifacts.js';
import { kbBrowser } from './kb.js';

const ROBOT_AT = /^\(robot_at \S+ (\S+)\)$/;
// sim/'s drives and bumps say where the robot is: "wp3 from (1.20, -4.00)", "... at (3.10, 2.00)".
const SIM_POSE = /(?:from|at) \((-?[0-9.]+), (-?[0-9.]+)\)$/;
const DRIVES = /\(goto_waypoint \S+ \S+ (\S+)\)/g;

// Read by the browser tests: when each live event reached the page.
window.plansimViewer = { latencies: [] };

// The robot seen at `pose` ([x, y]); `waypoint` when it is at one.
function moveRobot(state, pose, waypoint) {
  if (!pose) return;
  state.robot = pose;
  state.robotAt = waypoint;
  const last = state.trail.at(-1);
  if (!last || last[0] !== pose[0] || last[1] !== pose[1]) state.trail.push(pose);
}

function newState(record, world) {
  const faults = new Map();
  (record.spec.faults || []).forEach((f, i) => faults.set(f.id || `spec${i}`, f));
  const start = world.robot?.start?.slice(0, 2) || null;
  return { record, status: record.status, planIndex: -1, plansSeen: 0, actions: [], byId: new Map(), replans: [],
    positions: new Map((world.waypoints || []).map((w) => [w.name, w.pose.slice(0, 2)])),
    robot: start, robotAt: null, trail: start ? [start] : [], path: [], faults, now: 0, finished: false };
}

function fold(state, e) {
  state.now = Math.max(state.now, e.sim_time);
  const d = e.data;
  switch (e.type) {
    case 'status_changed': state.status = d.to; break;
    case 'plan_found':
      state.planIndex = d.index;
      state.plansSeen = Math.max(state.plansSeen, d.index + 1);
      state.actions[d.index] = new Map();
      state.path = [...d.plan.matchAll(DRIVES)].map((m) => m[1]);
      break;
    case 'replan': state.replans.push(e.sim_time); break;
    case 'action_dispatched': {
      const action = { start: e.sim_time, end: null, failed: false };
      (state.actions[state.planIndex] ||= new Map()).set(d.step, action);
      state.byId.set(d.id, action);
      break;
    }
    case 'action_achieved': case 'action_failed': case 'precondition_false': case 'action_cancelled': {
      const action = state.byId.get(d.id);
      if (action) Object.assign(action, { end: e.sim_time, failed: e.type !== 'action_achieved' });
      break;
    }
    case 'fact_added': {
      const at = d.fact.match(ROBOT_AT);
      if (!at) break;
      moveRobot(state, state.positions.get(at[1]), at[1]);
      const reached = state.path.indexOf(at[1]);
      if (reached >= 0) state.path = state.path.slice(reached + 1);
      break;
    }
    case 'sim_navigation_started': case 'sim_bumper': {
      const pose = d.detail.match(SIM_POSE);
      if (pose) moveRobot(state, [Number(pose[1]), Number(pose[2])], null);
      break;
    }
    case 'fault_injected':
      if (d.type === 'clear') state.faults.delete(d.fault);
      else state.faults.set(d.id, d);
      break;
    case 'mission_finished': state.finished = true; state.status = d.status; break;
    default: break;
  }
}

async function storedEvents(id) {
  const events = [];
  for (let after = -1; ;) {
    const page = await api(`/missions/${id}/events?after=${after}&limit=10000`);
    events.push(...page.events);
    if (page.finished || page.events.length < 10000) return { events, after: page.next_after, finished: page.finished };
    after = page.next_after;
  }
}

function goalList(goals) {
  return el('ul', { class: 'goals' }, goals.map((g) => el('li', { class: `goal ${g.status}` },
    el('code', {}, g.goal), ' ', badge(g.status),
    g.achieved_at !== null && g.achieved_at !== undefined ? ` at ${seconds(g.achieved_at)}` : '',
    g.reason ? el('span', { class: 'reason' }, ` ${g.reason}`) : '')));
}

function planPicker(plans, chosen, onPick) {
  return el('select', { class: 'plan-picker', onchange: (e) => onPick(Number(e.target.value)) },
    plans.map((p, i) => el('option', { value: i, selected: i === chosen },
      `plan ${i} at ${seconds(p.sim_time)}: ${p.cause || ''} (${p.status || 'found'})`)));
}

class MissionPage {
  constructor(view, id) {
    this.view = view;
    this.id = id;
    this.plans = [];
    this.shownPlan = null;  // null: follow the newest
    this.pending = false;
    this.lastSeq = -1;
  }

  async start() {
    const [record, stored] = await Promise.all([api(`/missions/${this.id}`), storedEvents(this.id)]);
    const [world] = await Promise.all([api(`/worlds/${encodeURIComponent(record.world)}`), this.refreshPlans()]);
    this.state = newState(record, world);
    // A symbolic world has no geometry, so no bounds and no map.
    const mapUrl = world.bounds && await mediaUrl(`/worlds/${encodeURIComponent(record.world)}/map.png`);
    this.layout(record, world, mapUrl);
    for (const e of stored.events) this.take(e, false);
    if (this.state.plansSeen > this.plans.length) await this.refreshPlans();  // made while the events were read
    this.draw();
    performance.mark('mission-shown');
    if (!stored.finished) await this.follow();
    await this.settle();
  }

  layout(record, world, mapUrl) {
    this.header = el('div', { class: 'mission-head' });
    this.map = mapUrl && createMap(world, mapUrl);
    this.faultList = el('ul', { class: 'fault-list' });
    this.goals = el('div');
    this.timeline = el('div', { class: 'timeline' });
    this.graph = el('div', { class: 'graph' });
    this.planText = el('pre', { class: 'plan-text' });
    this.problemText = el('pre', { class: 'problem-text' });
    this.specText = el('pre', { class: 'spec-text' }, JSON.stringify(record.spec, null, 2));
    this.log = eventLog();
    this.kb = kbBrowser(this.id);
    this.after = el('section', { class: 'finished' });
    this.shots = el('div', { class: 'gallery' });
    clear(this.view, this.header, controls(this, world), this.shots,
      el('div', { class: 'columns' },
        el('section', { class: 'map' }, el('h2', {}, 'Map'), this.map || el('p', {}, `${world.name} is symbolic: no map`),
          this.faultList),
        el('section', {}, el('h2', {}, 'Goals'), this.goals, el('h2', {}, 'Knowledge base'), this.kb.node)),
      el('section', {}, el('h2', {}, 'Plan'), this.timeline, el('h3', {}, 'Plan graph'), this.graph,
        el('details', {}, el('summary', {}, 'Plan text'), this.planText),
        el('details', {}, el('summary', {}, 'Problem'), this.problemText),
        el('details', {}, el('summary', {}, 'Spec'), this.specText)),
      el('section', {}, el('h2', {}, 'Events'), this.log.node), this.after);
  }

  // One event into the state and the log; `live` ones are timed for the tests.
  take(e, live) {
    if (e.seq <= this.lastSeq) return;  // a resumed stream may repeat one
    this.lastSeq = e.seq;
    fold(this.state, e);
    this.log.add(e);
    if (live) window.plansimViewer.latencies.push({ seq: e.seq, ms: Date.now() - Date.parse(e.wall_time) });
    if (live && e.type === 'plan_found') this.refreshPlans().then(() => this.draw());
    // A KB change, or the mission starting (its KB opens): read the KB again.
    if ((this.log.category(e.type) === 'kb' || e.type === 'status_changed') && !this.state.finished) this.kb.refreshSoon();
    if (/^goal_|^status_changed$|^mission_/.test(e.type)) this.refreshRecordSoon();
  }

  // The stream until the mission ends; a dropped stream (the server's cap
  // on streams, a restart) resumes after the last event taken.
  async follow() {
    while (!this.state.finished) {
      try {
        if (await streamEvents(this.id, this.lastSeq, (e) => { this.take(e, true); this.drawSoon(); })) return;
      } catch {
        await new Promise((resolve) => setTimeout(resolve, 1000));
      }
    }
  }

  async settle() {
    this.state.record = await api(`/missions/${this.id}`);
    this.state.status = this.state.record.status;
    await this.refreshPlans();
    this.draw();
    this.kb.finished();
    clear(this.after, await finishedArtifacts(this.id));
  }

  async refreshPlans() {
    this.plans = (await api(`/missions/${this.id}/plans`)).plans;
  }

  refreshRecordSoon() {
    clearTimeout(this.recordTimer);
    this.recordTimer = setTimeout(async () => {
      this.state.record = await api(`/missions/${this.id}`);
      this.drawSoon();
    }, 200);
  }

  async showSnapshot(shot) {
    this.shots.append(el('img', { src: await mediaUrl(shot.url), alt: `snapshot ${shot.n}`, width: 240 }));
  }

  drawSoon() {
    if (this.pending) return;
    this.pending = true;
    requestAnimationFrame(() => { this.pending = false; this.draw(); });
  }

  draw() {
    const { record, status } = this.state;
    clear(this.header, el('h1', {}, `Mission ${record.id} `, badge(status)),
      el('p', { class: 'facts' }, `world ${record.world} · sim ${seconds(this.state.now || record.sim_duration)} · re-plans ${record.replans}`),
      record.reason ? el('p', { class: 'reason' }, record.reason) : '');
    this.view.dataset.status = status;
    this.map?.update(this.state);
    clear(this.faultList, [...this.state.faults.entries()].map(([id, f]) =>
      el('li', { 'data-fault': id }, `${id}: ${JSON.stringify(f)}`)));
    clear(this.goals, goalList(record.goals));
    this.drawPlan();
  }

  drawPlan() {
    if (!this.plans.length) return;
    const index = this.shownPlan ?? this.plans.length - 1;
    const plan = this.plans[index];
    const actions = this.state.actions[plan.index ?? index] || new Map();
    clear(this.timeline, planPicker(this.plans, index, (i) => { this.shownPlan = i; this.drawPlan(); }),
      plan.graph ? drawGantt(plan, actions, this.state.replans, this.state.now) : el('p', {}, plan.message || 'no plan'));
    clear(this.graph, drawPlanGraph(plan));
    this.planText.textContent = plan.plan_text || '';
    this.problemText.textContent = plan.problem_pddl || '';
  }
}

export async function showMission(view, id) {
  try {
    await new MissionPage(view, id).start();
  } catch (failure) {
    clear(view, el('p', { class: 'field-error', role: 'alert' }, failure.message));
  }
}
