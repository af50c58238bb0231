// Phone size (390x844, touch): the two pushes stack, and 5 duels are voted by tapping.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { startServer, launch, openPage, simCampaign, nextDuel, activeVotes, PHONE } from './harness.mjs';

let server, browser;
before(async () => {
  server = await startServer();
  browser = await launch();
});
after(async () => {
  await browser?.close();
  await server?.stop();
});

test('vote through 5 duels by tap at phone size', async () => {
  const c = await simCampaign(server, server.admin, { name: 'phone' });
  const u = await openPage(browser, server, { token: server.admin, viewport: PHONE, hasTouch: true, isMobile: true });
  await u.page.goto(`${server.url}/#/duel/${c.id}`);
  let id = await nextDuel(u.page);
  const a = await u.page.locator('#canvas-a').boundingBox();
  const b = await u.page.locator('#canvas-b').boundingBox();
  assert.ok(b.y >= a.y + a.height - 1, 'B is below A on a phone');
  assert.ok(a.width > 300, 'each push uses the phone width');
  for (const sel of ['#vote-a', '#vote-b', '#vote-tie', '#skip', '#undo']) {
    const box = await u.page.locator(sel).boundingBox();
    assert.ok(box.height >= 48 && box.width >= 48, `${sel} is at least 48 px (${box.width}x${box.height})`);
  }
  const doc = await u.page.evaluate(() => document.documentElement.scrollWidth);
  assert.ok(doc <= PHONE.width, 'no sideways scrolling');
  const seen = [];
  for (const sel of ['#vote-b', '#vote-a', '#vote-tie', '#vote-b', '#vote-b']) {
    seen.push(id);
    await u.page.tap(sel);
    id = await nextDuel(u.page, id);
  }
  const votes = await activeVotes(server, c.id);
  assert.equal(votes.length, 5);
  assert.deepEqual(
    seen.map((d) => votes.find((v) => v.duel_id === d).outcome),
    ['b', 'a', 'tie', 'b', 'b'],
  );
  u.check();
  await u.context.close();
});
