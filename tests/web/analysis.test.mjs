// The analysis view against the real server: a sim campaign voted through the API by a scripted
// oracle that disagrees with the designed cost now and then (and ties once), then the page is
// opened and checked for what a person sees: every chart has as many points as the API gives,
// the disagreements are marked at their iterations, the pushes are sorted by learned cost with
// each term's share, new weights recompute, and BO on the learned cost runs with progress shown.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { startServer, launch, openPage, api, simCampaign, PHONE, hasRoute, holdEventStream, voteNext } from './harness.mjs';

let server;
let browser;
let cid;
const DUELS = 9;

// Votes by the designed cost a·J with a = (0.1, 1, 1), except: iterations 3 and 7 go to the
// worse push, iteration 5 is a tie.
async function voteCampaign() {
  const c = await simCampaign(server, server.admin, { name: 'analysis', method: 'random', init_duels: 2, budget: DUELS, seed: 5, cost_weights: { a1: 0.1, a2: 1, a3: 1 } });
  for (let i = 1; i <= DUELS; i++) {
    const n = await api(server, server.admin, 'POST', `/campaigns/${c.id}/duels:next?wait=60&trajectories=false`);
    assert.equal(n.status, 200, JSON.stringify(n.body));
    const d = n.body.duel;
    const better = d.a.cost <= d.b.cost ? 'a' : 'b';
    const outcome = i === 5 ? 'tie' : i === 3 || i === 7 ? (better === 'a' ? 'b' : 'a') : better;
    const v = await api(server, server.admin, 'POST', `/duels/${d.id}/vote`, { outcome, vote_id: `an-${d.id}` });
    assert.ok(v.status === 200 || v.status === 201, JSON.stringify(v.body));
  }
  return c.id;
}

before(async () => {
  server = await startServer();
  browser = await launch();
  // Another campaign's duel first, so that the analysed campaign's duel ids are not its numbers.
  const other = await simCampaign(server, server.admin, { name: 'first', method: 'random', init_duels: 2, budget: 2, seed: 4 });
  assert.equal((await api(server, server.admin, 'POST', `/campaigns/${other.id}/duels:next?wait=60&trajectories=false`)).status, 200);
  cid = await voteCampaign();
});
after(async () => {
  await browser?.close();
  await server?.stop();
});

// What the page's charts hold: series name -> data, per chart element.
const chartData = (page, sel) =>
  page.evaluate(async (s) => {
    const el = document.querySelector(s);
    const ec = await import('/node_modules/echarts/dist/echarts.esm.min.js');
    const c = ec.getInstanceByDom(el);
    const o = c.getOption();
    return o.series.map((x) => ({ name: x.name, data: x.data, marks: x.markArea ? x.markArea.data.map((d) => (d[0].xAxis + d[1].xAxis) / 2) : [] }));
  }, sel);

// The analysis through the API, as the page's own requests may hold the expert's one analysis at
// a time (429 too_many_runs): retried for up to 10 s.
async function analysisApi(query = '') {
  for (let t = 0; ; t++) {
    const r = await api(server, server.admin, 'GET', `/campaigns/${cid}/analysis${query}`);
    if (r.status !== 429 || t >= 50) return r;
    await new Promise((res) => setTimeout(res, 200));
  }
}

