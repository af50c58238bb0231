// REST client of /api/v1: bearer token from localStorage, errors as ApiError with the server's
// message, and a page banner with a retry button for failures nobody else shows.
const TOKEN_KEY = 'prefpush.token';

export class ApiError extends Error {
  constructor(status, code, message) {
    super(message);
    this.status = status; // 0: no answer (network)
    this.code = code;
  }
  // The field an input error names, e.g. "body.space[1] (tau_y): ..." -> "space[1]".
  get field() {
    const m = /^body\.([A-Za-z_]+(?:\[\d+\])?)/.exec(this.message || '');
    return m ? m[1] : null;
  }
  // The message as a person reads it, without the JSON path: "body.budget: must be ..." ->
  // "budget: must be ...", "body.cost_weights.a1: ..." -> "cost_weights.a1: ...",
  // "body.space[1] (tau_y): high ..." -> "tau_y: high ...".
  get detail() {
    const m = /^body\.([A-Za-z_0-9.[\]]+?)(?:\s*\(([^)]*)\))?:\s*([\s\S]*)$/.exec(this.message || '');
    return m ? `${m[2] || m[1]}: ${m[3]}` : this.message;
  }
}

export const token = () => localStorage.getItem(TOKEN_KEY) || '';
export const setToken = (t) => (t ? localStorage.setItem(TOKEN_KEY, t) : localStorage.removeItem(TOKEN_KEY));

export async function request(method, path, body, { raw = false, signal } = {}) {
  const headers = {};
  const t = token();
  if (t) headers.Authorization = 'Bearer ' + t;
  let payload;
  if (body !== undefined) {
    headers['Content-Type'] = 'application/json';
    payload = JSON.stringify(body);
  } else if (method === 'POST') {
    payload = ''; // the server wants a Content-Length on every POST
  }
  let res;
  try {
    res = await fetch('/api/v1' + path, { method, headers, body: payload, signal, cache: 'no-store' });
  } catch (e) {
    if (e.name === 'AbortError') throw e;
    throw new ApiError(0, 'network', 'no answer from the server (' + e.message + ')');
  }
  if (raw && res.ok) return res;
  const text = await res.text();
  let data = null;
  try {
    data = text ? JSON.parse(text) : null;
  } catch {
    data = null;
  }
  if (!res.ok) {
    const err = data && data.error ? data.error : { code: 'http_' + res.status, message: text || res.statusText };
    if (res.status === 401) window.dispatchEvent(new CustomEvent('prefpush:unauthenticated', { detail: err.message }));
    throw new ApiError(res.status, err.code, err.message);
  }
  return { status: res.status, data };
}

export const get = async (p, o) => (await request('GET', p, undefined, o)).data;
export const post = async (p, b, o) => (await request('POST', p, b, o)).data;
export const del = async (p, o) => (await request('DELETE', p, undefined, o)).data;

// A vote_id that survives retries: crypto.randomUUID needs a secure context, so fall back.
export function uuid() {
  if (crypto.randomUUID) return crypto.randomUUID();
  const b = crypto.getRandomValues(new Uint8Array(16));
  b[6] = (b[6] & 0x0f) | 0x40;
  b[8] = (b[8] & 0x3f) | 0x80;
  const h = [...b].map((x) => x.toString(16).padStart(2, '0')).join('');
  return `${h.slice(0, 8)}-${h.slice(8, 12)}-${h.slice(12, 16)}-${h.slice(16, 20)}-${h.slice(20)}`;
}

const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

// POST a vote; when the answer is lost (network error, 5xx) repeat it with the same vote_id, which
// the server stores once. onRetry(attempt, err) lets the page say what is going on.
export async function voteWithRetry(duelId, outcome, voteId, onRetry, attempts = 6) {
  for (let i = 0; ; i++) {
    try {
      return await request('POST', `/duels/${duelId}/vote`, { outcome, vote_id: voteId });
    } catch (e) {
      const transient = e instanceof ApiError && (e.status === 0 || e.status >= 500);
      if (!transient || i + 1 >= attempts) throw e;
      if (onRetry) onRetry(i + 1, e);
      await sleep(Math.min(4000, 250 * 2 ** i));
    }
  }
}

