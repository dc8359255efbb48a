// Builds DOM nodes from data. Text always goes in as text nodes, never as
// HTML, so whatever a mission or its PDDL carries (`<script>` included) shows
// as written and cannot run.
const SVG_NS = 'http://www.w3.org/2000/svg';

function fill(node, attrs, children) {
  for (const [key, value] of Object.entries(attrs || {})) {
    if (value === undefined || value === null || value === false) continue;
    if (key.startsWith('on')) node.addEventListener(key.slice(2), value);
    else node.setAttribute(key, value === true ? '' : String(value));
  }
  for (const child of children.flat()) {
    if (child === undefined || child === null || child === false) continue;
    node.append(child instanceof Node ? child : document.createTextNode(String(child)));
  }
  return node;
}

export function el(tag, attrs, ...children) {
  return fill(document.createElement(tag), attrs, children);
}

export function svg(tag, attrs, ...children) {
  return fill(document.createElementNS(SVG_NS, tag), attrs, children);
}

export function clear(node, ...children) {
  node.replaceChildren();
  return fill(node, {}, children);
}

export function seconds(s) {
  return s === null || s === undefined ? '–' : `${Number(s).toFixed(1)} s`;
}

export function badge(status) {
  return el('span', { class: `badge ${status}` }, status.replace('_', ' '));
}