test('the analysis page shows what the API computes', async () => {
  assert.ok(await hasRoute(server, 'GET', `/campaigns/${cid}/analysis`), 'GET /campaigns/{id}/analysis is not on this server');
  const r = await analysisApi();
  assert.equal(r.status, 200, JSON.stringify(r.body));
  const an = r.body;
  assert.equal(an.duels, DUELS);
  const dis = an.designed.by_iteration.filter((x) => x.outcome === 'disagree').map((x) => x.iteration);
  assert.ok(dis.length >= 2, 'the oracle disagreed twice: ' + JSON.stringify(an.designed.by_iteration));
  assert.equal(an.designed.tie, 1);

  const u = await openPage(browser, server, { token: server.admin });
  const p = u.page;
  // From the campaign page (the model view) by its link.
  await p.goto(`${server.url}/#/model/${cid}`);
  await p.click('#analysis-link');
  await p.waitForSelector('#an-exp-table');
  await p.waitForFunction(() => document.querySelector('#view').dataset.analysisDuels);
  assert.match(await p.textContent('#an-overall'), new RegExp(`${an.designed.agree} agree, ${an.designed.disagree} disagree, 1 tie\\b`));

  // Agreement per iteration: one mark per vote, the disagreements as crosses and shaded bands.
  const agree = await chartData(p, '#an-agreement');
  const byName = Object.fromEntries(agree.map((s) => [s.name, s]));
  assert.equal(byName.agree.data.length, an.designed.agree);
  assert.equal(byName.tie.data.length, an.designed.tie);
  assert.deepEqual(byName.disagree.data.map((d) => d[0]), dis);
  assert.deepEqual(byName.disagree.marks, dis);
  assert.ok(byName.disagree.data.every((d) => d[1] === 0));
  const running = byName['share so far'].data;
  assert.ok(Math.abs(running[running.length - 1][1] - an.designed.share) < 1e-9, 'the running share ends at the API share');

  // Cost terms: per term, the chosen push of every voted duel, disagreements shaded.
  for (const t of ['j1', 'j2', 'j3']) {
    const s = Object.fromEntries((await chartData(p, `#an-term-${t}`)).map((x) => [x.name, x]));
    const voted = an.designed.by_iteration.filter((x) => x.choice !== 'tie' && x.outcome !== 'unscored');
    if (an.designed.by_iteration.every((x) => x.a && (x.a.terms || x.a.experiment_id))) {
      assert.equal(s['chosen push'].data.length, voted.length, t);
      assert.equal(s['other push'].data.length, voted.length + 2 * an.designed.tie, t);
    }
    assert.deepEqual(s['chosen push'].marks, dis, t);
  }

  // Learned against designed: one point per push, at its costs.
  const sc = Object.fromEntries((await chartData(p, '#an-scatter')).map((x) => [x.name, x]));
  assert.equal(sc.push.data.length, an.experiments.length);
  for (const [k, e] of an.experiments.entries()) assert.deepEqual(sc.push.data[k].slice(0, 2), [e.designed_cost, e.learned_cost]);
  const ringed = new Set(an.designed.disagreements.flatMap((d) => [d.a.experiment_id, d.b.experiment_id]));
  assert.equal(sc['in a disagreement'].data.length, ringed.size);

  // Pushes sorted by learned cost, each with its term shares as bar widths.
  const rows = await p.$$eval('#an-exp-table tbody tr', (trs) =>
    trs.map((tr) => ({ id: Number(tr.dataset.experimentId), widths: [...tr.querySelectorAll('.seg')].map((s) => s.style.width) })),
  );
  const sorted = an.experiments.slice().sort((x, y) => x.learned_cost - y.learned_cost);
  assert.deepEqual(rows.map((x) => x.id), sorted.map((e) => e.experiment_id));
  for (const [k, e] of sorted.entries())
    assert.deepEqual(rows[k].widths.map(parseFloat), ['j1', 'j2', 'j3'].map((t) => Number((100 * e.term_shares[t]).toFixed(2))));
  await p.selectOption('#an-sort', 'designed');
  const byDesigned = await p.$$eval('#an-exp-table tbody tr', (trs) => trs.map((tr) => Number(tr.dataset.experimentId)));
  assert.deepEqual(byDesigned, an.experiments.slice().sort((x, y) => x.designed_cost - y.designed_cost).map((e) => e.experiment_id));

  // Shares by subset of terms: one bar per subset.
  const sub = await chartData(p, '#an-subsets');
  assert.deepEqual(sub[0].data, an.designed.by_terms.map((x) => x.share));
  // The disagreements table, one row per disagreement.
  assert.equal(await p.locator('#an-dis-table tbody tr').count(), an.designed.disagreements.length);
  // Its duel column numbers each duel as the duel page and the vote log do, not by its id.
  const hist = await api(server, server.admin, 'GET', `/campaigns/${cid}/history`);
  const seqOf = new Map(hist.body.duels.map((r) => [r.duel_id, r.seq]));
  const shown = await p.$$eval('#an-dis-table tbody tr', (trs) => trs.map((tr) => [Number(tr.dataset.duelId), tr.querySelector('td[data-label="duel"]').textContent]));
  assert.ok(shown.some(([id]) => id !== seqOf.get(id)), 'the check needs ids other than numbers');
  assert.deepEqual(shown.map(([, text]) => text), shown.map(([id]) => String(seqOf.get(id))));
  u.check();
  await u.context.close();
});

test('the analysis page catches up with a vote cast before its event stream opened', async () => {
  // Events sent while the stream is not open are not replayed, so the page reloads when it opens.
  const c = await simCampaign(server, server.admin, { name: 'analysis catch-up', method: 'random', init_duels: 2, budget: 4, seed: 6 });
  await voteNext(server, c.id, 'a', 'cu');
  await voteNext(server, c.id, 'a', 'cu');
  const u = await openPage(browser, server, { token: server.admin });
  const openStream = await holdEventStream(u.page, c.id);
  await u.page.goto(`${server.url}/#/analysis/${c.id}`);
  await u.page.waitForFunction(() => document.getElementById('view').dataset.analysisDuels === '2');
  await voteNext(server, c.id, 'a', 'cu');
  await openStream();
  await u.page.waitForFunction(() => document.getElementById('view').dataset.analysisDuels === '3', null, { timeout: 5000 });
  u.check();
  await u.context.close();
});

