// Duel view: vote through 5 duels by mouse and 5 by keyboard, undo one, skip, and the model view
// changes after votes. Each result is checked on the page and through the API.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { startServer, launch, openPage, simCampaign, nextDuel, activeVotes, api, hasRoute, eventStreamOpen, holdEventStream, voteNext, PHONE, TABLET } from './harness.mjs';

let server, browser;
before(async () => {
  server = await startServer();
  browser = await launch();
});
after(async () => {
  await browser?.close();
  await server?.stop();
});

test('vote through 5 duels by mouse, then undo the last one', async () => {
  const c = await simCampaign(server, server.admin, { name: 'mouse' });
  const u = await openPage(browser, server, { token: server.admin });
  await u.page.goto(`${server.url}/#/duel/${c.id}`);
  let id = null;
  const seen = [];
  for (let i = 0; i < 5; i++) {
    id = await nextDuel(u.page, id);
    seen.push(id);
    await u.page.click(['#vote-a', '#vote-b', '#vote-tie', '#vote-a', '#vote-b'][i]);
    await u.page.waitForSelector('#last-vote:not([hidden])');
  }
  assert.equal(new Set(seen).size, 5, 'five different duels');
  await u.page.waitForFunction(() => !document.querySelector('#undo').disabled);
  let votes = await activeVotes(server, c.id);
  assert.equal(votes.length, 5);
  assert.deepEqual(
    seen.map((d) => votes.find((v) => v.duel_id === d).outcome),
    ['a', 'b', 'tie', 'a', 'b'],
  );
  assert.match(await u.page.textContent('#last-vote'), /B better/);
  await u.page.click('#undo');
  await u.page.waitForFunction(() => /undone/.test(document.querySelector('#duel-status').textContent) || document.querySelector('#undo').disabled);
  votes = await activeVotes(server, c.id);
  assert.equal(votes.length, 4, 'the undo reached the server');
  const log = await api(server, server.admin, 'GET', `/campaigns/${c.id}/votes`);
  assert.ok(log.body.votes.some((v) => v.kind === 'undo' && v.target_vote_id !== undefined), 'undo record in the log');
  u.check();
  await u.context.close();
});

test('vote through 5 duels by keyboard (← → ↓); the model view changes after votes', async () => {
  const c = await simCampaign(server, server.admin, { name: 'keyboard', method: 'eubo', init_duels: 2, budget: 14 });
  const u = await openPage(browser, server, { token: server.admin });
  // model view before the votes
  await u.page.goto(`${server.url}/#/model/${c.id}`);
  await u.page.waitForSelector('#slices .chart.slice[data-hash]', { timeout: 30000 });
  const before = await u.page.$$eval('#slices .chart.slice', (els) => els.map((e) => e.dataset.hash).join('|'));
  assert.equal(await u.page.getAttribute('#view', 'data-votes'), '0');

  await u.page.goto(`${server.url}/#/duel/${c.id}`);
  let id = null;
  const keys = ['ArrowLeft', 'ArrowRight', 'ArrowDown', 'ArrowLeft', 'ArrowLeft'];
  const seen = [];
  for (const k of keys) {
    id = await nextDuel(u.page, id, 60000);
    seen.push(id);
    await u.page.keyboard.press(k);
  }
  await nextDuel(u.page, id, 60000);
  const votes = await activeVotes(server, c.id);
  assert.equal(votes.length, 5);
  assert.deepEqual(
    seen.map((d) => votes.find((v) => v.duel_id === d).outcome),
    ['a', 'b', 'tie', 'a', 'a'],
  );
  // the keys are shown on the buttons
  for (const [sel, k] of [
    ['#vote-a', '←'],
    ['#vote-b', '→'],
    ['#vote-tie', '↓'],
  ])
    assert.ok((await u.page.textContent(sel)).includes(k));

  await u.page.goto(`${server.url}/#/model/${c.id}`);
  await u.page.waitForFunction(() => document.querySelector('#view').dataset.votes === '5', null, { timeout: 30000 });
  await u.page.waitForSelector('#vote-table tbody tr');
  assert.equal(await u.page.$$eval('#vote-table tbody tr', (r) => r.length), 5);
  const afterHash = await u.page.$$eval('#slices .chart.slice', (els) => els.map((e) => e.dataset.hash).join('|'));
  assert.notEqual(afterHash, before, 'the posterior slices changed with the votes');
  const m = await api(server, server.admin, 'GET', `/campaigns/${c.id}/model?vary=tau_x&n=41`);
  assert.equal(m.status, 200);
  assert.equal(String(m.body.mean.reduce((a, v) => a + v, 0).toFixed(6)), afterHash.split('|')[0], 'page shows the API slice');
  u.check();
  await u.context.close();
});

