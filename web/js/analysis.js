// Analysis view (#/analysis/ID): how the expert's votes agree with a designed cost a·(J1, J2, J3)
// (per iteration, per cost term with the disagreements marked, per subset of terms), the cost
// learned from the votes (pushes sorted by it, each term's share; learned against designed) and
// BO on the learned cost (run on the server on request). Data: GET /campaigns/{id}/analysis
// (notes/analysis-contract.md) and POST /campaigns/{id}/analysis:bo.
import { get, post, campaignEvents, loadWhenStreamOpens, showError, clearError, ApiError } from './api.js';
import { h, clear, fmt, currentCampaign, campaignRefused, streamBadge, labOnly } from './dom.js';

let echartsP = null;
const echarts = () => (echartsP ||= import('/node_modules/echarts/dist/echarts.esm.min.js'));

const AXIS = { axisLabel: { color: '#222', fontSize: 12 }, nameTextStyle: { color: '#222', fontSize: 12 }, axisLine: { lineStyle: { color: '#555' } } };
const SPLIT = { splitLine: { lineStyle: { color: '#e6e6e6' } } };
// A y axis title along the axis, clear of the legend on a phone.
const yName = (name, gap = 38) => ({ name, nameLocation: 'middle', nameGap: gap, nameRotate: 90 });
const TERMS = ['j1', 'j2', 'j3'];
const TERM_COLORS = { j1: '#0a5cad', j2: '#b34d00', j3: '#0b6b2f' };
// What each term measures and its unit (hw/pusher/episode.hpp, CostTerms).
const TERM_TITLES = ['J1: time (s)', 'J2: final distance² (cm²)', 'J3: contact-point speed² (cm²/s)'];
const AGREE = '#0b6b2f';
const DISAGREE = '#c4001d';
const TIE = '#6b7380';
// An X: a disagreement is a mark a colour-blind reader tells from the agreeing dots by shape.
const CROSS = 'path://M0,0 L2,0 L5,3 L8,0 L10,0 L6,4 L10,8 L10,10 L8,10 L5,7 L2,10 L0,10 L0,8 L4,4 L0,0 Z';

// The iterations to shade: one band per disagreement, as an ECharts markArea.
const disagreementBands = (iterations) => ({
  silent: true,
  itemStyle: { color: 'rgba(196, 0, 29, 0.12)' },
  data: iterations.map((it) => [{ xAxis: it - 0.5 }, { xAxis: it + 0.5 }]),
});

// Both pushes' terms of each duel: from by_iteration[].a/b.terms, or through a/b.experiment_id
// from the experiments; with neither, only the disagreements carry them.
export function duelTerms(an) {
  const byId = new Map((an.experiments || []).map((e) => [e.experiment_id, e.terms]));
  const side = (s) => (s && s.terms) || (s && byId.get(s.experiment_id)) || null;
  const rows = (an.designed.by_iteration || []).map((r) => ({ ...r, ta: side(r.a), tb: side(r.b) })).filter((r) => r.ta && r.tb);
  if (rows.length) return { all: true, rows };
  const dis = (an.designed.disagreements || []).map((r) => ({ ...r, outcome: 'disagree', ta: side(r.a), tb: side(r.b) })).filter((r) => r.ta && r.tb);
  return { all: false, rows: dis };
}

// What a step of a long run on the server is doing (analysis-progress events; watch.hpp).
function stepText(e) {
  const at = `${e.step} of ${e.steps}`;
  if (e.stage === 'learned cost') return `fitting the learned cost, ${at} (one on all votes, then one per held-out fold)`;
  if (e.stage === 'experts') return `each expert against the others, ${at}`;
  if (e.stage === 'bo') return `seed ${at}`;
  return `${e.stage}, ${at}`;
}