test('new weights recompute, and bad ones are refused at the field', async () => {
  const u = await openPage(browser, server, { token: server.admin });
  const p = u.page;
  await p.goto(`${server.url}/#/analysis/${cid}`);
  await p.waitForSelector('#an-exp-table');
  const want = await analysisApi('?weights=0,1,0');
  assert.equal(want.status, 200, JSON.stringify(want.body));
  await p.fill('#w-a1', '0');
  await p.fill('#w-a2', '1');
  await p.fill('#w-a3', '0');
  await p.click('#w-apply');
  await p.waitForFunction((s) => document.querySelector('#an-overall').textContent.includes(s), `share agreeing ${Number(want.body.designed.share.toPrecision(3))}`);
  const agree = Object.fromEntries((await chartData(p, '#an-agreement')).map((x) => [x.name, x]));
  assert.equal(agree.disagree.data.length, want.body.designed.disagree);
  await p.fill('#w-a2', '-1');
  await p.click('#w-apply');
  await p.waitForSelector('#w-error:not(:empty)');
  u.check();
  await u.context.close();
});

// The server computes one analysis of an expert at a time and answers a second with 429: weights
// sent again during a load wait for it, and the last ones typed are those shown.
test('weights sent twice during a load go one at a time, the last ones win', async () => {
  const want = await analysisApi('?weights=0,1,3'); // before the page, whose analyses it would hold up
  assert.equal(want.status, 200, JSON.stringify(want.body));
  const u = await openPage(browser, server, { token: server.admin });
  const p = u.page;
  let open = 0;
  let most = 0;
  const asked = [];
  await p.route(/\/analysis(\?|$)/, async (route) => {
    open += 1;
    most = Math.max(most, open);
    asked.push(new URL(route.request().url()).searchParams.get('weights'));
    await new Promise((r) => setTimeout(r, 400)); // a slow analysis
    await route.continue();
    open -= 1;
  });
  await p.goto(`${server.url}/#/analysis/${cid}`);
  await p.waitForSelector('#an-exp-table');
  // The page's own loads first (the first one, and one when its event stream opens).
  for (let quiet = 0; quiet < 5; ) {
    const n = asked.length;
    await new Promise((r) => setTimeout(r, 200));
    quiet = open === 0 && asked.length === n ? quiet + 1 : 0;
  }
  const own = asked.length;
  await p.fill('#w-a1', '0');
  await p.fill('#w-a2', '1');
  await p.fill('#w-a3', '0');
  await p.press('#w-a3', 'Enter');
  await p.fill('#w-a3', '2');
  await p.press('#w-a3', 'Enter');
  await p.fill('#w-a3', '3');
  await p.press('#w-a3', 'Enter');
  for (let t = 0; t < 100 && (asked.at(-1) !== '0,1,3' || open > 0); t++) await new Promise((r) => setTimeout(r, 100));
  await p.waitForFunction((n) => document.querySelector('#an-overall').textContent.includes(n), `share agreeing ${Number(want.body.designed.share.toPrecision(3))}`);
  assert.equal(most, 1, `${most} analyses were asked for at once`);
  assert.equal(asked.at(-1), '0,1,3');
  // The first weights, then one request for the two sent while those were computed. Before, the
  // two were dropped: Enter in a form whose submit button is disabled does nothing.
  assert.deepEqual(asked.slice(own), ['0,1,0', '0,1,3']);
  assert.equal(await p.locator('#banner').isHidden(), true, 'an error banner is shown');
  u.check();
  await u.context.close();
});

