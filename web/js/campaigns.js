// Campaigns view: list with status and progress, create form (the server's validation messages
// at the fields), pause / resume / close, export JSON and CSV.
import { get, post, showError, clearError, download, guarded } from './api.js';
import { h, clear, fmt, when, currentCampaign } from './dom.js';
import { backendInfo } from './player.js';

// What each backend does with the two pushes of a duel (the form's hint names those the server has).
const BACKEND_HINTS = {
  sim: 'sim: the simulator runs both pushes',
  robot: 'robot: the robot cell of this server runs them, after a confirmed reset',
  none: 'none: a runner of your own claims and reports them',
};

const SIM_SPACE = [
  { name: 'tau_x', low: 1, high: 4, unit: 's' },
  { name: 'tau_y', low: 1, high: 4, unit: 's' },
  { name: 'tau_theta', low: 0.1, high: 2, unit: 's' },
  { name: 'tau_d', low: 0.1, high: 2, unit: 's' },
];

export async function mount(root, _params, session) {
  const listBox = h('div#campaign-list', h('p.muted', 'Loading…'));
  const canCreate = session.me && session.me.role !== 'remote';
  const formBox = h('div#create-box');
  clear(
    root,
    h('section.card.signed-in', h('span', `Signed in as ${session.me ? session.me.name : '?'} (${session.me ? session.me.role : ''})`), h('button.btn.small#signout-2', { onclick: () => document.getElementById('signout').click() }, 'Sign out')),
    h('section.card', h('div.card-head', h('h1', 'Campaigns'), h('button.btn.small', { onclick: () => guarded(loadList) }, 'Refresh')), listBox),
    canCreate ? h('section.card', h('h2', 'New campaign'), formBox) : null,
  );

  async function act(c, verb) {
    try {
      await post(`/campaigns/${c.id}:${verb}`);
      clearError();
      await loadList();
    } catch (e) {
      showError(e, () => act(c, verb));
    }
  }

  async function loadList() {
    const list = (await get('/campaigns')).campaigns || [];
    if (!list.length) {
      clear(listBox, h('p.muted', 'No campaigns yet.'));
      return;
    }
    const rows = list.map((c) => {
      const p = c.progress || {};
      const pct = Math.min(100, Math.round((100 * (p.primary_votes || 0)) / Math.max(1, c.budget)));
      const actions = [
        h('a.btn.small.primary', { href: `#/duel/${c.id}`, onclick: () => currentCampaign.set(c.id) }, 'Vote'),
      ];
      if (canCreate)
        actions.push(
          h('a.btn.small', { href: `#/model/${c.id}`, onclick: () => currentCampaign.set(c.id) }, 'Model'),
          h('a.btn.small', { href: `#/analysis/${c.id}`, onclick: () => currentCampaign.set(c.id), dataset: { act: 'analysis' } }, 'Analysis'),
        );
      if (canCreate) {
        if (c.status === 'active') actions.push(h('button.btn.small', { onclick: () => act(c, 'pause'), dataset: { act: 'pause' } }, 'Pause'));
        if (c.status === 'paused') actions.push(h('button.btn.small', { onclick: () => act(c, 'resume'), dataset: { act: 'resume' } }, 'Resume'));
        if (c.status === 'active' || c.status === 'paused')
          actions.push(
            h(
              'button.btn.small.ghost',
              {
                dataset: { act: 'close' },
                onclick: () => {
                  if (confirm(`Close campaign "${c.name}"? No more duels will be proposed.`)) act(c, 'close');
                },
              },
              'Close',
            ),
          );
      }
      actions.push(
        h('button.btn.small.ghost', { onclick: () => guarded(() => download(`/campaigns/${c.id}/export`, `campaign-${c.id}.json`)) }, 'JSON'),
        h('button.btn.small.ghost', { onclick: () => guarded(() => download(`/campaigns/${c.id}/export?format=csv`, `campaign-${c.id}.csv`)) }, 'CSV'),
      );
      return h(
        'tr',
        { dataset: { campaignId: c.id } },
        h('td', h('b', c.name), h('div.muted.small', `#${c.id} · ${c.method} · ${c.backend} · ${when(c.created_at)}`)),
        h('td', h(`span.chip.st-${c.status}`, c.status), c.remote && c.remote.open ? h('span.chip.st-remote', 'remote') : null),
        h(
          'td.progress-cell',
          h('div.bar', h('div.fill', { style: `width:${pct}%` })),
          h('div.small', `${p.primary_votes ?? 0} / ${c.budget} votes · ${p.experiments_executed ?? 0} pushes${p.preparing ? ' · preparing' : ''}`),
          c.worker_error ? h('div.field-error', c.worker_error) : null,
        ),
        h('td.actions', actions),
      );
    });
    clear(listBox, h('div.table-wrap', h('table.list.stack#campaigns-table', h('thead', h('tr', h('th', 'campaign'), h('th', 'status'), h('th', 'progress'), h('th', ''))), h('tbody', rows))));
  }

  async function buildForm() {
    const [methods, health] = await Promise.all([get('/methods'), get('/health')]);
    const backends = health.backends || ['sim', 'none'];
    const field = (label, input, name, hint) =>
      h('div.field', { dataset: { field: name } }, h('label', { for: input.id }, label), input, hint ? h('div.hint', hint) : null, h('div.field-error', { role: 'alert' }));
    const name = h('input#f-name', { name: 'name', required: true, maxlength: 200, placeholder: 'e.g. pusher, lab tablet, week 3' });
    const backend = h('select#f-backend', backends.map((b) => h('option', { value: b }, b)));
    const method = h(
      'select#f-method',
      (methods.methods || []).map((m) => h('option', { value: m.name }, m.name + (m.uses_costs ? ' (sees costs)' : ''))),
    );
    const defMethod = (methods.methods || []).find((m) => m.name === 'eubo') ? 'eubo' : 'random';
    method.value = defMethod;
    const init = h('input#f-init', { type: 'number', min: 0, step: 1, value: 3, inputmode: 'numeric' });
    const budget = h('input#f-budget', { type: 'number', min: 1, step: 1, value: 20, inputmode: 'numeric' });
    const seed = h('input#f-seed', { type: 'number', min: 0, step: 1, placeholder: 'random', inputmode: 'numeric' });
    const weights = ['a1', 'a2', 'a3'].map((k, i) => h(`input#f-w-${k}`, { type: 'number', step: 'any', value: [0.1, 1, 1][i], 'aria-label': k }));
    const weightsField = h('div.field', { dataset: { field: 'cost_weights' } }, h('label', 'Cost weights a1·J1 + a2·J2 + a3·J3'), h('div.row3', weights), h('div.field-error', { role: 'alert' }));
    const paramRows = h('tbody#f-space');
    const addRow = (p = { name: '', low: '', high: '', unit: '' }) => {
      const tr = h(
        'tr',
        { dataset: { field: 'space[]' } }, // numbered at submit
        h('td', h('input.p-name', { value: p.name, 'aria-label': 'parameter name' })),
        h('td', h('input.p-low', { type: 'number', step: 'any', value: p.low, 'aria-label': 'low' })),
        h('td', h('input.p-high', { type: 'number', step: 'any', value: p.high, 'aria-label': 'high' })),
        h('td', h('input.p-unit', { value: p.unit || '', 'aria-label': 'unit' })),
        h('td', h('button.btn.small.ghost', { type: 'button', 'aria-label': 'remove parameter', onclick: () => tr.remove() }, '✕')),
      );
      paramRows.appendChild(tr);
    };
    const spaceField = h(
      'div.field',
      { dataset: { field: 'space' } },
      h('label', 'Parameters and bounds'),
      h('div.table-wrap', h('table.params', h('thead', h('tr', h('th', 'name'), h('th', 'low'), h('th', 'high'), h('th', 'unit'), h('th', ''))), paramRows)),
      h('button.btn.small#add-param', { type: 'button', onclick: () => addRow() }, '+ parameter'),
      h('div.field-error', { role: 'alert' }),
    );
    const fillSpace = async () => {
      paramRows.replaceChildren();
      const info = await backendInfo(backend.value).catch(() => null);
      const space = (info && info.default_space) || (backend.value === 'sim' ? SIM_SPACE : [{ name: 'x', low: 0, high: 1, unit: '' }]);
      space.forEach(addRow);
      weightsField.hidden = backend.value !== 'sim';
    };
    backend.addEventListener('change', fillSpace);
    const formError = h('p.field-error#form-error', { role: 'alert' });
    const submitBtn = h('button.btn.primary#create', { type: 'submit' }, 'Create campaign');
    const form = h(
      'form#create-form',
      { novalidate: true, onsubmit: (ev) => (ev.preventDefault(), submit()) },
      h('div.grid2', field('Name', name, 'name'), field('Backend', backend, 'backend', backends.map((b) => BACKEND_HINTS[b] || b).join('; ')), field('Method', method, 'method'), field('Initial duels', init, 'init_duels', 'knockout over init + 1 random points'), field('Budget (duels)', budget, 'budget'), field('Seed', seed, 'seed')),
      spaceField,
      weightsField,
      formError,
      submitBtn,
    );
    clear(formBox, form);
    await fillSpace();

    const num = (el) => (el.value.trim() === '' ? undefined : Number(el.value));
    async function submit() {
      for (const e of form.querySelectorAll('.field-error')) e.textContent = '';
      for (const e of form.querySelectorAll('.invalid')) e.classList.remove('invalid');
      // A number field holding a typo ("1e", "12-") reads as empty: it would silently become the
      // default. It is marked instead, and nothing is sent.
      // A cleared field that had a value (initial duels, budget, a weight) would silently become
      // the server's default, which is not the value it showed (a UI probe): it is marked too.
      // The seed's blank means a random one, as its placeholder says.
      const typo = [...form.querySelectorAll('input[type=number]')].find((el) => el.validity.badInput);
      const cleared = [init, budget, ...(backend.value === 'sim' ? weights : [])].find((el) => el.value.trim() === '');
      const bad = typo || cleared;
      if (bad) {
        const target = bad.closest('[data-field]');
        const label = bad.getAttribute('aria-label') || (target && target.querySelector('label') ? target.querySelector('label').textContent : 'a field');
        const why = typo ? 'is not a number' : 'is required';
        if (target) {
          target.classList.add('invalid');
          target.querySelector('.field-error') && (target.querySelector('.field-error').textContent = `${label} ${why}`);
        }
        formError.textContent = `Please fix the marked field: ${label} ${why}.`;
        bad.focus();
        return;
      }
      // The server names a parameter by its place in the list: number the rows as they are now
      // (a removed row left the later ones misnumbered, and the wrong row was marked).
      [...paramRows.children].forEach((tr, i) => (tr.dataset.field = `space[${i}]`));
      const body = {
        name: name.value.trim(),
        backend: backend.value,
        method: method.value,
        init_duels: num(init),
        budget: num(budget),
        seed: num(seed),
        space: [...paramRows.children].map((tr) => {
          const p = { name: tr.querySelector('.p-name').value.trim(), low: num(tr.querySelector('.p-low')), high: num(tr.querySelector('.p-high')) };
          const unit = tr.querySelector('.p-unit').value.trim();
          if (unit) p.unit = unit;
          return p;
        }),
      };
      if (backend.value === 'sim') body.cost_weights = { a1: num(weights[0]), a2: num(weights[1]), a3: num(weights[2]) };
      for (const k of Object.keys(body)) if (body[k] === undefined) delete body[k];
      submitBtn.disabled = true;
      try {
        const c = await post('/campaigns', body);
        clearError();
        formError.textContent = '';
        name.value = '';
        currentCampaign.set(c.id);
        await loadList();
        formError.replaceChildren(h('span.ok', `Created campaign #${c.id}. `), h('a#open-new', { href: `#/duel/${c.id}` }, 'Start voting →'));
      } catch (e) {
        // The server names the field ("body.budget: ..."): show the message there, keep the input.
        const f = e.field;
        const base = f ? f.replace(/\[\d+\]$/, '') : null;
        const target = (f && form.querySelector(`[data-field="${CSS.escape(f)}"]`)) || (base && form.querySelector(`[data-field="${base}"]`));
        if (target) {
          target.classList.add('invalid');
          const slot = target.querySelector('.field-error') || spaceField.querySelector('.field-error');
          slot.textContent = e.detail;
          const inp = target.querySelector('input, select');
          if (inp) inp.focus();
        }
        formError.textContent = (target ? 'Please fix the marked field: ' : 'Not created: ') + e.detail;
        if (!e.status || e.status >= 500) showError(e, submit);
      } finally {
        submitBtn.disabled = false;
      }
    }
  }

  await guarded(loadList);
  if (canCreate) await guarded(buildForm);
}
