// A hurried user and a flaky network (the holes a review found, each test failed before its fix):
// quick view switches, a held key, a double tap, lost vote answers, undo during a vote, a hung
// request, two tabs, a failed first load, typos in number fields, markup in a parameter name, and
// double taps on the experts page. Every vote count is checked through the API.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { startServer, launch, openPage, simCampaign, nextDuel, activeVotes, api, expert, eventStreamOpen } from './harness.mjs';

let server, browser;
before(async () => {
  server = await startServer();
  browser = await launch();
});
after(async () => {
  await browser?.close();
  await server?.stop();
});

const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
// The first truthy value of f(), polled for up to 10 s (null if none).
async function until(f, ms = 10000) {
  for (const end = Date.now() + ms; Date.now() < end; await sleep(100)) {
    const v = await f();
    if (v) return v;
  }
  return null;
}

test('a duel view left before it loaded takes no keys on the next view', async () => {
  const c = await simCampaign(server, server.admin, { name: 'quick switch' });
  const u = await openPage(browser, server, { token: server.admin });
  const p = u.page;
  await p.goto(`${server.url}/#/model/${c.id}`);
  await p.waitForSelector('#slices .chart.slice[data-hash]', { timeout: 60000 });
  // The duel view's first request is held until the user is already back on the model view.
  let release;
  const held = new Promise((r) => (release = r));
  let first = true;
  await p.route(`**/api/v1/campaigns/${c.id}`, async (route) => {
    if (first && route.request().method() === 'GET') {
      first = false;
      await held;
    }
    await route.continue();
  });
  await p.click('#nav a[data-view="duel"]');
  await p.waitForTimeout(100);
  await p.goBack();
  await p.waitForSelector('#slices .chart.slice[data-hash]', { timeout: 60000 });
  release();
  await p.waitForTimeout(2500); // the left view's duel would be fetched and armed by now
  await p.keyboard.press('ArrowDown');
  await p.keyboard.press('ArrowLeft');
  await p.waitForTimeout(800);
  assert.equal((await activeVotes(server, c.id)).length, 0, 'a key on the model view voted');
  assert.equal(await p.evaluate(() => document.querySelector('#view').dataset.view), 'model');
  u.check();
  await u.context.close();
});

test('a held arrow key votes once', async () => {
  const c = await simCampaign(server, server.admin, { name: 'held key', budget: 20 });
  const u = await openPage(browser, server, { token: server.admin });
  await u.page.goto(`${server.url}/#/duel/${c.id}`);
  await nextDuel(u.page);
  await u.page.keyboard.down('ArrowLeft');
  for (let i = 0; i < 40; i++) {
    await sleep(33);
    await u.page.keyboard.down('ArrowLeft'); // auto-repeat: repeat = true
  }
  await u.page.keyboard.up('ArrowLeft');
  await sleep(800);
  assert.equal((await activeVotes(server, c.id)).length, 1);
  u.check();
  await u.context.close();
});

test('a double tap votes on the duel shown, not also on the next one', async () => {
  const c = await simCampaign(server, server.admin, { name: 'double tap', budget: 20 });
  const u = await openPage(browser, server, { token: server.admin, hasTouch: true, isMobile: true });
  await u.page.goto(`${server.url}/#/duel/${c.id}`);
  const first = await nextDuel(u.page);
  await u.page.tap('#vote-b');
  await sleep(150);
  await u.page.tap('#vote-b', { force: true });
  await nextDuel(u.page, first);
  await sleep(800);
  const votes = await activeVotes(server, c.id);
  assert.equal(votes.length, 1, JSON.stringify(votes));
  assert.equal(votes[0].duel_id, first);
  u.check();
  await u.context.close();
});

test('a vote whose answers were lost is resolved, counted once, and undo takes it back', async () => {
  const c = await simCampaign(server, server.admin, { name: 'lost answers', budget: 20 });
  const u = await openPage(browser, server, { token: server.admin });
  const p = u.page;
  // No event stream: its vote-recorded event would resolve the lost answer first (the page's
  // other way out); here the 409 of the next tap must.
  await p.route('**/events*', (route) => route.abort());
  await p.goto(`${server.url}/#/duel/${c.id}`);
  const d1 = await nextDuel(p);
  await p.click('#vote-a');
  const d2 = await nextDuel(p, d1);
  // The server stores the vote, every answer is lost on the way back.
  await p.route('**/duels/*/vote', async (route) => {
    await route.fetch();
    await route.abort('connectionreset');
  });
  await p.click('#vote-b');
  await p.waitForFunction(() => /not confirmed/.test(document.querySelector('#duel-status').textContent), null, { timeout: 30000 });
  await p.unroute('**/duels/*/vote');
  // The user now taps the other button: the server already has their B.
  await p.waitForFunction(() => !document.querySelector('#vote-a').disabled);
  await p.click('#vote-a');
  await nextDuel(p, d2);
  let votes = await activeVotes(server, c.id);
  assert.equal(votes.length, 2);
  assert.equal(votes.find((v) => v.duel_id === d2).outcome, 'b');
  assert.match(await p.textContent('#last-vote'), /B better/);
  await p.waitForFunction(() => !document.querySelector('#undo').disabled);
  await p.click('#undo');
  // The page's "undone" line is soon replaced by the duel coming back: the API is the witness.
  votes = await until(async () => {
    const v = await activeVotes(server, c.id);
    return v.length === 1 ? v : null;
  });
  assert.deepEqual(
    votes.map((v) => v.duel_id),
    [d1],
    'undo took back the vote on the second duel',
  );
  u.check();
  await u.context.close();
});

