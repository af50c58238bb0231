// Errors: a failed request shows the server's message with a retry; a vote whose answer was lost
// is sent again with the same vote_id and counted once; a dropped event stream reconnects.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { startServer, launch, openPage, simCampaign, nextDuel, activeVotes, api } from './harness.mjs';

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
