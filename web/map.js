// The world's occupancy map (GET /worlds/{w}/map.png, north up, spanning the
// world's bounds) with an SVG in world metres laid over it: rooms, doors,
// waypoints, the robot and its trail, the plan's path, the faults.
import { clear, svg } from './dom.js';

const ROBOT_RADIUS = 0.6;

function flip([x, y]) {
  return [x, -y];  // SVG's y runs down, the world's north up
}

function points(list) {
  return list.map((p) => flip(p).join(',')).join(' ');
}

function room(r, noise) {
  const [x, y] = flip([r.min[0], r.max[1]]);
  const noisy = noise.get(r.name);
  return svg('g', { class: noisy === undefined ? 'room' : 'room noisy', 'data-room': r.name },
    svg('rect', { x, y, width: r.max[0] - r.min[0], height: r.max[1] - r.min[1] }),
    svg('text', { x: x + 0.3, y: y + 1 }, noisy === undefined ? r.label || r.name : `${r.label || r.name}: SNR ${noisy} dB`));
}

// A bar `length` long across `center`, turned by `yaw` (+ a quarter turn when `across`).
function bar(center, yaw, length, across) {
  const a = yaw + (across ? Math.PI / 2 : 0);
  const dx = (Math.cos(a) * length) / 2;
  const dy = (Math.sin(a) * length) / 2;
  return [[center[0] - dx, center[1] - dy], [center[0] + dx, center[1] + dy]];
}

function door(d, closed) {
  return svg('polyline', { class: closed ? 'door closed' : 'door', 'data-door': d.name,
    points: points(bar(d.center, d.yaw || 0, d.width || 1, false)) });
}

function barrier(corridor) {
  return svg('g', { class: 'barrier', 'data-corridor': corridor.name },
    svg('polyline', { points: points(bar(corridor.center, corridor.yaw || 0, (corridor.width || 2) + 1, true)) }),
    svg('text', { x: corridor.center[0] + 0.5, y: -corridor.center[1] - 0.5 }, 'barrier'));
}

function waypoint(w) {
  const [x, y] = flip(w.pose);
  return svg('g', { class: 'waypoint' }, svg('circle', { cx: x, cy: y, r: 0.35 }),
    svg('text', { x: x + 0.5, y: y - 0.4 }, w.name));
}

function corridorBetween(world, a, b) {
  return world.corridors.find((c) => (c.from === a && c.to === b) || (c.from === b && c.to === a));
}

// What the faults now active do to the map.
function faultMarks(world, faults) {
  const noise = new Map();
  const closedDoors = new Set();
  const barriers = [];
  for (const f of faults.values()) {
    if (f.type === 'close_door') closedDoors.add(f.door);
    if (f.type === 'noise') noise.set(f.room || world.rooms.find((r) => r.waypoint === f.waypoint)?.name, f.snr_db);
    if (f.type === 'block_path') {
      const c = corridorBetween(world, f.from, f.to);
      if (c) barriers.push(c);
    }
  }
  return { noise, closedDoors, barriers };
}

export function createMap(world, mapUrl) {
  const [minX, minY] = world.bounds.min;
  const [maxX, maxY] = world.bounds.max;
  const overlay = svg('svg', { class: 'overlay', viewBox: `${minX} ${-maxY} ${maxX - minX} ${maxY - minY}`,
    preserveAspectRatio: 'none' });
  const image = svg('image', { href: mapUrl, x: minX, y: -maxY, width: maxX - minX, height: maxY - minY,
    preserveAspectRatio: 'none' });
  const layer = svg('g');
  overlay.append(image, layer);
  const position = new Map(world.waypoints.map((w) => [w.name, w.pose.slice(0, 2)]));

  // state: robot ([x, y]) and robotAt (its waypoint, if at one), trail
  // (points), path (the plan's waypoints ahead), faults (by id)
  overlay.update = (state) => {
    const marks = faultMarks(world, state.faults);
    const at = state.robot;
    const path = [at, ...state.path.map((w) => position.get(w))].filter(Boolean);
    clear(layer,
      ...world.rooms.map((r) => room(r, marks.noise)),
      ...world.doors.map((d) => door(d, marks.closedDoors.has(d.name))),
      ...marks.barriers.map(barrier),
      svg('polyline', { class: 'trail', points: points(state.trail) }),
      svg('polyline', { class: 'path', points: points(path) }),
      ...world.waypoints.map(waypoint),
      at && svg('circle', { class: 'robot', cx: at[0], cy: -at[1], r: ROBOT_RADIUS, 'data-at': state.robotAt || undefined }));
  };
  return overlay;
}
