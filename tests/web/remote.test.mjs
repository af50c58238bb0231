// Experts: the admin creates a remote expert and opens a campaign to remote voting in the UI; the
// expert signs in by pasting the token and votes on recorded duels; agreement; a revoked token is
// refused.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { startServer, launch, openPage, simCampaign, nextDuel, api, hasRoute } from './harness.mjs';

let server, browser, campaign;
const state = {};
before(async () => {
  server = await startServer();
  browser = await launch();
  campaign = await simCampaign(server, server.admin, { name: 'remote', budget: 10 });
  // the admin votes on 3 duels through the API: recorded pushes for the remote expert
  for (const outcome of ['a', 'b', 'a']) {
    const n = await api(server, server.admin, 'POST', `/campaigns/${campaign.id}/duels:next?wait=30&trajectories=false`);
    assert.equal(n.status, 200, JSON.stringify(n.body));
    const v = await api(server, server.admin, 'POST', `/duels/${n.body.duel.id}/vote`, { outcome, vote_id: 'admin-' + n.body.duel.id });
    assert.equal(v.status, 201);
  }
});
after(async () => {
  await browser?.close();
  await server?.stop();
});

test('admin creates a remote expert and opens the campaign to remote voting', async () => {
  const u = await openPage(browser, server, { token: server.admin });
  await u.page.goto(`${server.url}/#/experts`);
  await u.page.fill('#e-name', 'rita');
  await u.page.selectOption('#e-role', 'remote');
  await u.page.click('#e-create');
  state.token = (await u.page.textContent('#token-value')).trim();
  assert.ok(state.token.length > 10);
  const experts = (await api(server, server.admin, 'GET', '/experts')).body.experts;
  const rita = experts.find((e) => e.name === 'rita');
  assert.equal(rita.role, 'remote');
  state.id = rita.id;
  await u.page.waitForSelector(`#experts-table tr[data-expert-id="${rita.id}"]`);
  await u.page.selectOption('#c-select', String(campaign.id));
  await u.page.check('#remote-open');
  await u.page.click('#remote-save');
  await u.page.waitForFunction(() => /is open to remote voting/.test(document.querySelector('#remote-msg').textContent));
  assert.equal((await api(server, server.admin, 'GET', `/campaigns/${campaign.id}`)).body.remote.open, true);
  u.check();
  await u.context.close();
});

test('the remote expert signs in by pasting the token and votes on recorded duels', async () => {
  assert.ok(state.token, 'needs the previous test');
  const u = await openPage(browser, server); // not signed in
  await u.page.goto(`${server.url}/`);
  await u.page.fill('#token', 'not-a-token');
  await u.page.click('#signin');
  await u.page.waitForFunction(() => /not valid/.test((document.querySelector('#signin-error')?.textContent || '')));
  await u.page.fill('#token', state.token);
  await u.page.click('#signin');
  await u.page.waitForFunction(() => /rita · remote/.test(document.querySelector('#who').textContent));
  await u.page.waitForSelector(`#campaigns-table tr[data-campaign-id="${campaign.id}"]`);
  // The model and the analysis are the lab's (the server refuses them to her): no links to them,
  // and a typed address says why instead of an error.
  assert.equal(await u.page.locator('#nav a[data-view="model"]').isHidden(), true);
  assert.equal(await u.page.locator('#nav a[data-view="analysis"]').isHidden(), true);
  assert.equal(await u.page.locator(`#campaigns-table tr[data-campaign-id="${campaign.id}"] a:text("Model")`).count(), 0);
  for (const view of ['model', 'analysis']) {
    await u.page.goto(`${server.url}/#/${view}/${campaign.id}`);
    await u.page.waitForSelector('#lab-only');
    assert.match(await u.page.textContent('#lab-only'), /for the lab’s experts/);
    assert.equal(await u.page.locator('#banner').isHidden(), true);
  }
  await u.page.goto(`${server.url}/#/campaigns`);
  await u.page.click(`#campaigns-table tr[data-campaign-id="${campaign.id}"] a:text("Vote")`);
  const recorded = (await api(server, server.admin, 'GET', `/campaigns/${campaign.id}/duels`)).body.duels.map((d) => d.id);
  let id = null;
  const seen = [];
  for (const outcome of ['a', 'b', 'b']) {
    id = await nextDuel(u.page, id);
    seen.push(id);
    assert.match(await u.page.textContent('#duel-status'), /recorded pushes|Which push/);
    await u.page.click(outcome === 'a' ? '#vote-a' : '#vote-b');
  }
  await u.page.waitForFunction(() => !document.querySelector('#undo').disabled);
  const votes = (await api(server, server.admin, 'GET', `/campaigns/${campaign.id}/votes`)).body.votes.filter((v) => v.kind === 'vote' && v.expert_id === state.id);
  assert.equal(votes.length, 3);
  assert.deepEqual(votes.map((v) => v.duel_id), seen);
  for (const d of seen.slice(0, 3)) assert.ok(recorded.includes(d), 'a recorded duel of the campaign');
  // the same pending duel stays with the expert: a reload shows the same one
  const pending = await nextDuel(u.page, id);
  await u.page.reload();
  assert.equal(await nextDuel(u.page, null), pending);
  u.check();
  state.page = u;
});