test('a vote whose answers were lost is resolved by its vote-recorded event', async () => {
  const c = await simCampaign(server, server.admin, { name: 'lost, event', budget: 20 });
  // An expert of their own, whose event stream is sure to open (see the two-tab test).
  const ex = await expert(server, 'lost-event');
  const u = await openPage(browser, server, { token: ex.token });
  const p = u.page;
  await p.goto(`${server.url}/#/duel/${c.id}`);
  const d1 = await nextDuel(p);
  await p.route('**/duels/*/vote', async (route) => {
    await route.fetch();
    await route.abort('connectionreset');
  });
  await p.click('#vote-b');
  const d2 = await nextDuel(p, d1, 30000); // moved on without a second tap
  await p.unroute('**/duels/*/vote');
  assert.match(await p.textContent('#last-vote'), /B better/);
  const votes = await activeVotes(server, c.id);
  assert.deepEqual(votes.map((v) => [v.duel_id, v.outcome]), [[d1, 'b']]);
  assert.notEqual(d2, d1);
  await p.waitForFunction(() => !document.querySelector('#undo').disabled);
  await p.click('#undo');
  assert.ok(await until(async () => (await activeVotes(server, c.id)).length === 0), 'the vote was not undone');
  u.check();
  await u.context.close();
});

test('undo pressed while a vote is sent does not take back the vote before it', async () => {
  const c = await simCampaign(server, server.admin, { name: 'undo in flight', budget: 20 });
  const u = await openPage(browser, server, { token: server.admin });
  const p = u.page;
  await p.goto(`${server.url}/#/duel/${c.id}`);
  const d1 = await nextDuel(p);
  await p.keyboard.press('ArrowLeft');
  const d2 = await nextDuel(p, d1);
  await p.route('**/duels/*/vote', async (route) => {
    const res = await route.fetch();
    await sleep(1500);
    await route.fulfill({ response: res });
  });
  await p.keyboard.press('ArrowRight');
  await sleep(200);
  await p.keyboard.press('u');
  await nextDuel(p, d2);
  await sleep(500);
  const votes = await activeVotes(server, c.id);
  assert.deepEqual(votes.map((v) => v.duel_id).sort(), [d1, d2].sort());
  u.check();
  await u.context.close();
});

test('a duels:next request that never answers is given up and retried', async () => {
  const c = await simCampaign(server, server.admin, { name: 'hung request', budget: 20 });
  const u = await openPage(browser, server, { token: server.admin });
  const p = u.page;
  await u.context.addInitScript(() => (window.prefpushNextTimeoutMs = 3000)); // 20 s in use
  await p.goto(`${server.url}/#/duel/${c.id}`);
  const d1 = await nextDuel(p);
  let swallowed = false;
  await p.route('**/duels:next*', async (route) => {
    if (!swallowed) {
      swallowed = true;
      return; // never answered
    }
    await route.continue();
  });
  await p.click('#vote-a');
  await p.waitForSelector('#banner:not([hidden])', { timeout: 30000 });
  await p.click('#banner-retry');
  await nextDuel(p, d1);
  u.check();
  await u.context.close();
});

test('a vote refused because the campaign was paused meanwhile leaves the buttons off', async () => {
  const c = await simCampaign(server, server.admin, { name: 'paused in flight', budget: 20 });
  const u = await openPage(browser, server, { token: server.admin });
  const p = u.page;
  await p.route('**/events*', (route) => route.abort()); // the 409 alone must tell, not the event
  await p.goto(`${server.url}/#/duel/${c.id}`);
  await nextDuel(p);
  let release;
  const held = new Promise((r) => (release = r));
  await p.route('**/duels/*/vote', async (route) => {
    await held;
    await route.continue();
  });
  await p.click('#vote-a');
  const paused = await api(server, server.admin, 'POST', `/campaigns/${c.id}:pause`);
  assert.equal(paused.status, 200, JSON.stringify(paused.body));
  release();
  await p.waitForFunction(() => /This campaign is paused/.test(document.querySelector('#duel-status').textContent), null, { timeout: 15000 });
  assert.ok(await p.isDisabled('#vote-a'));
  assert.equal((await activeVotes(server, c.id)).length, 0);
  u.check();
  await u.context.close();
});