test('undo and restore from the vote log', async () => {
  const c = await simCampaign(server, server.admin, { name: 'log' });
  const u = await openPage(browser, server, { token: server.admin });
  await u.page.goto(`${server.url}/#/duel/${c.id}`);
  let id = await nextDuel(u.page);
  await u.page.click('#vote-a');
  id = await nextDuel(u.page, id);
  await u.page.goto(`${server.url}/#/model/${c.id}`);
  await u.page.click('#vote-table [data-act="undo"]');
  await u.page.waitForSelector('#vote-table tr.undone [data-act="restore"]');
  assert.equal((await activeVotes(server, c.id)).length, 0);
  await u.page.waitForTimeout(450); // a button that just changed meaning ignores taps for 400 ms
  await u.page.click('#vote-table [data-act="restore"]');
  await u.page.waitForSelector('#vote-table [data-act="undo"]');
  assert.equal((await activeVotes(server, c.id)).length, 1);
  // A double tap on Undo undid the vote and restored it at once (a UI probe): the second tap
  // landed on the Restore button that took the Undo button's place. It is ignored now.
  await u.page.waitForTimeout(450);
  await u.page.click('#vote-table [data-act="undo"]');
  await u.page.waitForSelector('#vote-table tr.undone [data-act="restore"]');
  await u.page.click('#vote-table [data-act="restore"]');
  await u.page.waitForTimeout(600);
  assert.equal((await activeVotes(server, c.id)).length, 0, 'the second tap restored the vote');
  assert.ok(await u.page.isVisible('#vote-table tr.undone [data-act="restore"]'));
  u.check();
  await u.context.close();
});

test('skip sets a duel aside without a vote', async (t) => {
  if (!(await hasRoute(server, 'POST', '/duels/999999:skip'))) return t.skip('POST /duels/{id}:skip is not on this server yet');
  const c = await simCampaign(server, server.admin, { name: 'skip' });
  const u = await openPage(browser, server, { token: server.admin });
  await u.page.goto(`${server.url}/#/duel/${c.id}`);
  const id = await nextDuel(u.page);
  await u.page.keyboard.press('s');
  const id2 = await nextDuel(u.page, id, 60000);
  assert.notEqual(id2, id);
  assert.equal((await activeVotes(server, c.id)).length, 0, 'a skip is not a vote');
  u.check();
  await u.context.close();
});

test('the model view plays the push of the recommendation', async (t) => {
  if (!(await hasRoute(server, 'POST', '/campaigns/999999/recommended:simulate'))) return t.skip('POST /campaigns/{id}/recommended:simulate is not on this server yet');
  const c = await simCampaign(server, server.admin, { name: 'recommended' });
  const u = await openPage(browser, server, { token: server.admin });
  await u.page.goto(`${server.url}/#/duel/${c.id}`);
  let id = await nextDuel(u.page);
  await u.page.click('#vote-a');
  id = await nextDuel(u.page, id);
  await u.page.goto(`${server.url}/#/model/${c.id}`);
  await u.page.waitForSelector('#play-rec:not([disabled])');
  const count = async () => (await api(server, server.admin, 'GET', `/campaigns/${c.id}/experiments`)).body.experiments.length;
  const before = await count();
  await u.page.click('#play-rec');
  await u.page.waitForSelector('#rec-canvas');
  const shown = await u.page.textContent('#rec-play');
  const r = await api(server, server.admin, 'POST', `/campaigns/${c.id}/recommended:simulate`);
  assert.equal(r.status, 200);
  assert.ok(r.body.trajectory.length > 1);
  assert.match(shown, new RegExp(`${r.body.status}`), 'the page shows the status of the simulated push');
  assert.equal(await count(), before, 'the simulated push is not stored as an experiment');
  u.check();
  await u.context.close();
});

test('the model view catches up with a vote cast before its event stream opened', async () => {
  // Events sent while the stream is not open are not replayed, so the view refreshes when it opens.
  const c = await simCampaign(server, server.admin, { name: 'catch up' });
  const u = await openPage(browser, server, { token: server.admin });
  const openStream = await holdEventStream(u.page, c.id);
  await u.page.goto(`${server.url}/#/model/${c.id}`);
  await u.page.waitForFunction(() => document.getElementById('view').dataset.votes === '0');
  await voteNext(server, c.id, 'b', 'catch');
  await openStream();
  await u.page.waitForFunction(() => document.getElementById('view').dataset.votes === '1', null, { timeout: 5000 });
  assert.match(await u.page.textContent('#model-summary'), /1 votes/);
  u.check();
  await u.context.close();
});

// A visit refreshed the view at once and again when its stream opened: every request twice.
test('a visit to the model view refreshes it once', async () => {
  const c = await simCampaign(server, server.admin, { name: 'once' });
  await voteNext(server, c.id, 'a', 'once');
  // An expert of its own: streams of the tests before may still hold the admin's four places, and
  // a stream refused at first is a reason to refresh again once it opens.
  const made = await api(server, server.admin, 'POST', '/experts', { name: 'model watcher', role: 'expert' });
  assert.equal(made.status, 201, JSON.stringify(made.body));
  const u = await openPage(browser, server, { token: made.body.token });
  let asked = 0;
  u.page.on('request', (r) => /\/history$/.test(new URL(r.url()).pathname) && (asked += 1));
  await u.page.goto(`${server.url}/#/model/${c.id}`);
  await u.page.waitForFunction(() => document.getElementById('view').dataset.votes === '1');
  await u.page.waitForFunction(() => document.querySelector('#stream-state').dataset.state === 'open');
  await new Promise((r) => setTimeout(r, 800)); // a refresh on the stream's opening came 300 ms after it
  assert.equal(asked, 1, 'the history was asked for more than once');
  u.check();
  await u.context.close();
});

