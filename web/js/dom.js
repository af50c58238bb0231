// Small DOM helpers: h('tag.class#id', {attrs, on*: handler}, ...children).
export function h(spec, attrs = {}, ...children) {
  const m = /^([a-z0-9]+)?((?:[.#][\w-]+)*)$/i.exec(spec);
  const el = document.createElement((m && m[1]) || 'div');
  if (m && m[2])
    for (const part of m[2].match(/[.#][\w-]+/g)) {
      if (part[0] === '.') el.classList.add(part.slice(1));
      else el.id = part.slice(1);
    }
  if (attrs && (typeof attrs !== 'object' || attrs instanceof Node || Array.isArray(attrs))) {
    children.unshift(attrs);
    attrs = {};
  }
  for (const [k, v] of Object.entries(attrs || {})) {
    if (v === undefined || v === null || v === false) continue;
    if (k.startsWith('on') && typeof v === 'function') el.addEventListener(k.slice(2), v);
    else if (k === 'dataset') Object.assign(el.dataset, v);
    else if (k === 'text') el.textContent = v;
    else if (k in el && typeof v !== 'string') el[k] = v;
    else el.setAttribute(k, v === true ? '' : v);
  }
  append(el, children);
  return el;
}

function append(el, children) {
  for (const c of children.flat(Infinity)) {
    if (c === null || c === undefined || c === false) continue;
    el.appendChild(c instanceof Node ? c : document.createTextNode(String(c)));
  }
}

export function clear(el, ...children) {
  el.replaceChildren();
  append(el, children);
  return el;
}

export const fmt = (v, digits = 3) =>
  v === null || v === undefined || Number.isNaN(v) ? '–' : typeof v === 'number' ? Number(v.toPrecision(digits)).toString() : String(v);

export const when = (iso) => (iso ? iso.replace('T', ' ').replace(/\.\d+/, '').replace('Z', ' UTC') : '–');

// Current campaign, remembered between views and visits.
export const currentCampaign = {
  get: () => Number(localStorage.getItem('prefpush.campaign')) || null,
  set: (id) => localStorage.setItem('prefpush.campaign', String(id)),
  forget: () => localStorage.removeItem('prefpush.campaign'),
};

// A campaign id the server refused (404, or 403 for a campaign this expert may not see): it is
// not remembered, and the page says so instead of drawing an empty duel or empty charts that
// retried for good (a UI probe typed #/duel/999).
export function campaignRefused(root, cid, err) {
  if (!err || (err.status !== 404 && err.status !== 403)) return false;
  if (currentCampaign.get() === cid) currentCampaign.forget();
  clear(
    root,
    h(
      'section.card.pad#no-campaign',
      h('h1', `Campaign #${cid}`),
      h('p', err.message),
      h('p', h('a.btn', { href: '#/campaigns' }, 'Choose a campaign')),
    ),
  );
  return true;
}

// The model and the analysis of a campaign are for the lab's experts (the server refuses them to
// a remote expert: its model is fitted on the lab's votes, and a remote expert votes without it).
// Draws that in root for a remote expert and answers true.
export function labOnly(root, session, what) {
  if (!session || !session.me || session.me.role !== 'remote') return false;
  clear(root, h('section.card.pad#lab-only', h('h1', what), h('p', 'This is for the lab’s experts: the campaign’s model is fitted on their votes, and a remote expert votes without it.'), h('p', h('a.btn', { href: '#/duel' }, 'Go to your duels'))));
  return true;
}

// The campaign's event stream as a badge, "● live" or "○ reconnecting" (the server or the network
// is down): the pages that follow a campaign live show it, since their data stops updating.
export function streamBadge() {
  const el = h('span.stream.down#stream-state', { title: 'event stream: this page updates live while it is open', dataset: { state: 'connecting' } }, '○ connecting');
  const set = (state) => {
    el.textContent = state === 'open' ? '● live' : '○ reconnecting';
    el.classList.toggle('down', state !== 'open');
    el.dataset.state = state;
  };
  return { el, set };
}

// Text for an HTML string (ECharts' tooltips are HTML): a parameter name is whatever the
// campaign's creator typed.
export const escapeHtml = (s) =>
  String(s).replace(/[&<>"']/g, (c) => ({ '&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;', "'": '&#39;' })[c]);