test('a second tab of the same expert moves on when the first votes', async () => {
  const c = await simCampaign(server, server.admin, { name: 'two tabs', budget: 20 });
  // An expert of their own: the admin's earlier pages may still hold its 4 event streams.
  const ex = await expert(server, 'two-tabs');
  const u = await openPage(browser, server, { token: ex.token });
  const tab1 = u.page;
  const tab2 = await u.context.newPage();
  await tab1.goto(`${server.url}/#/duel/${c.id}`);
  const d = await nextDuel(tab1);
  const open = eventStreamOpen(tab2, c.id);
  await tab2.goto(`${server.url}/#/duel/${c.id}`);
  assert.equal(await nextDuel(tab2), d, 'both tabs show the duel handed to the expert');
  await open;
  await tab1.click('#vote-a');
  const t2 = await nextDuel(tab2, d, 15000);
  assert.notEqual(t2, d);
  assert.equal((await activeVotes(server, c.id)).length, 1);
  u.check();
  await u.context.close();
});

test('a failed first load keeps the error and draws the duel only with its scene', async () => {
  const c = await simCampaign(server, server.admin, { name: 'failed load' });
  const u = await openPage(browser, server, { token: server.admin });
  const p = u.page;
  let failed = false;
  await p.route(`**/api/v1/campaigns/${c.id}`, async (route) => {
    if (!failed) {
      failed = true;
      return route.fulfill({ status: 500, contentType: 'application/json', body: JSON.stringify({ error: { code: 'internal', message: 'database is locked (injected)' } }) });
    }
    await route.continue();
  });
  await p.goto(`${server.url}/#/duel/${c.id}`);
  await p.waitForSelector('#banner:not([hidden])');
  await sleep(1500);
  assert.equal(await p.evaluate(() => document.querySelector('#view').dataset.duelId), undefined, 'a duel was drawn without the campaign');
  assert.ok(await p.isVisible('#banner'), 'the error vanished by itself');
  await nextDuel(p, null, 30000); // the retry loads it
  assert.ok(await p.isHidden('#banner'));
  assert.match(await p.textContent('.duel-title'), /failed load · duel/);
  u.check();
  await u.context.close();
});

test('a typo in a number field is an error, not the default', async () => {
  const u = await openPage(browser, server, { token: server.admin });
  const p = u.page;
  await p.goto(`${server.url}/#/campaigns`);
  await p.waitForSelector('#create-form');
  const before = (await api(server, server.admin, 'GET', '/campaigns')).body.campaigns.length;
  await p.fill('#f-name', 'typo');
  await p.fill('#f-budget', '');
  await p.focus('#f-budget');
  await p.keyboard.type('1e');
  await p.click('#create');
  await p.waitForFunction(() => /not a number/.test(document.querySelector('#form-error').textContent));
  assert.equal((await api(server, server.admin, 'GET', '/campaigns')).body.campaigns.length, before);
  u.check();
  await u.context.close();
});

// A UI probe: clearing "Initial duels" (showing 3) created a campaign with the server's default
// 0; and after a parameter row was removed, the server's error marked the row below the bad one.
test('a cleared field is required, and an error marks the row it names after a row was removed', async () => {
  const u = await openPage(browser, server, { token: server.admin });
  const p = u.page;
  await p.goto(`${server.url}/#/campaigns`);
  await p.waitForSelector('#create-form');
  const before = (await api(server, server.admin, 'GET', '/campaigns')).body.campaigns.length;
  await p.fill('#f-name', 'cleared');
  await p.fill('#f-init', '');
  await p.click('#create');
  await p.waitForFunction(() => /Initial duels is required/.test(document.querySelector('#form-error').textContent));
  assert.ok(await p.evaluate(() => document.querySelector('[data-field="init_duels"]').classList.contains('invalid')));
  assert.equal((await api(server, server.admin, 'GET', '/campaigns')).body.campaigns.length, before);
  await p.fill('#f-init', '3');
  await p.waitForSelector('#f-space tr:nth-child(3)');
  await p.click('#f-space tr:nth-child(1) button[aria-label="remove parameter"]');
  // Now the second row (tau_theta) gets bounds the wrong way round.
  const row = p.locator('#f-space tr:nth-child(2)');
  const named = await row.locator('.p-name').inputValue();
  await row.locator('.p-low').fill('5');
  await row.locator('.p-high').fill('1');
  await p.click('#create');
  await p.waitForFunction(() => /must be below high/.test(document.querySelector('#form-error').textContent));
  const marked = await p.$$eval('#f-space tr.invalid .p-name', (els) => els.map((e) => e.value));
  assert.deepEqual(marked, [named]);
  assert.equal((await api(server, server.admin, 'GET', '/campaigns')).body.campaigns.length, before);
  u.check();
  await u.context.close();
});

