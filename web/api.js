// The API as the page uses it: every call carries the token the user gave
// (kept in sessionStorage, so it dies with the tab), errors come back as
// ApiFailure with the API's own {"error": {...}} body.
const TOKEN_KEY = 'plansim.token';

export function token() {
  return sessionStorage.getItem(TOKEN_KEY) || '';
}

export function setToken(value) {
  if (value) sessionStorage.setItem(TOKEN_KEY, value);
  else sessionStorage.removeItem(TOKEN_KEY);
}

function headers(extra) {
  const h = { ...extra };
  if (token()) h.Authorization = `Bearer ${token()}`;
  return h;
}

export class ApiFailure extends Error {
  constructor(status, error) {
    super(error.message || `HTTP ${status}`);
    this.status = status;
    this.error = error;  // code, message, field, line, column...
  }
}

export async function api(path, { method = 'GET', body, signal } = {}) {
  const init = { method, signal, headers: headers() };
  if (body !== undefined) {
    init.body = JSON.stringify(body);
    init.headers['Content-Type'] = 'application/json';
  }
  const res = await fetch(path, init);
  const json = await res.json().catch(() => ({}));
  if (!res.ok) {
    if (res.status === 401) document.dispatchEvent(new CustomEvent('plansim:unauthorized'));
    throw new ApiFailure(res.status, json.error || {});
  }
  return json;
}

// A URL a <video>, <audio> or <img> can load. Without a token it is the API's
// own (a video then seeks with Range requests); with one, the element cannot
// send the header, so the file is fetched and handed over as a blob.
export async function mediaUrl(path) {
  if (!token()) return path;
  const res = await fetch(path, { headers: headers() });
  if (!res.ok) throw new ApiFailure(res.status, {});
  return URL.createObjectURL(await res.blob());
}

function parseFrame(frame) {
  let type = 'message';
  let data = '';
  for (const line of frame.split('\n')) {
    if (line.startsWith('event: ')) type = line.slice(7);
    else if (line.startsWith('data: ')) data += line.slice(6);
  }
  return data ? { type, data: JSON.parse(data) } : null;
}

// The mission's Server-Sent Events after `after`, read with fetch rather than
// EventSource so the token can go in a header. Resolves when the stream ends
// (the mission finished) with the last "end" frame's data.
export async function streamEvents(id, after, onEvent, signal) {
  const res = await fetch(`/missions/${id}/events?stream=true&after=${after}`,
    { headers: headers({ Accept: 'text/event-stream' }), signal });
  if (!res.ok) throw new ApiFailure(res.status, (await res.json().catch(() => ({}))).error || {});
  const reader = res.body.pipeThrough(new TextDecoderStream()).getReader();
  let buffer = '';
  let end = null;
  for (;;) {
    const { value, done } = await reader.read();
    if (done) return end;
    buffer += value;
    let cut;
    while ((cut = buffer.indexOf('\n\n')) >= 0) {
      const frame = parseFrame(buffer.slice(0, cut));
      buffer = buffer.slice(cut + 2);
      if (!frame) continue;
      if (frame.type === 'end') end = frame.data;
      else onEvent(frame.data);
    }
  }
}