test('agreement between experts, as a number and a table', async (t) => {
  if (!(await hasRoute(server, 'GET', `/campaigns/${campaign.id}/agreement`))) return t.skip('GET /campaigns/{id}/agreement is not on this server yet');
  const a = (await api(server, server.admin, 'GET', `/campaigns/${campaign.id}/agreement`)).body;
  const u = await openPage(browser, server, { token: server.admin });
  await u.page.goto(`${server.url}/#/experts`);
  await u.page.selectOption('#c-select', String(campaign.id));
  await u.page.waitForSelector('#agree-table');
  assert.equal(a.overall.duels, 3);
  assert.equal(a.overall.agree, 2); // admin a b a, rita a b b on the same three duels
  assert.match(await u.page.textContent('#agree-overall'), /66\.7 % agree over 3/);
  assert.match(await u.page.textContent(`#experts-table tr[data-expert-id="${state.id}"]`), /3/);
  u.check();
  await u.context.close();
});

test('a press on Tokens while the vote counts arrive still opens the tokens', async () => {
  // The experts table is drawn, then its vote counts arrive. When that redrew the whole table
  // between the press and the release of a tap, the click was lost (seen once in CI, as a timeout
  // of the next test). Hold the counts back, press, let them arrive, then release.
  const u = await openPage(browser, server, { token: server.admin });
  let release;
  const held = new Promise((r) => (release = r));
  await u.page.route('**/campaigns/*/votes', async (route) => {
    await held;
    await route.continue();
  });
  await u.page.goto(`${server.url}/#/experts`);
  const row = `#experts-table tr[data-expert-id="${state.id}"]`;
  const button = u.page.locator(`${row} button:text("Tokens")`);
  await button.waitFor();
  assert.equal((await u.page.textContent(`${row} td:nth-child(4)`)).trim(), '0'); // counts not in yet
  const box = await button.boundingBox();
  await u.page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
  await u.page.mouse.down();
  release();
  await u.page.waitForFunction((sel) => document.querySelector(sel)?.textContent.trim() === '3', `${row} td:nth-child(4)`);
  await u.page.mouse.up();
  await u.page.waitForSelector('#tokens-table', { timeout: 5000 });
  assert.match(await u.page.textContent('#token-box h2'), /Tokens of rita/);
  // At tablet width the row is one line: the count beside the buttons, not above them.
  const count = await u.page.locator(`${row} td:nth-child(4)`).boundingBox();
  const actions = await u.page.locator(`${row} td:nth-child(5)`).boundingBox();
  assert.ok(Math.abs(count.y - actions.y) < 1 && count.x + count.width <= actions.x + 1, JSON.stringify({ count, actions }));
  u.check();
  await u.context.close();
});

test('a revoked token is refused', async (t) => {
  if (!(await hasRoute(server, 'POST', '/tokens/999999:revoke'))) return t.skip('POST /tokens/{id}:revoke is not on this server yet');
  const admin = await openPage(browser, server, { token: server.admin });
  await admin.page.goto(`${server.url}/#/experts`);
  await admin.page.click(`#experts-table tr[data-expert-id="${state.id}"] button:text("Tokens")`);
  await admin.page.waitForSelector('#tokens-table .revoke');
  admin.page.once('dialog', (d) => d.accept());
  await admin.page.click('#tokens-table .revoke');
  await admin.page.waitForSelector('#tokens-table .st-closed');
  const r = await api(server, state.token, 'GET', '/me');
  assert.equal(r.status, 401, 'the API refuses the revoked token');
  const u = state.page;
  await u.page.click('#vote-a');
  await u.page.waitForSelector('#signin-error');
  assert.match(await u.page.textContent('#signin-error'), /Signed out/);
  u.check();
  await u.context.close();
  admin.check();
  await admin.context.close();
});
