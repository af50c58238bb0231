// Model view: posterior mean ±2σ slices through the recommendation, a 2-D heatmap for a chosen
// pair, exploration history (parallel coordinates coloured by iteration), best-so-far over duels
// and over pushes, the recommendation with a button to play its push, and the vote log.
import { get, post, del, campaignEvents, loadWhenStreamOpens, showError, clearError, guarded } from './api.js';
import { h, clear, fmt, when, currentCampaign, escapeHtml, campaignRefused, streamBadge, labOnly } from './dom.js';
import { Clock, TopView, sceneFor, COLORS } from './player.js';

let echartsP = null;
const echarts = () => (echartsP ||= import('/node_modules/echarts/dist/echarts.esm.min.js'));

const AXIS = { axisLabel: { color: '#222', fontSize: 12 }, nameTextStyle: { color: '#222', fontSize: 12 }, axisLine: { lineStyle: { color: '#555' } } };

// Narrower than this, the exploration history's colour scale goes below its axes.
const NARROW_CHART_PX = 480;

export async function mount(root, params, session) {
  if (labOnly(root, session, 'Model')) return;
  const cid = Number(params[0]) || currentCampaign.get();
  if (!cid) {
    clear(root, h('section.card.pad', h('h1', 'No campaign chosen'), h('a', { href: '#/campaigns' }, 'Pick one in Campaigns')));
    return;
  }
  let first = null; // the campaign as this check read it: the first refresh uses it
  try {
    first = await get(`/campaigns/${cid}`);
  } catch (e) {
    if (campaignRefused(root, cid, e)) return;
  }
  currentCampaign.set(cid);
  const charts = [];
  let destroyed = false;
  const ec = await echarts();
  const chartIn = (el) => {
    const c = ec.init(el, null, { renderer: 'canvas' });
    charts.push(c);
    return c;
  };

  const stream = streamBadge();
  const head = h('div.card-head', h('h1#model-title', `Campaign #${cid}`), h('span.muted#model-summary'), h('a.btn.small#analysis-link', { href: `#/analysis/${cid}` }, 'Analysis →'), stream.el);
  const recBox = h('div#rec-box');
  const slicesBox = h('div.slices#slices');
  const pairA = h('select#pair-a', { 'aria-label': 'first parameter' });
  const pairB = h('select#pair-b', { 'aria-label': 'second parameter' });
  const heatEl = h('div.chart.tall#heatmap');
  const parEl = h('div.chart.tall#parallel');
  const bestDuelsEl = h('div.chart#best-duels');
  const bestPushEl = h('div.chart#best-pushes');
  const logBox = h('div#vote-log');
  const playBox = h('div#rec-play', { hidden: true });
  clear(
    root,
    h('section.card', head, h('div.rec-grid', recBox, playBox)),
    h('section.card', h('h2', 'Posterior cost along each parameter'), h('p.muted.small', 'Mean and ±2σ band of the model (latent cost, lower is better) on slices through the recommendation; orange ticks: parameter values of the pushes run.'), slicesBox),
    h('section.card.two', h('div', h('h2', 'Two parameters'), h('div.pair', pairA, h('span', '×'), pairB), heatEl), h('div', h('h2', 'Exploration history'), h('p.muted.small', 'Every push, coloured by the order it ran in.'), parEl)),
    h('section.card.two', h('div', h('h2', 'Best so far, per duel'), bestDuelsEl), h('div', h('h2', 'Best so far, per push run'), bestPushEl)),
    h('section.card', h('h2', 'Vote log'), logBox),
  );

  let campaign = null;
  let scene = null;
  const modelPath = (vary, n, at) => `/campaigns/${cid}/model?vary=${vary.map(encodeURIComponent).join(',')}&n=${n}` + (at ? `&at=${at.join(',')}` : '');

  // The button and its note stay in place across refreshes (only the table is redrawn), so a press
  // on Play while a vote's refresh lands still clicks.
  let recTable = h('table.kv#rec-table');
  const playBtn = h('button.btn.primary#play-rec', { disabled: true, onclick: playRecommended }, '▶ Play its push');
  const simOnly = h('p.muted.small', { hidden: true }, 'Playing needs the sim backend.');
  clear(recBox, h('h2', 'Recommendation'), recTable, playBtn, simOnly);

  function renderRec() {
    const rec = campaign.recommended;
    const p = campaign.progress || {};
    document.getElementById('model-title').textContent = campaign.name;
    document.getElementById('model-summary').textContent = `${campaign.method} · ${campaign.backend} · ${p.votes ?? 0} votes · ${p.experiments_executed ?? 0} pushes · ${campaign.status}`;
    const rows = rec
      ? campaign.space.map((s) => h('tr', h('th', s.name), h('td', fmt(rec[s.name], 4) + (s.unit ? ' ' + s.unit : '')), h('td.muted.small', `[${s.low}, ${s.high}]`)))
      : [h('tr', h('td', 'no recommendation yet (it comes with the first proposal)'))];
    const table = h('table.kv#rec-table', rows);
    recTable.replaceWith(table);
    recTable = table;
    playBtn.disabled = !rec || campaign.backend !== 'sim';
    simOnly.hidden = campaign.backend === 'sim';
  }

  async function playRecommended() {
    try {
      const r = await post(`/campaigns/${cid}/recommended:simulate`);
      clearError();
      const canvas = h('canvas#rec-canvas');
      const clock = new Clock();
      const view = new TopView(canvas, 'a');
      clock.views.push(view);
      clear(playBox, h('h2', 'Recommended push'), canvas, h('p.small', `cost ${fmt(r.cost, 4)} · ${r.status} · ${r.steps ?? '–'} steps`), h('button.btn.small', { onclick: () => clock.toggle() }, 'Play / pause'));
      playBox.hidden = false;
      view.set(scene, r.trajectory, null);
      clock.load([r.trajectory]);
      stopRecClock = () => clock.stop();
    } catch (e) {
      showError(e, playRecommended);
    }
  }
  let stopRecClock = () => {};

  async function renderSlices(exps) {
    const space = campaign.space;
    if (slicesBox.children.length !== space.length) clear(slicesBox, space.map((s) => h('div.chart.slice', { dataset: { param: s.name } })));
    const results = await Promise.allSettled(space.map((s) => get(modelPath([s.name], 41))));
    results.forEach((r, i) => {
      const el = slicesBox.children[i];
      const s = space[i];
      if (r.status === 'rejected') {
        el.replaceChildren(h('p.field-error', `${s.name}: ${r.reason.message}`));
        el.__chart = null;
        return;
      }
      const m = r.value;
      const xs = m.points.map((p) => p[0]);
      const lo = m.mean.map((v, k) => v - 2 * m.std[k]);
      const hi = m.mean.map((v, k) => v + 2 * m.std[k]);
      el.dataset.hash = String(m.mean.reduce((a, v) => a + v, 0).toFixed(6));
      // pushes run, as a rug under the band (their costs are not on the model's latent scale)
      const floor = Math.min(...lo);
      const dots = exps.filter((e) => e.params).map((e) => [e.params[s.name], floor]);
      if (!el.__chart) {
        el.replaceChildren();
        el.__chart = chartIn(el);
      }
      el.__chart.setOption(
        {
          animation: false,
          title: { text: s.name + (s.unit ? ` (${s.unit})` : ''), left: 'center', textStyle: { fontSize: 14, color: '#111' } },
          grid: { left: 48, right: 12, top: 32, bottom: 28 },
          tooltip: { trigger: 'axis', valueFormatter: (v) => fmt(v, 4) },
          xAxis: { type: 'value', min: s.low, max: s.high, ...AXIS },
          yAxis: { type: 'value', scale: true, name: 'predicted cost', nameTextStyle: { color: '#444' }, ...AXIS, splitLine: { lineStyle: { color: '#e6e6e6' } } },
          series: [
            {
              // the ±2σ band as one polygon (upper edge, then the lower edge backwards)
              name: '±2σ',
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
            { name: 'mean', type: 'line', data: xs.map((x, k) => [x, m.mean[k]]), lineStyle: { color: '#0a5cad', width: 2.5 }, symbol: 'none' },
            { name: 'pushes', type: 'scatter', data: dots, symbol: 'rect', symbolSize: [3, 12], itemStyle: { color: '#b34d00' }, tooltip: { show: false } },
            campaign.recommended
              ? { type: 'line', markLine: { symbol: 'none', silent: true, lineStyle: { color: '#111', type: 'dashed' }, data: [{ xAxis: campaign.recommended[s.name] }], label: { formatter: 'rec.' } }, data: [] }
              : { type: 'line', data: [] },
          ],
        },
        true,
      );
    });
  }

  async function renderHeat() {
    const a = pairA.value,
      b = pairB.value;
    // An axis named as the slices are titled: the parameter and its unit.
    const withUnit = (name) => {
      const p = campaign.space.find((s) => s.name === name);
      return p && p.unit ? `${name} (${p.unit})` : name;
    };
    if (!a || !b || a === b) {
      heatEl.replaceChildren(h('p.muted', 'Choose two different parameters.'));
      heatEl.__chart = null;
      return;
    }
    let m;
    try {
      m = await get(modelPath([a, b], 25));
    } catch (e) {
      heatEl.replaceChildren(h('p.field-error', e.message));
      heatEl.__chart = null;
      return;
    }
    const xs = [...new Set(m.points.map((p) => p[0]))];
    const ys = [...new Set(m.points.map((p) => p[1]))];
    const data = m.points.map((p, k) => [xs.indexOf(p[0]), ys.indexOf(p[1]), m.mean[k]]);
    const min = Math.min(...m.mean),
      max = Math.max(...m.mean);
    if (!heatEl.__chart) {
      heatEl.replaceChildren();
      heatEl.__chart = chartIn(heatEl);
    }
    heatEl.__chart.setOption(
      {
        animation: false,
        tooltip: { formatter: (p) => `${escapeHtml(a)} ${fmt(xs[p.value[0]], 3)}, ${escapeHtml(b)} ${fmt(ys[p.value[1]], 3)}: cost ${fmt(p.value[2], 4)}` },
        grid: { left: 56, right: 72, top: 10, bottom: 44 },
        xAxis: { type: 'category', name: withUnit(a), nameLocation: 'middle', nameGap: 28, data: xs.map((v) => fmt(v, 3)), ...AXIS, axisLabel: { ...AXIS.axisLabel, interval: 5 } },
        yAxis: { type: 'category', name: withUnit(b), nameLocation: 'middle', nameGap: 40, data: ys.map((v) => fmt(v, 3)), ...AXIS, axisLabel: { ...AXIS.axisLabel, interval: 5 } },
        visualMap: { min, max, calculable: true, orient: 'vertical', right: 0, top: 'middle', text: ['high cost', 'low'], textStyle: { color: '#222' }, inRange: { color: ['#0b3d91', '#3f7fbf', '#f2f2f2', '#e08a3c', '#8a3b00'] } },
        series: [{ type: 'heatmap', data, progressive: 0 }],
      },
      true,
    );
  }

  function renderParallel(exps) {
    const space = campaign.space;
    const done = exps.filter((e) => e.params);
    const dims = [...space.map((s, i) => ({ dim: i, name: s.name, min: s.low, max: s.high })), { dim: space.length, name: 'cost', scale: true }];
    const data = done.map((e, k) => [...space.map((s) => e.params[s.name]), e.cost ?? null, k + 1]);
    if (!parEl.__chart) parEl.__chart = chartIn(parEl);
    // On a phone the colour scale goes below the axes: beside them it left each axis too little
    // room for its name. (The chart is 348 px wide on a phone, 597 px on a 1280 px tablet.)
    const narrow = parEl.clientWidth < NARROW_CHART_PX;
    parEl.__narrow = narrow;
    const scale = narrow ? { orient: 'horizontal', left: 'center', bottom: 0, itemWidth: 14, itemHeight: 160 } : { right: 0, top: 'middle' };
    parEl.__chart.setOption(
      {
        animation: false,
        parallelAxis: dims.map((d) => ({ ...d, ...AXIS, nameTextStyle: { color: '#111', fontSize: 12 } })),
        parallel: narrow ? { left: 34, right: 34, top: 30, bottom: 64 } : { left: 40, right: 110, top: 30, bottom: 24 },
        visualMap: { min: 1, max: Math.max(2, done.length), dimension: space.length + 1, ...scale, text: ['late', 'early'], textStyle: { color: '#222' }, inRange: { color: ['#c6dbef', '#0a5cad', '#08306b'] }, calculable: true },
        series: [{ type: 'parallel', data, lineStyle: { width: 2, opacity: 0.8 } }],
      },
      true,
    );
  }

  function renderBest(hist) {
    const rows = hist.duels || [];
    const byDuel = rows.filter((r) => r.best_cost_so_far !== null).map((r) => [r.seq, r.best_cost_so_far]);
    const byPush = rows.filter((r) => r.best_cost_so_far !== null).map((r) => [r.experiments_executed, r.best_cost_so_far]);
    const opt = (data, xname) => ({
      animation: false,
      grid: { left: 60, right: 16, top: 14, bottom: 44 },
      tooltip: { trigger: 'axis', valueFormatter: (v) => fmt(v, 4) },
      xAxis: { type: 'value', name: xname, nameLocation: 'middle', nameGap: 28, minInterval: 1, ...AXIS },
      // Named beside the axis: above it the name fell outside the chart.
      yAxis: { type: 'value', name: 'best cost seen', nameLocation: 'middle', nameGap: 36, nameRotate: 90, scale: true, ...AXIS, splitLine: { lineStyle: { color: '#e6e6e6' } } },
      series: [{ type: 'line', step: 'end', data, lineStyle: { color: '#b34d00', width: 2.5 }, itemStyle: { color: '#b34d00' } }],
    });
    if (!bestDuelsEl.__chart) bestDuelsEl.__chart = chartIn(bestDuelsEl);
    if (!bestPushEl.__chart) bestPushEl.__chart = chartIn(bestPushEl);
    bestDuelsEl.__chart.setOption(opt(byDuel, 'duel'), true);
    bestPushEl.__chart.setOption(opt(byPush, 'pushes run (robot time)'), true);
  }

  // One undo or restore at a time, and none in the 400 ms after one: the row's button turns from
  // Undo into Restore where it is, and a double tap undid a vote and restored it (a UI probe).
  let logBusy = false;
  let logArmedAt = 0;
  async function voteAction(v, undo) {
    if (logBusy || performance.now() < logArmedAt) return;
    logBusy = true;
    try {
      if (undo) await del(`/votes/${v.id}`);
      else await post(`/votes/${v.id}:restore`);
      clearError();
      await refresh();
    } catch (e) {
      showError(e, () => voteAction(v, undo));
    } finally {
      logBusy = false;
      logArmedAt = performance.now() + 400;
    }
  }

  // seqOf: duel id -> its number in the campaign, as the duel page numbers it (the log gave the
  // database id: "duel 6" there was "duel 4" on the duel page, a UI probe found).
  function renderLog(votes, seqOf) {
    const list = votes.filter((v) => v.kind === 'vote');
    if (!list.length) {
      clear(logBox, h('p.muted', 'No votes yet.'));
      return;
    }
    const rows = list
      .slice()
      .reverse()
      .map((v) =>
        h(
          `tr${v.active ? '' : '.undone'}`,
          { dataset: { voteId: v.id } },
          h('td.vl-when', when(v.created_at)),
          h('td.vl-duel', `duel ${seqOf.get(v.duel_id) ?? v.duel_id}`),
          h('td.vl-voter', v.expert || `#${v.expert_id}`),
          h('td.vl-vote', h(`span.outcome.o-${v.outcome}`, v.outcome === 'tie' ? 'tie' : `${v.outcome.toUpperCase()} better`)),
          h('td.vl-state', v.active ? (v.primary ? 'active' : 'active (not primary)') : 'undone'),
          h(
            'td.vl-act',
            v.active
              ? h('button.btn.small.ghost', { onclick: () => voteAction(v, true), dataset: { act: 'undo' } }, 'Undo')
              : h('button.btn.small', { onclick: () => voteAction(v, false), dataset: { act: 'restore' } }, 'Restore'),
          ),
        ),
      );
    const byExpert = {};
    for (const v of list) if (v.active) byExpert[v.expert || v.expert_id] = (byExpert[v.expert || v.expert_id] || 0) + 1;
    clear(
      logBox,
      h('p.small', 'Active votes per expert: ', Object.entries(byExpert).map(([k, n]) => `${k} ${n}`).join(' · ') || '–'),
      h('div.table-wrap', h('table.list.stack#vote-table', h('thead', h('tr', h('th', 'time'), h('th', 'duel'), h('th', 'expert'), h('th', 'vote'), h('th', 'state'), h('th', ''))), h('tbody', rows))),
    );
  }

  let refreshing = null;
  let lastExperiments = null; // the last list drawn, for a redraw on resize
  async function refresh() {
    if (refreshing) return refreshing;
    refreshing = (async () => {
      campaign = first || (await get(`/campaigns/${cid}`));
      first = null;
      if (!scene) scene = await sceneFor(campaign.backend);
      if (!pairA.options.length) {
        for (const s of campaign.space) {
          pairA.appendChild(h('option', { value: s.name }, s.name));
          pairB.appendChild(h('option', { value: s.name }, s.name));
        }
        pairB.selectedIndex = Math.min(1, campaign.space.length - 1);
      }
      renderRec();
      const [exps, hist, votes] = await Promise.all([get(`/campaigns/${cid}/experiments`), get(`/campaigns/${cid}/history`), get(`/campaigns/${cid}/votes`)]);
      const list = exps.experiments || [];
      lastExperiments = list;
      await Promise.all([renderSlices(list), renderHeat()]);
      renderParallel(list);
      renderBest(hist);
      renderLog(votes.votes || [], new Map((hist.duels || []).map((r) => [r.duel_id, r.seq])));
      root.dataset.votes = String((campaign.progress || {}).votes ?? 0);
      clearError();
    })();
    try {
      await refreshing;
    } catch (e) {
      if (!destroyed) showError(e, refresh);
    } finally {
      refreshing = null;
    }
  }
  pairA.addEventListener('change', renderHeat);
  pairB.addEventListener('change', renderHeat);
  const onResize = () => charts.forEach((c) => c.resize());
  window.addEventListener('resize', onResize);
  // A phone turned, or a window narrowed: the exploration history's colour scale changes side,
  // once the chart's own box has its new width.
  const parWatch = new ResizeObserver(() => {
    if (lastExperiments && parEl.__chart && parEl.clientWidth > 0 && (parEl.clientWidth < NARROW_CHART_PX) !== parEl.__narrow) renderParallel(lastExperiments);
  });
  parWatch.observe(parEl);

  let timer = null;
  const later = () => {
    clearTimeout(timer);
    timer = setTimeout(refresh, 300);
  };
  const refreshes = loadWhenStreamOpens(refresh, later);
  const events = campaignEvents(cid, { 'duel-ready': later, 'vote-recorded': later, 'vote-undone': later, 'vote-restored': later, 'campaign-status': later }, (state) => {
    stream.set(state);
    refreshes.onState(state);
  });
  await refreshes.done;

  return () => {
    destroyed = true;
    clearTimeout(timer);
    refreshes.cancel();
    events.close();
    stopRecClock();
    window.removeEventListener('resize', onResize);
    parWatch.disconnect();
    charts.forEach((c) => c.dispose());
  };
}