test('a press on Play while a vote refreshes the model view still plays the push', async () => {
  // A vote redraws the model view 300 ms after its event. When that redrew the Play button
  // between the press and the release, the click was lost. Press, vote through the API, wait for
  // the redraw, release.
  const c = await simCampaign(server, server.admin, { name: 'play during refresh' });
  const n = await api(server, server.admin, 'POST', `/campaigns/${c.id}/duels:next?wait=30&trajectories=false`);
  assert.equal(n.status, 200, JSON.stringify(n.body)); // a proposal, so there is a recommendation
  const u = await openPage(browser, server, { token: server.admin });
  const listening = eventStreamOpen(u.page, c.id);
  await u.page.goto(`${server.url}/#/model/${c.id}`);
  await listening; // the vote below reaches the page
  const play = u.page.locator('#play-rec:not([disabled])');
  await play.waitFor();
  await u.page.waitForFunction(() => document.getElementById('view').dataset.votes === '0');
  const box = await play.boundingBox();
  await u.page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
  await u.page.mouse.down();
  await voteNext(server, c.id, 'a', 'play');
  await u.page.waitForFunction(() => document.getElementById('view').dataset.votes === '1');
  await u.page.mouse.up();
  await u.page.waitForSelector('#rec-canvas', { timeout: 5000 });
  u.check();
  await u.context.close();
});

// A UI probe: a backend-none duel showed its vote buttons and "Watch both, then vote" while the
// lab's runner had not yet run either push (the server refuses such a vote). The page says what
// it waits for, and the duel opens once both pushes are reported.
test('a duel whose pushes the lab runs opens once both are reported', async () => {
  const cr = await api(server, server.admin, 'POST', '/campaigns', {
    name: 'lab runs', backend: 'none', method: 'random', init_duels: 1, budget: 2, seed: 3,
    space: [{ name: 'x', low: 0, high: 1 }, { name: 'y', low: 0, high: 1 }],
  });
  assert.equal(cr.status, 201);
  const u = await openPage(browser, server, { token: server.admin });
  const p = u.page;
  await p.goto(`${server.url}/#/duel/${cr.body.id}`);
  await p.waitForFunction(() => /run by the lab's runner/.test(document.querySelector('#duel-status')?.textContent || ''), null, { timeout: 20000 });
  await new Promise((r) => setTimeout(r, 1500)); // past the arming delay
  assert.ok(await p.isDisabled('#vote-a'));
  const duelId = Number(await p.getAttribute('#view', 'data-duel-id'));
  const d = (await api(server, server.admin, 'GET', `/duels/${duelId}?trajectories=false`)).body;
  for (const e of [d.a, d.b]) {
    assert.equal((await api(server, server.admin, 'POST', `/experiments/${e.id}:claim`)).status, 200);
    const rep = await api(server, server.admin, 'POST', `/experiments/${e.id}:report`, { cost: e.id });
    assert.equal(rep.status, 200, JSON.stringify(rep.body));
  }
  await p.waitForFunction(() => !document.querySelector('#vote-a').disabled, null, { timeout: 20000 });
  assert.match(await p.textContent('#duel-status'), /Watch both, then vote/);
  u.check();
  await u.context.close();
});

// On a phone the exploration history's colour scale sits below the axes (beside them it cut
// tau_theta's name), and turning to a wide window puts it back beside them.
test('the exploration history moves its colour scale with the width', async () => {
  const c = await simCampaign(server, server.admin, { name: 'parallel' });
  await voteNext(server, c.id, 'a', 'par-1');
  const u = await openPage(browser, server, { token: server.admin, viewport: PHONE });
  await u.page.goto(`${server.url}/#/model/${c.id}`);
  await u.page.waitForSelector('#parallel canvas');
  const orient = () =>
    u.page.evaluate(async () => {
      const ec = await import('/node_modules/echarts/dist/echarts.esm.min.js');
      const chart = ec.getInstanceByDom(document.querySelector('#parallel'));
      return chart && chart.getOption().visualMap[0].orient;
    });
  await u.page.waitForFunction(async () => {
    const ec = await import('/node_modules/echarts/dist/echarts.esm.min.js');
    const chart = ec.getInstanceByDom(document.querySelector('#parallel'));
    return chart && chart.getOption().series[0].data.length > 0;
  });
  assert.equal(await orient(), 'horizontal');
  await u.page.setViewportSize(TABLET);
  await u.page.waitForFunction(async () => {
    const ec = await import('/node_modules/echarts/dist/echarts.esm.min.js');
    return ec.getInstanceByDom(document.querySelector('#parallel')).getOption().visualMap[0].orient === 'vertical';
  });
  await u.page.waitForTimeout(1000); // and it stays there, refreshes or not
  assert.equal(await orient(), 'vertical');
  u.check();
  await u.context.close();
});