export async function mount(root, params, session) {
  if (labOnly(root, session, 'Analysis')) return;
  const cid = Number(params[0]) || currentCampaign.get();
  if (!cid) {
    clear(root, h('section.card.pad', h('h1', 'No campaign chosen'), h('a', { href: '#/campaigns' }, 'Pick one in Campaigns')));
    return;
  }
  let campaign = null; // its cost weights fill the fields while the first analysis is computed
  try {
    campaign = await get(`/campaigns/${cid}`);
  } catch (e) {
    if (campaignRefused(root, cid, e)) return;
  }
  currentCampaign.set(cid);
  const ec = await echarts();
  const charts = [];
  const chartIn = (el) => {
    if (el.__chart) return el.__chart;
    el.replaceChildren();
    el.__chart = ec.init(el, null, { renderer: 'canvas' });
    charts.push(el.__chart);
    return el.__chart;
  };
  let destroyed = false;
  let timer = null; // a reload after a vote, or after the server was busy
  // Aborted when the view is left: the server stops an analysis or a BO run whose client has
  // gone and frees its place (one of an expert at a time).
  const leaving = new AbortController();

  // Weights typed since the answer being computed was asked for stay as typed when it arrives (a
  // UI probe typed weights during a load: the answer wrote the old ones back, and the recompute
  // that had been asked for sent those).
  let edits = 0;
  const staleHint = () => (anStatus.textContent = 'The results below are for the weights before these: press Recompute (or Enter) to apply them.');
  const onWeightInput = () => {
    edits += 1;
    if (!anTick) staleHint(); // during a load the status says what is being computed
  };
  const cw = (campaign && campaign.cost_weights) || {};
  const wIn = ['a1', 'a2', 'a3'].map((k) => h(`input#w-${k}`, { type: 'number', step: 'any', min: '0', inputmode: 'decimal', 'aria-label': `weight ${k}`, value: cw[k] ?? '', oninput: onWeightInput }));
  const wErr = h('p.field-error#w-error', { role: 'alert' });
  const anStatus = h('p.status-line#an-status', { role: 'status' });
  const recompute = h('button.btn.primary#w-apply', { type: 'submit' }, 'Recompute');
  const summary = h('div#an-summary');
  const consistency = h('div.table-wrap#an-consistency');
  const agreeEl = h('div.chart#an-agreement');
  const termEls = TERMS.map((t) => h(`div.chart.term#an-term-${t}`, { dataset: { term: t } }));
  const termNote = h('p.muted.small#an-terms-note');
  const scatterEl = h('div.chart.tall#an-scatter');
  const subsetsEl = h('div.chart#an-subsets');
  const expBox = h('div.table-wrap#an-experiments');
  const expTitle = h('h2#an-exp-title', 'Pushes by learned cost');
  // A campaign of a few hundred pushes listed them all, and the BO form below ended 12,000 px down
  // the tablet's page (a UI probe): the best EXP_FIRST, and all on request.
  const EXP_FIRST = 20;
  let expAll = false;
  const sortSel = h('select#an-sort', { 'aria-label': 'sort pushes by' }, h('option', { value: 'learned' }, 'learned cost'), h('option', { value: 'designed' }, 'designed cost'));
  const disBox = h('div.table-wrap#an-disagreements');
  const boMethod = h('select#bo-method', { 'aria-label': 'BO method' }, h('option', { value: 'bo-ei' }, 'bo-ei'), h('option', { value: 'random' }, 'random'));
  const boBudget = h('input#bo-budget', { type: 'number', min: '2', max: '200', step: '1', value: '30', inputmode: 'numeric', 'aria-label': 'BO budget' });
  const boSeeds = h('input#bo-seeds', { type: 'number', min: '1', step: '1', value: '5', inputmode: 'numeric', 'aria-label': 'BO seeds' });
  const boBtn = h('button.btn.primary#bo-run', { type: 'submit' }, 'Run BO on the learned cost');
  const boStatus = h('p.status-line#bo-status', { role: 'status' });
  const boEl = h('div.chart.tall#an-bo', { hidden: true });
  const boOpt = h('div#bo-optimum');
  const stream = streamBadge();
  const head = h('div.card-head', h('h1#an-title', `Analysis · campaign #${cid}`), h('a.btn.small#an-model-link', { href: `#/model/${cid}` }, '← Model'), stream.el);

  clear(
    root,
    h(
      'section.card',
      head,
      h('p.muted.small', 'How the votes agree with a cost written down as J = a1·J1 + a2·J2 + a3·J3 (J1 time in s, J2 squared final distance to the goal in cm², J3 squared speed of the contact point along the face, integrated, in cm²/s; lower is better), and with the cost learned from the votes.'),
      h(
        'form.inline#w-form',
        { novalidate: true, onsubmit: (ev) => (ev.preventDefault(), load()) }, // our messages, not the browser's bubbles
        h('span', 'Designed weights'),
        ...wIn.map((el, i) => h('label.w', `a${i + 1}`, el)),
        recompute,
      ),
      wErr,
      anStatus,
      summary,
      consistency,
    ),
    h('section.card', h('h2', 'Agreement per iteration'), h('p.muted.small', 'Each vote against the designed cost: agree (dot at 1), disagree (× at 0, shaded), tie (0.5); the line is the share agreeing so far (ties apart).'), agreeEl),
    h('section.card', h('h2', 'Cost terms per duel'), termNote, h('div.terms', termEls)),
    h('section.card.two', h('div', h('h2', 'Learned against designed cost'), h('p.muted.small', 'One point per push; red rings: pushes in a disagreement.'), scatterEl), h('div', h('h2', 'Agreement per subset of terms'), h('p.muted.small', 'The designed weights restricted to the terms named; dashed: a coin.'), subsetsEl)),
    h('section.card', h('div.card-head', expTitle, h('label.inline.small', 'sort by ', sortSel)), h('p.muted.small', 'Each term’s share of the push’s designed cost a·J.'), expBox),
    h(
      'section.card',
      h('h2', 'BO on the learned cost'),
      h('p.muted.small', 'Runs a scalar method on the frozen learned cost for a budget and seeds, against the campaign’s own pushes remapped to the learned cost.'),
      h('form.inline#bo-form', { novalidate: true, onsubmit: (ev) => (ev.preventDefault(), runBo()) }, h('label.w', 'method ', boMethod), h('label.w', 'budget ', boBudget), h('label.w', 'seeds ', boSeeds), boBtn),
      boStatus,
      boEl,
      boOpt,
    ),
    h('section.card', h('h2', 'Disagreements'), disBox),
  );

  let an = null;

  function weightsQuery() {
    const vals = wIn.map((el) => el.value.trim());
    if (vals.every((v) => v === '')) return '';
    for (const [i, v] of vals.entries()) {
      const x = Number(v);
      if (v === '' || !Number.isFinite(x) || x < 0) throw new ApiError(400, 'invalid', `a${i + 1}: give a number ≥ 0`);
    }
    return '?weights=' + vals.join(',');
  }

  // One request at a time (the server computes one analysis of an expert at a time and refuses a
  // second): weights sent during a load are sent again once it has ended. The button stays
  // enabled, only marked busy: a disabled submit button drops Enter in the form, and the weights
  // typed during a load were lost.
  let loading = false;
  let again = false;
  let anTick = null; // shows the status of the analysis being computed; null when none is
  let anStep = '';
  async function load() {
    if (loading) {
      again = true;
      if (anTick) anTick();
      return;
    }
    loading = true;
    try {
      do {
        again = false;
        await loadOnce();
      } while (again && !destroyed);
    } finally {
      loading = false;
    }
  }

  async function loadOnce() {
    clearTimeout(timer); // this load is the one a pending retry or reload would have made
    wErr.textContent = '';
    let q;
    try {
      q = weightsQuery();
    } catch (e) {
      anStatus.textContent = '';
      wErr.textContent = e.message;
      return;
    }
    recompute.setAttribute('aria-busy', 'true');
    const started = Date.now();
    anStep = '';
    const sentAfter = edits;
    anTick = () => anStatus.replaceChildren(h('span.spinner.inline-spin'), ` Computing the analysis${anStep ? ': ' + anStep : '…'} · ${Math.round((Date.now() - started) / 1000)} s` + (again ? ' · then again, with the weights as typed then' : ''));
    anTick();
    const ticking = setInterval(anTick, 1000);
    try {
      an = await get(`/campaigns/${cid}/analysis${q}`, { signal: leaving.signal });
      if (destroyed) return; // the view was left during the request: its charts are gone
      anStatus.textContent = '';
      clearError();
      render(edits === sentAfter);
      if (edits !== sentAfter && !again) staleHint();
    } catch (e) {
      if (destroyed) return;
      if (e.status === 429) {
        // The server computes two analyses at a time (of one expert, one): every open analysis
        // page reloads on a vote, so this one waits its turn instead of showing an error.
        anStatus.textContent = 'An analysis of yours is still being computed (one you left stops in a moment), or two of others are; trying again in a moment…';
        clearTimeout(timer);
        timer = setTimeout(load, 1000 + Math.random() * 1000);
      } else {
        anStatus.textContent = '';
        if (e.status === 400) wErr.textContent = e.detail;
        else showError(e, load);
      }
    } finally {
      clearInterval(ticking);
      anTick = null;
      recompute.removeAttribute('aria-busy');
    }
  }

  // syncWeights: show the answer's weights in the fields (not when some were typed since it was
  // asked for, nor in the field being typed in).
  function render(syncWeights = false) {
    // No designed cost (a campaign without cost weights, until weights are given): an empty one.
    const d = an.designed || { agree: 0, disagree: 0, tie: 0, share: null, by_iteration: [], by_terms: [], disagreements: [] };
    const w = an.weights || {};
    if (syncWeights)
      wIn.forEach((el, i) => {
        if (document.activeElement !== el) el.value = w[`a${i + 1}`] ?? '';
      });
    clear(
      summary,
      h(
        'p.agree-overall#an-overall',
        an.designed ? `${an.duels} duels: ${d.agree} agree, ${d.disagree} disagree, ${d.tie} ${d.tie === 1 ? 'tie' : 'ties'}` + (d.even ? `, ${d.even} between equal costs` : '') + (d.unscored ? `, ${d.unscored} unscored` : '') + ` · share agreeing ${fmt(d.share, 3)}` : `${an.duels} duels · no designed cost: this campaign has no cost weights, type some above`,
      ),
    );
    const fl = an.fitted_linear || {};
    const le = an.learned || {};
    const wt = (x) => (x ? `${fmt(x.a1, 3)}, ${fmt(x.a2, 3)}, ${fmt(x.a3, 3)}` : '–');
    clear(
      consistency,
      h(
        'table.list#an-consistency-table',
        h('thead', h('tr', h('th', 'cost'), h('th', 'weights a1, a2, a3'), h('th', 'in sample'), h('th', `held out${le.folds ? ` (${le.folds}-fold)` : ''}`))),
        h(
          'tbody',
          h('tr', { dataset: { cost: 'designed' } }, h('td', 'designed'), h('td', wt(an.weights)), h('td.num', fmt(d.share, 3)), h('td.num', '–')),
          h('tr', { dataset: { cost: 'fitted' } }, h('td', `fitted linear (${fl.link || '?'})`), h('td', wt(fl.weights)), h('td.num', fmt(fl.share, 3)), h('td.num', fmt(fl.heldout_share, 3))),
          h('tr', { dataset: { cost: 'learned' } }, h('td', `learned (${le.model || 'GP'})`), h('td', '–'), h('td.num', fmt(le.in_sample_share, 3)), h('td.num', fmt(le.heldout_share, 3))),
        ),
      ),
    );
    an.designed = d;
    renderAgreement();
    renderTerms();
    renderScatter();
    renderSubsets();
    renderExperiments();
    renderDisagreements();
    if (an.bo) renderBo(an.bo);
    root.dataset.analysisDuels = String(an.duels);
  }

  function renderAgreement() {
    const rows = an.designed.by_iteration || [];
    const pts = { agree: [], disagree: [], tie: [], even: [] };
    const running = [];
    // The server's share: (agree + even / 2) / (agree + disagree + even); unscored duels (a cost
    // missing) are not drawn.
    let a = 0;
    let n = 0;
    for (const r of rows) {
      if (r.outcome === 'agree') (a++, n++, pts.agree.push([r.iteration, 1, r.duel_seq]));
      else if (r.outcome === 'disagree') (n++, pts.disagree.push([r.iteration, 0, r.duel_seq]));
      else if (r.outcome === 'even') (a += 0.5, n++, pts.even.push([r.iteration, 0.5, r.duel_seq]));
      else if (r.outcome === 'tie') pts.tie.push([r.iteration, 0.5, r.duel_seq]);
      if (n) running.push([r.iteration, a / n]);
    }
    const dis = pts.disagree.map((p) => p[0]);
    chartIn(agreeEl).setOption(
      {
        animation: false,
        grid: { left: 58, right: 16, top: 36, bottom: 44 },
        legend: { top: 0, textStyle: { color: '#222' } },
        tooltip: { trigger: 'item', formatter: (p) => (p.seriesName === 'share so far' ? `iteration ${p.value[0]}: ${fmt(p.value[1], 3)}` : `iteration ${p.value[0]} (duel ${p.value[2]}): ${p.seriesName}`) },
        xAxis: { type: 'value', name: 'iteration', nameLocation: 'middle', nameGap: 28, minInterval: 1, ...AXIS },
        yAxis: { type: 'value', min: 0, max: 1, ...yName('share agreeing', 40), ...AXIS, ...SPLIT },
        series: [
          { name: 'share so far', type: 'line', data: running, symbol: 'none', lineStyle: { color: '#0a5cad', width: 2.5 }, itemStyle: { color: '#0a5cad' } },
          { name: 'agree', type: 'scatter', data: pts.agree, symbolSize: 10, itemStyle: { color: AGREE } },
          { name: 'disagree', type: 'scatter', data: pts.disagree, symbol: CROSS, symbolSize: 12, itemStyle: { color: DISAGREE }, markArea: disagreementBands(dis) },
          { name: 'tie', type: 'scatter', data: pts.tie, symbol: 'emptyCircle', symbolSize: 10, itemStyle: { color: TIE } },
          ...(pts.even.length ? [{ name: 'equal costs', type: 'scatter', data: pts.even, symbol: 'diamond', symbolSize: 10, itemStyle: { color: '#4a4f57' } }] : []),
        ],
      },
      true,
    );
    agreeEl.dataset.disagreements = dis.join(',');
  }

  function renderTerms() {
    const { all, rows } = duelTerms(an);
    termNote.textContent = all
      ? 'Each term of the chosen push (filled) and of the other one (ring) per duel; shaded: the duels whose vote disagreed with the designed cost.'
      : 'Only the disagreements carry both pushes’ terms in this analysis: chosen push (filled), other one (ring).';
    const dis = (an.designed.by_iteration || []).filter((r) => r.outcome === 'disagree').map((r) => r.iteration);
    TERMS.forEach((t, i) => {
      const chosen = [];
      const other = [];
      for (const r of rows) {
        if (r.choice === 'tie') {
          other.push([r.iteration, r.ta[t], r.duel_seq], [r.iteration, r.tb[t], r.duel_seq]);
          continue;
        }
        const [c, o] = r.choice === 'a' ? [r.ta, r.tb] : [r.tb, r.ta];
        chosen.push([r.iteration, c[t], r.duel_seq]);
        other.push([r.iteration, o[t], r.duel_seq]);
      }
      const color = TERM_COLORS[t];
      chartIn(termEls[i]).setOption(
        {
          animation: false,
          title: { text: TERM_TITLES[i], left: 'center', textStyle: { fontSize: 14, color: '#111' } },
          grid: { left: 52, right: 12, top: 32, bottom: 40 },
          tooltip: { trigger: 'item', formatter: (p) => `iteration ${p.value[0]}, ${p.seriesName}: ${fmt(p.value[1], 4)}` },
          xAxis: { type: 'value', name: 'iteration', nameLocation: 'middle', nameGap: 26, minInterval: 1, ...AXIS },
          yAxis: { type: 'value', scale: true, ...AXIS, ...SPLIT },
          series: [
            { name: 'other push', type: 'scatter', data: other, symbol: 'emptyCircle', symbolSize: 9, itemStyle: { color } },
            { name: 'chosen push', type: 'scatter', data: chosen, symbolSize: 10, itemStyle: { color }, markArea: disagreementBands(dis) },
          ],
        },
        true,
      );
      termEls[i].dataset.disagreements = dis.join(',');
    });
  }

  function renderScatter() {
    const ringed = new Set();
    for (const d of an.designed.disagreements || []) for (const s of [d.a, d.b]) if (s) ringed.add(s.experiment_id);
    const exps = (an.experiments || []).filter((e) => Number.isFinite(e.designed_cost) && Number.isFinite(e.learned_cost));
    const all = exps.map((e) => [e.designed_cost, e.learned_cost, e.experiment_id]);
    const marked = exps.filter((e) => ringed.has(e.experiment_id)).map((e) => [e.designed_cost, e.learned_cost, e.experiment_id]);
    const scale = an.learned && an.learned.scale ? ` (${an.learned.scale})` : '';
    chartIn(scatterEl).setOption(
      {
        animation: false,
        grid: { left: 62, right: 16, top: 36, bottom: 44 },
        legend: { top: 0, textStyle: { color: '#222' } },
        tooltip: { trigger: 'item', formatter: (p) => `push ${p.value[2]}: designed ${fmt(p.value[0], 4)}, learned ${fmt(p.value[1], 4)}` },
        xAxis: { type: 'value', scale: true, name: 'designed cost', nameLocation: 'middle', nameGap: 28, ...AXIS, ...SPLIT },
        yAxis: { type: 'value', scale: true, ...yName('learned cost' + scale, 40), ...AXIS, ...SPLIT },
        series: [
          { name: 'push', type: 'scatter', data: all, symbolSize: 9, itemStyle: { color: '#0a5cad', opacity: 0.8 } },
          { name: 'in a disagreement', type: 'scatter', data: marked, symbolSize: 16, itemStyle: { color: 'transparent', borderColor: DISAGREE, borderWidth: 2 } },
        ],
      },
      true,
    );
  }

  function renderSubsets() {
    const rows = an.designed.by_terms || [];
    const names = rows.map((r) => r.terms.map((t) => t.toUpperCase()).join('+'));
    chartIn(subsetsEl).setOption(
      {
        animation: false,
        grid: { left: 76, right: 60, top: 8, bottom: 40 },
        tooltip: { trigger: 'item', formatter: (p) => `${names[p.dataIndex]}: ${fmt(rows[p.dataIndex].share, 3)} (${rows[p.dataIndex].agree} of ${rows[p.dataIndex].agree + rows[p.dataIndex].disagree}, ${rows[p.dataIndex].tie} ties)` },
        xAxis: { type: 'value', min: 0, max: 1, name: 'share agreeing', nameLocation: 'middle', nameGap: 26, ...AXIS, ...SPLIT },
        yAxis: { type: 'category', data: names, inverse: true, ...AXIS },
        series: [
          {
            type: 'bar',
            data: rows.map((r) => r.share),
            itemStyle: { color: '#0a5cad' },
            label: { show: true, position: 'right', color: '#222', formatter: (p) => fmt(p.value, 2) },
            markLine: { symbol: 'none', silent: true, lineStyle: { color: '#555', type: 'dashed' }, data: [{ xAxis: 0.5 }], label: { show: false } },
          },
        ],
      },
      true,
    );
  }

  function shareBar(e) {
    const s = e.term_shares || {};
    return h(
      'div.share-bar',
      { role: 'img', 'aria-label': TERMS.map((t) => `${t.toUpperCase()} ${fmt(100 * (s[t] ?? 0), 2)}%`).join(', ') },
      TERMS.map((t) => h(`span.seg.seg-${t}`, { style: `width:${(100 * Math.max(0, s[t] ?? 0)).toFixed(2)}%`, dataset: { term: t, share: String(s[t] ?? '') }, title: `${t.toUpperCase()} ${fmt(100 * (s[t] ?? 0), 3)}%` })),
    );
  }

  function renderExperiments() {
    const key = sortSel.value === 'designed' ? 'designed_cost' : 'learned_cost';
    // Missing costs (null) last.
    const v = (e) => (Number.isFinite(e[key]) ? e[key] : Infinity);
    const exps = (an.experiments || []).slice().sort((x, y) => v(x) - v(y));
    expTitle.textContent = `Pushes by ${sortSel.value === 'designed' ? 'designed' : 'learned'} cost`;
    if (!exps.length) {
      clear(expBox, h('p.muted', 'No pushes yet.'));
      return;
    }
    const shown = expAll ? exps : exps.slice(0, EXP_FIRST);
    const more =
      exps.length > EXP_FIRST
        ? h('button.btn.small#an-exp-more', { type: 'button', onclick: () => ((expAll = !expAll), renderExperiments()) }, expAll ? `Show the first ${EXP_FIRST}` : `Show all ${exps.length} pushes`)
        : null;
    const rows = shown.map((e, i) =>
      h(
        'tr',
        { dataset: { experimentId: e.experiment_id } },
        h('td.num', { dataset: { label: 'rank' } }, String(i + 1)),
        h('td.num', { dataset: { label: 'push' } }, `#${e.experiment_id}`),
        h('td.num.learned', { dataset: { label: 'learned' } }, `${fmt(e.learned_cost, 4)}${e.learned_std != null ? ` ± ${fmt(e.learned_std, 2)}` : ''}`),
        h('td.num.designed', { dataset: { label: 'designed' } }, fmt(e.designed_cost, 4)),
        h('td.shares', { dataset: { label: 'term shares' } }, shareBar(e), h('span.small.muted', TERMS.map((t) => `J${t[1]} ${fmt(100 * ((e.term_shares || {})[t] ?? 0), 2)}%`).join(' · '))),
      ),
    );
    clear(
      expBox,
      h('p.small.legend-terms', TERMS.map((t) => h('span', h(`span.swatch.seg-${t}`), ` J${t[1]} `))),
      h('table.list.stack#an-exp-table', h('thead', h('tr', h('th', 'rank'), h('th', 'push'), h('th', 'learned cost'), h('th', 'designed cost'), h('th', 'term shares'))), h('tbody', rows)),
      more,
    );
  }
  sortSel.addEventListener('change', () => an && renderExperiments());

  function renderDisagreements() {
    const list = an.designed.disagreements || [];
    if (!list.length) {
      clear(disBox, h('p.muted#an-no-disagreements', 'None: every vote went to the push of lower designed cost (or was a tie).'));
      return;
    }
    const terms = (s) => (s && s.terms ? TERMS.map((t) => `J${t[1]} ${fmt(s.terms[t], 3)}`).join(' · ') : '–');
    const side = (s, chosen) => h(`td${chosen ? '.chosen' : ''}`, { dataset: { label: chosen ? 'voted for' : 'other' } }, h('b', `#${s.experiment_id} cost ${fmt(s.cost, 4)}`), chosen ? h('span.chip.voted', 'voted') : null, h('div.small.muted', terms(s)));
    const rows = list.map((d) => h('tr', { dataset: { duelId: d.duel_id } }, h('td.num', { dataset: { label: 'iteration' } }, String(d.iteration)), h('td.num', { dataset: { label: 'duel' } }, String(d.duel_seq)), side(d.a, d.choice === 'a'), side(d.b, d.choice === 'b')));
    clear(disBox, h('table.list.stack#an-dis-table', h('thead', h('tr', h('th', 'iteration'), h('th', 'duel'), h('th', 'push A'), h('th', 'push B'))), h('tbody', rows)));
  }

  function renderBo(bo) {
    boEl.hidden = false;
    const curve = bo.curve || [];
    const camp = bo.campaign || [];
    const xs = curve.map((p) => p.evaluation);
    const lo = curve.map((p) => p.mean - (p.se || 0));
    const hi = curve.map((p) => p.mean + (p.se || 0));
    chartIn(boEl).setOption(
      {
        animation: false,
        grid: { left: 62, right: 16, top: 36, bottom: 44 },
        legend: { top: 0, textStyle: { color: '#222' }, data: [`${bo.method} (mean of ${bo.seeds} seeds)`, 'campaign pushes'] },
        tooltip: { trigger: 'axis', valueFormatter: (v) => fmt(v, 4) },
        xAxis: { type: 'value', name: 'evaluations (BO) or pushes (campaign)', nameLocation: 'middle', nameGap: 28, minInterval: 1, ...AXIS },
        yAxis: { type: 'value', scale: true, ...yName('best learned cost', 40), ...AXIS, ...SPLIT },
        series: [
          {
            name: '± s.e.',
            type: 'custom',
            data: xs.map((x, k) => [x, lo[k], hi[k]]),
            encode: { x: 0, y: [1, 2] },
            silent: true,
            tooltip: { show: false },
            renderItem: (params, api) => {
              if (params.dataIndex !== 0) return null;
              const up = xs.map((x, k) => api.coord([x, hi[k]]));
              const down = xs.map((x, k) => api.coord([x, lo[k]])).reverse();
              return { type: 'polygon', shape: { points: [...up, ...down] }, style: { fill: '#0a5cad33' } };
            },
          },
          { name: `${bo.method} (mean of ${bo.seeds} seeds)`, type: 'line', data: curve.map((p) => [p.evaluation, p.mean]), symbol: 'none', lineStyle: { color: '#0a5cad', width: 2.5 }, itemStyle: { color: '#0a5cad' } },
          { name: 'campaign pushes', type: 'line', step: 'end', data: camp.map((p) => [p.push, p.best]), symbol: 'none', lineStyle: { color: '#b34d00', width: 2.5 }, itemStyle: { color: '#b34d00' } },
        ],
      },
      true,
    );
    const o = bo.optimum;
    if (o) {
      const push = o.push;
      const pushTerms = push && (push.terms || push.cost_terms);
      clear(
        boOpt,
        h(
          'table.kv#bo-optimum-table',
          h('tr', h('th', 'BO optimum'), h('td', (o.params || []).map((v, i) => `${(an.parameters || [])[i] ?? `x${i + 1}`} ${fmt(v, 4)}`).join(' · '))),
          h('tr', h('th', 'learned cost'), h('td', fmt(o.learned_cost, 4))),
          push ? h('tr', h('th', 'its push'), h('td#bo-optimum-push', `${push.status} · designed cost ${fmt(push.cost, 4)}` + (pushTerms ? ' · ' + TERMS.map((t) => `J${t[1]} ${fmt(pushTerms[t], 3)}`).join(' · ') : ''))) : null,
        ),
      );
    } else boOpt.replaceChildren();
  }

  let boTimer = null;
  let boTick = null; // shows the status of the BO run going; null when none is
  let boStep = '';
  async function runBo() {
    const budget = Number(boBudget.value);
    const seeds = Number(boSeeds.value);
    if (!Number.isInteger(budget) || budget < 2 || !Number.isInteger(seeds) || seeds < 1) {
      boStatus.textContent = 'Budget: a whole number ≥ 2; seeds: a whole number ≥ 1.';
      boStatus.className = 'status-line field-error';
      return;
    }
    boBtn.disabled = true;
    const started = Date.now();
    boStatus.className = 'status-line';
    boStep = '';
    const tick = () => (boStatus.replaceChildren(h('span.spinner.inline-spin'), ` BO running on the server: ${method()} × ${seeds} seeds, ${budget} evaluations each${boStep ? ': ' + boStep : ''} · ${Math.round((Date.now() - started) / 1000)} s`));
    boTick = tick;
    const method = () => boMethod.value;
    tick();
    root.dataset.boState = 'running';
    boTimer = setInterval(tick, 1000);
    try {
      const body = { method: method(), budget, seeds };
      const w = weightsObject();
      if (w) body.weights = w;
      const r = await post(`/campaigns/${cid}/analysis:bo`, body, { signal: leaving.signal });
      if (destroyed) return;
      // The answer is the whole analysis with its "bo" member (the contract), or "bo" alone.
      if (r && r.designed) {
        an = r;
        render();
      } else renderBo(r && r.bo ? r.bo : r);
      boStatus.textContent = `Done in ${Math.round((Date.now() - started) / 100) / 10} s.`;
      root.dataset.boState = 'done';
      clearError();
    } catch (e) {
      if (destroyed) return;
      boStatus.textContent = e.detail || e.message;
      boStatus.className = 'status-line field-error';
      root.dataset.boState = 'error';
    } finally {
      clearInterval(boTimer);
      boTick = null;
      boBtn.disabled = false;
    }
  }
  // The weights typed, for the BO body; null when none or not valid (the GET showed why).
  const weightsObject = () => {
    const v = wIn.map((el) => Number(el.value));
    return wIn.some((el) => el.value.trim() === '') || v.some((x) => !Number.isFinite(x) || x < 0) ? null : { a1: v[0], a2: v[1], a3: v[2] };
  };

  const onResize = () => charts.forEach((c) => c.resize());
  window.addEventListener('resize', onResize);
  const later = () => {
    clearTimeout(timer);
    timer = setTimeout(load, 400);
  };
  // How far this expert's runs are (one analysis and one BO run of an expert at a time, so the
  // events about them while this page waits for an answer are its own run's). Every run begins
  // with the learned cost's first fit: until that one, a step is the end of the run before,
  // whose last events can come after its answer.
  const me = session && session.me ? session.me.id : null;
  const isFirst = (e) => e.stage === 'learned cost' && e.step === 1;
  const progress = (e) => {
    if (!e || e.expert_id !== me) return;
    if (e.run === 'analysis' && anTick && (anStep || isFirst(e))) (anStep = stepText(e)), anTick();
    else if (e.run === 'bo' && boTick && (boStep || isFirst(e))) (boStep = stepText(e)), boTick();
  };
  // A campaign of a few hundred duels was analysed twice a visit before the first load waited for
  // the stream. The load is not awaited: the view can be left during the first one, which then is
  // aborted.
  const loads = loadWhenStreamOpens(load, later);
  const events = campaignEvents(cid, { 'vote-recorded': later, 'vote-undone': later, 'vote-restored': later, 'analysis-progress': progress }, (state) => {
    stream.set(state);
    loads.onState(state);
  });

  return () => {
    destroyed = true;
    leaving.abort();
    clearTimeout(timer);
    clearInterval(boTimer);
    loads.cancel();
    events.close();
    window.removeEventListener('resize', onResize);
    charts.forEach((c) => c.dispose());
  };
}