// Page banner: the server's message and a retry button.
let retryFn = null;
export function showError(err, retry) {
  const status = err && err.status;
  // A 401 signs out, and the sign-in form says why; a banner above it offered a retry without a
  // token. Other 4xx answers do not change on a retry (only a timeout or "too many" may).
  if (status === 401) return;
  const banner = document.getElementById('banner');
  document.getElementById('banner-text').textContent =
    (err && err.message ? err.message : String(err)) + (status ? ` (HTTP ${status})` : '');
  const retryable = !(status >= 400 && status < 500) || status === 408 || status === 429;
  retryFn = retry && retryable ? retry : null;
  document.getElementById('banner-retry').hidden = !retryFn;
  banner.hidden = false;
}
export function clearError() {
  document.getElementById('banner').hidden = true;
  retryFn = null;
}
export function initBanner() {
  document.getElementById('banner-retry').addEventListener('click', () => {
    const f = retryFn;
    clearError();
    if (f) f();
  });
  document.getElementById('banner-close').addEventListener('click', clearError);
}

// Runs an action, showing any failure in the banner with a retry of the same action.
export async function guarded(action) {
  try {
    return await action();
  } catch (e) {
    if (e.name !== 'AbortError') showError(e, () => guarded(action));
    return undefined;
  }
}

// Server-Sent Events of a campaign that reconnect by themselves (the browser retries a dropped
// stream itself; after a refused one (readyState CLOSED) we open a new one with back-off).
export function campaignEvents(campaignId, handlers, onState) {
  let es = null;
  let closed = false;
  let delay = 500;
  let timer = null;
  const open = () => {
    if (closed) return;
    es = new EventSource(`/api/v1/campaigns/${campaignId}/events?access_token=${encodeURIComponent(token())}`);
    es.onopen = () => {
      delay = 500;
      if (onState) onState('open');
    };
    es.onerror = () => {
      if (onState) onState('reconnecting');
      if (es.readyState === EventSource.CLOSED) {
        es = null;
        timer = setTimeout(open, delay);
        delay = Math.min(10000, delay * 2);
      }
    };
    for (const [type, fn] of Object.entries(handlers)) {
      es.addEventListener(type, (ev) => {
        let data = null;
        try {
          data = JSON.parse(ev.data);
        } catch {
          data = ev.data;
        }
        fn(data);
      });
    }
  };
  open();
  return {
    close() {
      closed = true;
      clearTimeout(timer);
      if (es) es.close();
    },
  };
}

// A view's first load once its event stream is open, or after `waitMs` if it does not open, so
// that no event sent before the stream opened is missed and a visit loads once (the model and
// analysis views loaded at once and again when the stream opened). A stream that reopens after a
// drop runs `again`, to catch up. Pass `onState` the states of campaignEvents; `done` is the first
// load's promise.
export function loadWhenStreamOpens(first, again, waitMs = 2000) {
  let pending = true;
  let timer = null;
  let resolveDone;
  const done = new Promise((resolve) => (resolveDone = resolve));
  const run = () => {
    if (!pending) return;
    pending = false;
    clearTimeout(timer);
    resolveDone(first());
  };
  timer = setTimeout(run, waitMs);
  return {
    done,
    onState(state) {
      if (pending) run();
      else if (state === 'open') again();
    },
    cancel() {
      clearTimeout(timer);
    },
  };
}

// Downloads an authorised GET as a file (a plain link cannot carry the bearer token).
export async function download(path, filename) {
  const res = await request('GET', path, undefined, { raw: true });
  const blob = await res.blob();
  const a = document.createElement('a');
  a.href = URL.createObjectURL(blob);
  a.download = filename;
  document.body.appendChild(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(a.href), 1000);
}
