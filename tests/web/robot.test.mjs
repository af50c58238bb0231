// Duel page of a robot campaign against `prefpush serve --fake-rig`: the live-state panel
// (phase, live pose polled at 4 Hz), the "Block reset — confirm" button starting the push, the
// Abort button stopping it, and the stop stored as a failed experiment with no duel to vote on.
// Screenshots of each state go to build/web-screenshots/robot-*.png.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { mkdirSync } from 'node:fs';
import path from 'node:path';
import { startServer, launch, openPage, api, ROOT, PHONE } from './harness.mjs';

const SHOTS = path.join(ROOT, 'build/web-screenshots');
let server, browser;
before(async () => {
  mkdirSync(SHOTS, { recursive: true });
  server = await startServer(['--fake-rig']);
  browser = await launch();
});
after(async () => {
  await browser?.close();
  await server?.stop();
});

const phaseIs = (page, text) =>
  page.waitForFunction((t) => (document.querySelector('#robot-phase') || {}).textContent === t, text, { timeout: 20000 });

test('robot duel page: confirm the reset, watch the live pose, abort', async () => {
  const created = await api(server, server.admin, 'POST', '/campaigns', { name: 'robot web', backend: 'robot', method: 'random', init_duels: 1, budget: 1, seed: 3 });
  assert.equal(created.status, 201, JSON.stringify(created.body));
  const cid = created.body.id;
  const u = await openPage(browser, server, { token: server.admin });
  await u.page.goto(`${server.url}/#/duel/${cid}`);
  await u.page.waitForSelector('#robot-panel');
  await phaseIs(u.page, 'waiting for the block reset');
  assert.deepEqual(u.errors, []);
  assert.equal(await u.page.isDisabled('#robot-reset'), false);
  assert.match(await u.page.textContent('#robot-note'), /Put the block back/);
  await u.page.screenshot({ path: path.join(SHOTS, 'robot-waiting-1280x800.png'), fullPage: true });

  await u.page.click('#robot-reset');
  await phaseIs(u.page, 'running a push');
  assert.equal(await u.page.isDisabled('#robot-abort'), false);
  // The live pose moves while the push runs (polled at 4 Hz).
  const first = await u.page.textContent('#robot-xy');
  await u.page.waitForFunction((t) => document.querySelector('#robot-xy').textContent !== t, first, { timeout: 10000 });
  assert.match(await u.page.textContent('#robot-tracked'), /tracked/);
  await u.page.screenshot({ path: path.join(SHOTS, 'robot-running-1280x800.png'), fullPage: true });

  await u.page.click('#robot-abort');
  await u.page.waitForSelector('#robot-stop:not([hidden])', { timeout: 20000 });
  assert.match(await u.page.textContent('#robot-stop'), /operator abort/);
  // The duel runs again: the panel asks for the next reset; nothing to vote on meanwhile.
  await phaseIs(u.page, 'waiting for the block reset');
  assert.equal(await u.page.isDisabled('#vote-a'), true);
  await u.page.screenshot({ path: path.join(SHOTS, 'robot-stopped-1280x800.png'), fullPage: true });

  const exps = await api(server, server.admin, 'GET', `/campaigns/${cid}/experiments`);
  assert.equal(exps.body.experiments.length, 1);
  assert.equal(exps.body.experiments[0].status, 'safety_stop');
  assert.match(exps.body.experiments[0].error, /operator abort/);
  const duels = await api(server, server.admin, 'GET', `/campaigns/${cid}/duels`);
  assert.deepEqual(duels.body.duels, []);

  // Another expert sees the panel but may not abort or confirm (the server says 403).
  const other = await api(server, server.admin, 'POST', '/experts', { name: 'viewer', role: 'expert' });
  const v = await api(server, other.body.token, 'POST', `/campaigns/${cid}/robot:confirm-reset`);
  assert.equal(v.status, 403);

  const phone = await openPage(browser, server, { token: server.admin, viewport: PHONE, hasTouch: true, isMobile: true });
  await phone.page.goto(`${server.url}/#/duel/${cid}`);
  await phaseIs(phone.page, 'waiting for the block reset');
  await phone.page.screenshot({ path: path.join(SHOTS, 'robot-waiting-390x844.png'), fullPage: true });
  await phone.page.screenshot({ path: path.join(SHOTS, 'robot-waiting-390x844-screen.png') });
  // The robot panel makes the page taller than a phone; the vote stays in reach without scrolling.
  assert.ok(await phone.page.evaluate(() => document.documentElement.scrollHeight > innerHeight), 'the page is taller than the phone');
  for (const sel of ['#vote-a', '#vote-tie', '#vote-b']) {
    const box = await phone.page.locator(sel).boundingBox();
    assert.ok(box.y >= 0 && box.y + box.height <= PHONE.height, `${sel} is on screen at the top of the page (y ${box.y})`);
  }
  // End the waiting push so the server stops at once.
  await api(server, server.admin, 'POST', `/campaigns/${cid}/robot:abort`);
  u.check();
  phone.check();
  await u.context.close();
  await phone.context.close();
});
