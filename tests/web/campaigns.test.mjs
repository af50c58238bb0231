// Campaigns view: create a campaign in the form (a validation error first, shown at its field,
// the typed values kept), export, pause / resume / close.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { startServer, launch, openPage, api, hasRoute, simCampaign } from './harness.mjs';

let server, browser;
before(async () => {
  server = await startServer();
  browser = await launch();
});
after(async () => {
  await browser?.close();
  await server?.stop();
});

test('create a campaign in the form, after a validation error at its field', async () => {
  const u = await openPage(browser, server, { token: server.admin });
  await u.page.goto(`${server.url}/#/campaigns`);
  await u.page.waitForSelector('#create-form #f-space tr');
  await u.page.fill('#f-name', 'from the form');
  await u.page.selectOption('#f-method', 'random');
  await u.page.fill('#f-init', '5');
  await u.page.fill('#f-budget', '3'); // budget below the initial duels: the server refuses
  await u.page.fill('#f-seed', '11');
  await u.page.click('#create');
  const err = u.page.locator('[data-field="budget"] .field-error');
  await err.waitFor();
  assert.match(await err.textContent(), /budget: must be at least init_duels/);
  assert.equal(await u.page.inputValue('#f-name'), 'from the form', 'typed values are kept');
  assert.equal((await api(server, server.admin, 'GET', '/campaigns')).body.campaigns.length, 0, 'nothing stored');

  // a bound outside the simulator's box: the message lands at the parameter row
  await u.page.fill('#f-budget', '8');
  await u.page.fill('#f-space tr:nth-child(2) .p-high', '99');
  await u.page.click('#create');
  await u.page.waitForSelector('[data-field="space[1]"].invalid');
  // said as a person reads it: the parameter's name, not the JSON path ("body.space[1] (tau_y)")
  const rowError = await u.page.textContent('[data-field="space"] .field-error');
  assert.match(rowError, /^tau_y: /);
  assert.doesNotMatch(await u.page.textContent('#form-error'), /body\./);

  await u.page.fill('#f-space tr:nth-child(2) .p-high', '4');
  await u.page.click('#create');
  await u.page.waitForSelector('#open-new');
  const list = (await api(server, server.admin, 'GET', '/campaigns')).body.campaigns;
  assert.equal(list.length, 1);
  const c = list[0];
  assert.equal(c.name, 'from the form');
  assert.equal(c.method, 'random');
  assert.equal(c.budget, 8);
  assert.equal(c.init_duels, 5);
  assert.equal(c.seed, 11);
  assert.equal(c.space[1].high, 4);
  assert.ok(await u.page.isVisible(`#campaigns-table tr[data-campaign-id="${c.id}"]`));
  assert.match(await u.page.textContent(`#campaigns-table tr[data-campaign-id="${c.id}"]`), /0 \/ 8 votes/);

  // export as CSV and JSON: files from the server
  const [csv] = await Promise.all([u.page.waitForEvent('download'), u.page.click(`tr[data-campaign-id="${c.id}"] button:text("CSV")`)]);
  assert.equal(csv.suggestedFilename(), `campaign-${c.id}.csv`);
  const [js] = await Promise.all([u.page.waitForEvent('download'), u.page.click(`tr[data-campaign-id="${c.id}"] button:text("JSON")`)]);
  const exported = JSON.parse(readFileSync(await js.path(), 'utf8'));
  assert.equal(exported.campaign.id, c.id);
  u.check();
  await u.context.close();
});

test('pause, resume and close a campaign', async (t) => {
  if (!(await hasRoute(server, 'POST', '/campaigns/999999:pause'))) return t.skip('POST /campaigns/{id}:pause is not on this server yet');
  const c = await simCampaign(server, server.admin, { name: 'lifecycle' });
  const u = await openPage(browser, server, { token: server.admin });
  await u.page.goto(`${server.url}/#/campaigns`);
  const row = `#campaigns-table tr[data-campaign-id="${c.id}"]`;
  await u.page.click(`${row} [data-act="pause"]`);
  await u.page.waitForSelector(`${row} .st-paused`);
  assert.equal((await api(server, server.admin, 'GET', `/campaigns/${c.id}`)).body.status, 'paused');
  await u.page.goto(`${server.url}/#/duel/${c.id}`);
  await u.page.waitForFunction(() => /paused/.test((document.querySelector('#duel-status')?.textContent || '')));
  assert.ok(await u.page.isDisabled('#vote-a'));
  await u.page.goto(`${server.url}/#/campaigns`);
  await u.page.click(`${row} [data-act="resume"]`);
  await u.page.waitForSelector(`${row} .st-active`);
  assert.equal((await api(server, server.admin, 'GET', `/campaigns/${c.id}`)).body.status, 'active');
  u.page.once('dialog', (d) => d.accept());
  await u.page.click(`${row} [data-act="close"]`);
  await u.page.waitForSelector(`${row} .st-closed`);
  assert.equal((await api(server, server.admin, 'GET', `/campaigns/${c.id}`)).body.status, 'closed');
  u.check();
  await u.context.close();
});