// A UI probe typed weights while the first analysis was computed and pressed Recompute: the
// answer wrote the old weights back into the fields, and the recompute sent those. Typed weights
// now stay, the recompute sends them, and the fields show the campaign's weights from the start.
test('weights typed during a load stay and are the ones the recompute sends', async () => {
  const u = await openPage(browser, server, { token: server.admin });
  const p = u.page;
  const asked = [];
  let release;
  const held = new Promise((r) => (release = r));
  await p.route(/\/analysis(\?|$)/, async (route) => {
    asked.push(new URL(route.request().url()).searchParams.get('weights'));
    if (asked.length === 1) await held;
    await route.continue();
  });
  const c = (await api(server, server.admin, 'GET', `/campaigns/${cid}`)).body;
  await p.goto(`${server.url}/#/analysis/${cid}`);
  await p.waitForFunction(() => /Computing the analysis/.test(document.querySelector('#an-status')?.textContent || ''));
  assert.equal(await p.inputValue('#w-a2'), String(c.cost_weights.a2), 'the fields show the campaign\'s weights during the first load');
  await p.fill('#w-a1', '2');
  await p.fill('#w-a2', '3');
  await p.fill('#w-a3', '4');
  await p.click('#w-apply');
  await p.waitForFunction(() => /then again, with the weights as typed then/.test(document.querySelector('#an-status').textContent));
  release();
  for (let t = 0; t < 100 && asked.length < 2; t++) await new Promise((r) => setTimeout(r, 100));
  assert.equal(asked[1], '2,3,4', `the recompute asked for ${asked[1]}`);
  await p.waitForFunction(() => document.querySelector('#an-status').textContent === '');
  assert.deepEqual([await p.inputValue('#w-a1'), await p.inputValue('#w-a2'), await p.inputValue('#w-a3')], ['2', '3', '4']);
  u.check();
  await u.context.close();
});

// A UI probe's campaign of 300 pushes listed them all, and BO ended 12,000 px down the page: the
// best 20 are listed, all on request, and the heading says the order.
test('the pushes list shows the best 20, and all on request', async () => {
  const c = await simCampaign(server, server.admin, { name: 'many pushes', method: 'random', init_duels: 2, budget: 12, seed: 8 });
  for (let i = 0; i < 12; i++) await voteNext(server, c.id, 'a', 'many');
  const n = (await api(server, server.admin, 'GET', `/campaigns/${c.id}/analysis`)).body.experiments.length;
  assert.ok(n > 20, `${n} pushes`);
  const u = await openPage(browser, server, { token: server.admin });
  const p = u.page;
  await p.goto(`${server.url}/#/analysis/${c.id}`);
  await p.waitForSelector('#an-exp-table');
  const count = () => p.$$eval('#an-exp-table tbody tr', (trs) => trs.length);
  assert.equal(await count(), 20);
  assert.equal(await p.textContent('#an-exp-more'), `Show all ${n} pushes`);
  await p.click('#an-exp-more');
  assert.equal(await count(), n);
  await p.selectOption('#an-sort', 'designed');
  assert.equal(await count(), n, 'the choice holds across a new order');
  assert.equal(await p.textContent('#an-exp-title'), 'Pushes by designed cost');
  await p.click('#an-exp-more');
  assert.equal(await count(), 20);
  u.check();
  await u.context.close();
});

// Every open analysis page reloads on a vote and the server computes two analyses at a time:
// a page answered 429 waits its turn and says so, with no error banner.
test('an analysis refused as busy (429) is retried, not shown as an error', async () => {
  const u = await openPage(browser, server, { token: server.admin });
  const p = u.page;
  let refused = 0;
  let asked = 0;
  await p.route(/\/analysis(\?|$)/, async (route) => {
    asked += 1;
    if (refused < 2) {
      refused += 1;
      return route.fulfill({ status: 429, contentType: 'application/json', body: JSON.stringify({ error: { code: 'too_many_runs', message: 'an analysis of yours, or two in all, is being computed; retry when it ends' } }) });
    }
    return route.continue();
  });
  await p.goto(`${server.url}/#/analysis/${cid}`);
  await p.waitForFunction(() => /An analysis of yours is still being computed/.test(document.querySelector('#an-status')?.textContent || ''));
  assert.equal(await p.locator('#banner').isHidden(), true, 'a busy server is shown as an error');
  await p.waitForSelector('#an-exp-table', { timeout: 15000 });
  await p.waitForFunction(() => document.querySelector('#an-status').textContent === ''); // a reload on the stream's opening may still run
  assert.equal(await p.locator('#banner').isHidden(), true);
  assert.ok(asked >= 3, `${asked} requests`);
  u.check();
  await u.context.close();
});

