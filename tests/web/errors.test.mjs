// Errors: a failed request shows the server's message with a retry; a vote whose answer was lost
// is sent again with the same vote_id and counted once; a dropped event stream reconnects.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { startServer, launch, openPage, simCampaign, nextDuel, activeVotes, api, voteNext } from './harness.mjs';

let server, browser;
before(async () => {
  server = await startServer();
  browser = await launch();
});
after(async () => {
  await browser?.close();
  await server?.stop();
});

test('a failed request shows the server message and a retry that works', async () => {
  const c = await simCampaign(server, server.admin, { name: 'errors' });
  const u = await openPage(browser, server, { token: server.admin });
  let failing = true; // every duels:next fails until the test lets them through
  await u.page.route('**/duels:next*', (route) => {
    if (!failing) return route.continue();
    return route.fulfill({ status: 503, contentType: 'application/json', body: JSON.stringify({ error: { code: 'internal', message: 'database busy (injected)' } }) });
  });
  await u.page.goto(`${server.url}/#/duel/${c.id}`);
  await u.page.waitForSelector('#banner:not([hidden])');
  assert.match(await u.page.textContent('#banner-text'), /database busy \(injected\)/);
  assert.match(await u.page.textContent('#duel-status'), /database busy/);
  failing = false;
  await u.page.click('#banner-retry');
  await nextDuel(u.page);
  assert.ok(await u.page.isHidden('#banner'));
  u.check();
  await u.context.close();
});

test('a vote whose answer was lost is retried with the same vote_id and counted once', async () => {
  const c = await simCampaign(server, server.admin, { name: 'lost answer' });
  const u = await openPage(browser, server, { token: server.admin });
  const sent = [];
  await u.page.route('**/vote', async (route) => {
    sent.push(JSON.parse(route.request().postData()));
    if (sent.length === 1) {
      await route.fetch(); // the server stores the vote ...
      return route.abort('connectionreset'); // ... and the answer never arrives
    }
    return route.continue();
  });
  await u.page.goto(`${server.url}/#/duel/${c.id}`);
  const id = await nextDuel(u.page);
  await u.page.click('#vote-b');
  await nextDuel(u.page, id);
  assert.ok(sent.length >= 2, 'the vote was sent again');
  assert.equal(sent[1].vote_id, sent[0].vote_id, 'with the same vote_id');
  const votes = await activeVotes(server, c.id);
  assert.equal(votes.length, 1, 'counted once');
  assert.equal(votes[0].vote_id, sent[0].vote_id);
  assert.equal(votes[0].outcome, 'b');
  u.check();
  await u.context.close();
});

test('a dropped event stream reconnects by itself', async () => {
  const c = await simCampaign(server, server.admin, { name: 'stream' });
  const u = await openPage(browser, server, { token: server.admin });
  let opened = 0;
  await u.page.route('**/events?*', (route) => (opened++ === 0 ? route.abort('connectionreset') : route.continue()));
  await u.page.goto(`${server.url}/#/duel/${c.id}`);
  await nextDuel(u.page);
  await u.page.waitForFunction(() => /live/.test(document.querySelector('#stream-state').textContent), null, { timeout: 20000 });
  assert.ok(opened >= 2, 'opened again after the drop');
  // the stream works: a vote made elsewhere (the API) updates the page's progress line
  const duel = Number(await u.page.getAttribute('#view', 'data-duel-id'));
  const v = await api(server, server.admin, 'POST', `/duels/${duel}/vote`, { outcome: 'a', vote_id: 'elsewhere-1' });
  assert.equal(v.status, 201);
  await u.page.waitForFunction(() => /^1 \//.test(document.querySelector('#duel-progress').textContent), null, { timeout: 10000 });
  u.check();
  await u.context.close();
});

// The model and analysis views follow the campaign live too: when their stream is down they say
// so, as the duel view does (before, they went on showing stale data with no sign).
test('the model and analysis views show when their event stream is down', async () => {
  const c = await simCampaign(server, server.admin, { name: 'stream views' });
  await voteNext(server, c.id, 'a', 'sv1');
  const u = await openPage(browser, server, { token: server.admin });
  let down = true;
  await u.page.route('**/events?*', (route) => (down ? route.abort('connectionrefused') : route.continue()));
  for (const view of ['model', 'analysis']) {
    down = true;
    await u.page.goto(`${server.url}/#/${view}/${c.id}`);
    await u.page.waitForFunction(() => document.querySelector('#stream-state')?.textContent === '○ reconnecting', null, { timeout: 10000 });
    assert.ok(await u.page.locator('#stream-state.down').isVisible(), `${view}: the badge is not shown as down`);
    down = false;
    await u.page.waitForFunction(() => document.querySelector('#stream-state').textContent === '● live', null, { timeout: 20000 });
  }
  u.check();
  await u.context.close();
});

// A UI probe typed #/duel/999: the page drew an empty duel that reconnected for good, kept 999 as
// the current campaign (so Model and Analysis showed it too), and offered a Retry that could never
// work. Now the id is forgotten and the page says so; a 4xx banner offers no retry.
test('a campaign the server does not know is said so and not remembered', async () => {
  await simCampaign(server, server.admin, { name: 'known' }); // one the Duel link can pick
  const u = await openPage(browser, server, { token: server.admin });
  const p = u.page;
  const streams = [];
  p.on('request', (r) => r.url().includes('/campaigns/999/events') && streams.push(r.url()));
  for (const view of ['duel', 'model', 'analysis']) {
    await p.goto(`${server.url}/#/${view}/999`);
    await p.waitForSelector('#no-campaign');
    assert.match(await p.textContent('#no-campaign'), /campaign 999 does not exist/);
    assert.equal(await p.evaluate(() => localStorage.getItem('prefpush.campaign')), null);
  }
  await new Promise((r) => setTimeout(r, 4000)); // the stream retried every few seconds
  assert.ok(streams.length <= 1, `the event stream was opened again and again: ${streams.length}`);
  // The Duel link of the header now picks a campaign that exists.
  await p.goto(`${server.url}/#/duel`);
  await nextDuel(p);
  const picked = Number(await p.evaluate(() => localStorage.getItem('prefpush.campaign')));
  assert.equal((await api(server, server.admin, 'GET', `/campaigns/${picked}`)).status, 200);
  // A 400 shown in the banner offers no retry (it would fail the same way).
  await p.evaluate(async () => {
    const { showError, ApiError } = await import('/js/api.js');
    showError(new ApiError(400, 'invalid_argument', 'budget: must be in [1, 100000]'), () => {});
  });
  assert.ok(await p.isVisible('#banner'));
  assert.ok(await p.isHidden('#banner-retry'));
  u.check();
  await u.context.close();
});

test('a token pasted with its header, or with a stray character, is read or named as such', async () => {
  const u = await openPage(browser, server, {});
  const p = u.page;
  await p.goto(`${server.url}/`);
  await p.fill('#token', 'Bearer ' + server.admin);
  await p.click('#signin');
  await p.waitForFunction(() => /admin/.test(document.querySelector('#who').textContent));
  await p.click('#signout');
  await p.waitForSelector('#token');
  await p.fill('#token', server.admin + '🙂');
  await p.click('#signin');
  await p.waitForFunction(() => /only letters, digits and punctuation/.test(document.querySelector('.signin').textContent));
  u.check();
  await u.context.close();
});