// A UI probe: beside an expert with a long name, every row's "admin", "expert" and "human"
// broke mid-word (each cell could wrap anywhere).
test('a long expert name leaves the short cells whole', async () => {
  assert.equal((await api(server, server.admin, 'POST', '/experts', { name: 'Zoë ' + 'long'.repeat(20), role: 'expert' })).status, 201);
  const u = await openPage(browser, server, { token: server.admin });
  const p = u.page;
  await p.goto(`${server.url}/#/experts`);
  await p.waitForSelector('#experts-table');
  const lines = await p.$$eval('#experts-table tbody td:nth-child(2), #experts-table tbody td:nth-child(3)', (tds) =>
    tds.map((td) => {
      const r = document.createRange();
      r.selectNodeContents(td);
      return [td.textContent, new Set([...r.getClientRects()].map((q) => Math.round(q.top))).size];
    }),
  );
  assert.ok(lines.length >= 4);
  for (const [text, n] of lines) assert.equal(n, 1, `"${text}" is on ${n} lines`);
  u.check();
  await u.context.close();
});

test('markup in a parameter name is shown as text in the chart tooltip', async () => {
  const evil = '<b id="evil">P1</b><img src="/api/v1/health?from=tooltip">';
  const r = await api(server, server.admin, 'POST', '/campaigns', {
    name: 'markup', backend: 'none', method: 'random', init_duels: 1, budget: 4, seed: 1,
    space: [{ name: evil, low: 0, high: 1 }, { name: 'y', low: 0, high: 1 }],
  });
  assert.equal(r.status, 201, JSON.stringify(r.body));
  const u = await openPage(browser, server, { token: server.admin });
  const p = u.page;
  const fetched = [];
  p.on('request', (req) => req.url().includes('from=tooltip') && fetched.push(req.url()));
  await p.goto(`${server.url}/#/model/${r.body.id}`);
  const heat = p.locator('#heatmap');
  await heat.waitFor({ timeout: 60000 });
  // Hover cells until the tooltip shows (the heatmap is drawn once the model has answered, and
  // the layout may still move until then).
  const tooltip = () => p.evaluate(() => [...document.querySelectorAll('#heatmap div')].map((d) => d.textContent).find((t) => /cost/.test(t)) || '');
  let tip = '';
  const points = [[0.3, 0.4], [0.5, 0.5], [0.6, 0.3], [0.4, 0.6]];
  for (let i = 0; i < 80 && !tip; i++) {
    await heat.scrollIntoViewIfNeeded();
    const box = await heat.boundingBox();
    const [fx, fy] = points[i % points.length];
    await p.mouse.move(box.x + box.width * fx, box.y + box.height * fy);
    await p.waitForTimeout(250);
    tip = await tooltip();
  }
  assert.match(tip, /<b id="evil">P1<\/b>/, 'no tooltip with the name as text');
  assert.equal(await p.locator('#evil').count(), 0, 'the name was rendered as markup');
  assert.deepEqual(fetched, []);
  u.check();
  await u.context.close();
});

test('signed out, no Sign out button; a double tap on New token makes one token', async () => {
  const anon = await openPage(browser, server);
  await anon.page.goto(`${server.url}/#/campaigns`);
  await anon.page.waitForSelector('#token');
  assert.ok(await anon.page.isHidden('#signout'));
  await anon.context.close();

  const ex = await expert(server, 'tapper');
  const before = (await api(server, server.admin, 'GET', `/experts/${ex.id}/tokens`)).body.tokens.length;
  const u = await openPage(browser, server, { token: server.admin });
  await u.page.goto(`${server.url}/#/experts`);
  const issue = u.page.locator('#experts-table tbody tr:has-text("tapper") button:text("New token")');
  await issue.waitFor();
  await issue.dblclick();
  await u.page.waitForSelector('#token-value');
  await sleep(500);
  const after = (await api(server, server.admin, 'GET', `/experts/${ex.id}/tokens`)).body.tokens.length;
  assert.equal(after - before, 1);
  u.check();
  await u.context.close();
});