// The server computes one analysis of an expert at a time and stops one whose client has gone:
// leaving the page aborts its request, so the place is freed. Before, the request went on after
// the view was left (and the first load could not be left at all).
test('leaving the analysis page aborts its request', async () => {
  const u = await openPage(browser, server, { token: server.admin });
  const p = u.page;
  let held = null;
  await p.route(/\/analysis(\?|$)/, async (route) => {
    held = route;
    await new Promise((r) => setTimeout(r, 1500));
    await route.continue().catch(() => {}); // aborted by then
  });
  const failed = [];
  p.on('requestfailed', (r) => /\/analysis/.test(r.url()) && failed.push(r.failure()?.errorText || ''));
  await p.goto(`${server.url}/#/analysis/${cid}`);
  for (let t = 0; t < 100 && !held; t++) await new Promise((r) => setTimeout(r, 50));
  assert.ok(held, 'the analysis was asked for');
  await p.evaluate(() => (location.hash = '#/campaigns'));
  for (let t = 0; t < 40 && failed.length === 0; t++) await new Promise((r) => setTimeout(r, 50));
  assert.equal(failed.length, 1, 'the analysis request was not aborted');
  assert.match(failed[0], /ABORTED/i);
  u.check();
  await u.context.close();
});

// A campaign of a few hundred duels takes minutes to analyse: a visit computes it once (before,
// again when the event stream opened), and the page says which fit the server is at, from the
// analysis-progress events about its expert (before, only "Computing…").
test('the analysis page says which fit the server is at', async () => {
  // An expert of its own: the admin's streams of the tests before may still hold its places
  // (four an expert), and a stream refused at first is a reason to load again once it opens.
  const made = await api(server, server.admin, 'POST', '/experts', { name: 'fit watcher', role: 'expert' });
  assert.equal(made.status, 201, JSON.stringify(made.body));
  const u = await openPage(browser, server, { token: made.body.token });
  const p = u.page;
  let asked = 0;
  p.on('request', (r) => /\/analysis(\?|$)/.test(r.url()) && (asked += 1));
  await p.goto(`${server.url}/#/analysis/${cid}`);
  await p.waitForSelector('#an-exp-table', { timeout: 15000 });
  await p.waitForFunction(() => document.querySelector('#stream-state').dataset.state === 'open' && document.querySelector('#an-status').textContent === '');
  await new Promise((r) => setTimeout(r, 800)); // a reload on the stream's opening came 400 ms after it
  assert.equal(asked, 1, 'a visit computes the analysis once'); // before, twice
  let release;
  const held = new Promise((r) => (release = r));
  await p.route(/\/analysis(\?|$)/, async (route) => {
    const res = await route.fetch(); // the server computes it all; the page waits
    await held;
    await route.fulfill({ response: res }).catch(() => {});
  });
  await p.click('#w-apply');
  await p.waitForFunction(() => /^ Computing the analysis: fitting the learned cost, 6 of 6 \(one on all votes, then one per held-out fold\) · \d+ s$/.test(document.querySelector('#an-status')?.textContent || ''));
  release();
  await p.waitForFunction(() => document.querySelector('#an-status').textContent === '');
  u.check();
  await u.context.close();
});

test('BO on the learned cost runs on request with progress shown', async () => {
  const u = await openPage(browser, server, { token: server.admin, viewport: PHONE, hasTouch: true, isMobile: true });
  const p = u.page;
  await p.goto(`${server.url}/#/analysis/${cid}`);
  await p.waitForSelector('#an-exp-table');
  await p.fill('#bo-budget', '6');
  await p.fill('#bo-seeds', '2');
  let release;
  const held = new Promise((r) => (release = r));
  // Hold the answer until the page has shown that the server is working.
  await p.route('**/analysis:bo', async (route) => {
    const res = await route.fetch();
    await held;
    await route.fulfill({ response: res });
  });
  await p.click('#bo-run');
  await p.waitForFunction(() => document.querySelector('#view').dataset.boState === 'running');
  assert.match(await p.textContent('#bo-status'), /BO running on the server/);
  assert.ok(await p.isDisabled('#bo-run'));
  // The run's steps, told by the server as events while the answer is held: its last seed.
  await p.waitForFunction(() => /: seed 2 of 2 · \d+ s$/.test(document.querySelector('#bo-status').textContent));
  release();
  await p.waitForFunction(() => document.querySelector('#view').dataset.boState === 'done', null, { timeout: 120000 });
  const s = Object.fromEntries((await chartData(p, '#an-bo')).map((x) => [x.name, x]));
  const line = Object.values(s).find((x) => /bo-ei/.test(x.name));
  assert.equal(line.data.length, 6);
  assert.ok(s['campaign pushes'].data.length >= 1);
  // Best so far never rises.
  for (let k = 1; k < line.data.length; k++) assert.ok(line.data[k][1] <= line.data[k - 1][1] + 1e-12);
  assert.match(await p.textContent('#bo-optimum-table'), /learned cost/);
  // Bad settings are refused in the page, nothing is sent.
  await p.fill('#bo-budget', '1');
  await p.click('#bo-run');
  assert.match(await p.textContent('#bo-status'), /Budget/);
  u.check();
  await u.context.close();
});
