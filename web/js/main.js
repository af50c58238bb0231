// Hash router, sign-in and the header. Each view module exports mount(root, params, session) and may
// return a cleanup function (closing its event streams and timers).
import { get, setToken, token, initBanner, clearError, ApiError } from './api.js';
import { h, clear } from './dom.js';

const views = {
  duel: () => import('./duel.js'),
  model: () => import('./model.js'),
  analysis: () => import('./analysis.js'),
  campaigns: () => import('./campaigns.js'),
  experts: () => import('./experts.js'),
};

export const session = { me: null };
let cleanup = null;

function signInView(root, message) {
  const input = h('input#token', {
    type: 'password',
    autocomplete: 'off',
    placeholder: 'paste your token',
    'aria-label': 'token',
  });
  const msg = h('p.field-error#signin-error', { role: 'alert' }, message || '');
  const submit = async (ev) => {
    ev.preventDefault();
    // A token pasted with its header ("Bearer pp_...") is the token; one with other characters
    // is a paste mistake (fetch refused an emoji in a header with a browser error).
    const t = input.value.trim().replace(/^bearer\s+/i, '');
    if (!t) {
      msg.textContent = 'Paste the token you were given.';
      return;
    }
    // (An --admin-token-file token may hold any printable character but a space.)
    if (!/^[\x21-\x7e]+$/.test(t)) {
      msg.textContent = 'A token holds only letters, digits and punctuation, no spaces: check what was pasted.';
      return;
    }
    setToken(t);
    try {
      session.me = await get('/me');
      clearError();
      route(true);
    } catch (e) {
      setToken('');
      msg.textContent = e instanceof ApiError && e.status === 401 ? 'This token is not valid: ' + e.message : e.message;
    }
  };
  clear(
    root,
    h(
      'section.card.signin',
      h('h1', 'Sign in'),
      h('p.muted', 'Paste the token the lab lead gave you (or the admin token from the server). It stays in this browser until you sign out.'),
      h('form', { onsubmit: submit }, h('label', { for: 'token' }, 'Token'), input, msg, h('button.btn.primary#signin', { type: 'submit' }, 'Sign in')),
    ),
  );
  input.focus();
}

function renderHeader() {
  const who = document.getElementById('who');
  const out = document.getElementById('signout');
  if (session.me) {
    who.textContent = `${session.me.name} · ${session.me.role}`;
    out.hidden = false;
  } else {
    who.textContent = '';
    out.hidden = true;
  }
  const [name] = location.hash.replace(/^#\/?/, '').split('/');
  document.getElementById('nav').hidden = !session.me;
  for (const a of document.querySelectorAll('#nav a')) {
    a.classList.toggle('active', a.dataset.view === (name || 'campaigns'));
    if (a.dataset.view === 'experts') a.hidden = !session.me || session.me.role !== 'admin';
    // The model and analysis are the lab's (dom.js, labOnly).
    if (a.dataset.view === 'model' || a.dataset.view === 'analysis') a.hidden = !session.me || session.me.role === 'remote';
  }
}

// Each route gets a fresh #view element and a generation number: a view whose mount ends after a
// newer route began is torn down at once and draws into its detached element, where nobody sees
// it (a quick Duel -> Model -> Back left a hidden duel view taking arrow keys as votes).
let generation = 0;

function freshView() {
  const old = document.getElementById('view');
  const root = h('main#view');
  old.replaceWith(root);
  return root;
}

function runCleanup(fn) {
  try {
    fn?.();
  } catch {}
}

async function route(force = false) {
  const my = ++generation;
  runCleanup(cleanup);
  cleanup = null;
  const root = freshView();
  if (!token()) {
    session.me = null;
    renderHeader();
    signInView(root);
    return;
  }
  if (!session.me || force) {
    try {
      session.me = await get('/me');
      if (my !== generation) return;
    } catch (e) {
      if (my !== generation) return;
      if (e.status === 401) {
        setToken('');
        session.me = null;
        renderHeader();
        signInView(root, 'Signed out: ' + e.message);
        return;
      }
      clear(root, h('p.pad', e.message), h('button.btn', { onclick: () => route(true) }, 'Retry'));
      return;
    }
  }
  renderHeader();
  const [name, ...params] = location.hash.replace(/^#\/?/, '').split('/');
  const load = views[name] || views.campaigns;
  const mod = await load();
  if (my !== generation) return;
  clear(root);
  root.dataset.view = views[name] ? name : 'campaigns';
  const done = (await mod.mount(root, params, session)) || null;
  if (my !== generation) runCleanup(done);
  else cleanup = done;
}

initBanner();
document.getElementById('signout').addEventListener('click', () => {
  setToken('');
  session.me = null;
  // A new hash routes by its hashchange; routing here too drew the sign-in form twice, and what
  // was typed into the first was lost.
  if (location.hash === '#/campaigns') route();
  else location.hash = '#/campaigns';
});
// A token revoked while in use: back to the sign-in form with the server's message.
window.addEventListener('prefpush:unauthenticated', (ev) => {
  if (!session.me) return; // the sign-in form shows its own message
  setToken('');
  session.me = null;
  generation++; // a route still mounting is stale now
  runCleanup(cleanup);
  cleanup = null;
  clearError(); // the sign-in form says why; a Retry with the dead token would only fail again
  renderHeader();
  signInView(freshView(), 'Signed out: ' + ev.detail);
});
window.addEventListener('hashchange', () => route());
route();
