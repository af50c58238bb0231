// Screenshots of every view at 1280x800 (tablet) and 390x844 (phone), the analysis view also with
// BO on the learned cost running and done, for looking at the UI:
//   node tests/web/screenshots.mjs [OUT_DIR]   (default build/web-screenshots)
import { mkdirSync } from 'node:fs';
import path from 'node:path';
import { startServer, launch, openPage, api, simCampaign, expert, nextDuel, ROOT, TABLET, PHONE } from './harness.mjs';

const out = path.resolve(process.argv[2] || path.join(ROOT, 'build/web-screenshots'));
mkdirSync(out, { recursive: true });
const server = await startServer();
const browser = await launch();
// Full page, plus viewport-sized parts of a long page (readable when opened one by one).
async function shot(p, file, viewport) {
  await p.screenshot({ path: file, fullPage: true });
  const height = await p.evaluate(() => document.documentElement.scrollHeight);
  if (height <= viewport.height * 1.3) return;
  for (let y = 0, i = 1; y < height; y += viewport.height, i++)
    await p.screenshot({ path: file.replace(/\.png$/, `-part${i}.png`), fullPage: true, clip: { x: 0, y, width: viewport.width, height: Math.min(viewport.height, height - y) } });
}

try {
  const c = await simCampaign(server, server.admin, { name: 'pusher, lab tablet', method: 'eubo', init_duels: 2, budget: 15 });
  await simCampaign(server, server.admin, { name: 'second campaign', budget: 8 });
  for (const outcome of ['a', 'b', 'a', 'tie', 'a']) {
    const n = await api(server, server.admin, 'POST', `/campaigns/${c.id}/duels:next?wait=30&trajectories=false`);
    await api(server, server.admin, 'POST', `/duels/${n.body.duel.id}/vote`, { outcome, vote_id: 'shot-' + n.body.duel.id });
  }
  await expert(server, 'alice', 'expert');
  await expert(server, 'rita', 'remote');
  for (const [tag, viewport, touch] of [
    ['tablet', TABLET, false],
    ['phone', PHONE, true],
  ]) {
    const size = `${viewport.width}x${viewport.height}`;
    const anon = await openPage(browser, server, { viewport, hasTouch: touch, isMobile: touch });
    await anon.page.goto(server.url + '/');
    await anon.page.waitForSelector('#token');
    await anon.page.screenshot({ path: path.join(out, `signin-${size}.png`) });
    await anon.context.close();
    const u = await openPage(browser, server, { token: server.admin, viewport, hasTouch: touch, isMobile: touch });
    const p = u.page;
    await p.goto(`${server.url}/#/duel/${c.id}`);
    await nextDuel(p, null, 60000);
    await p.waitForTimeout(1500); // mid-push
    await p.screenshot({ path: path.join(out, `duel-${size}.png`) });
    await p.keyboard.press('p');
    await p.waitForTimeout(200);
    await shot(p, path.join(out, `duel-revealed-${size}.png`), viewport);
    await p.keyboard.press('p');
    await p.click('#vote-a');
    await p.waitForSelector('#last-vote:not([hidden])');
    await shot(p, path.join(out, `duel-after-vote-${size}.png`), viewport);
    await p.goto(`${server.url}/#/model/${c.id}`);
    await p.waitForSelector('#slices .chart.slice[data-hash]', { timeout: 60000 });
    await p.waitForTimeout(500);
    await shot(p, path.join(out, `model-${size}.png`), viewport);
    await p.click('#analysis-link');
    await p.waitForSelector('#an-exp-table', { timeout: 60000 });
    await p.waitForTimeout(500);
    await shot(p, path.join(out, `analysis-${size}.png`), viewport);
    await p.fill('#bo-budget', '8');
    await p.fill('#bo-seeds', '2');
    // The answer is held until the page has been shot showing that the server is working.
    let release;
    const held = new Promise((r) => (release = r));
    await p.route('**/analysis:bo', async (route) => {
      const res = await route.fetch();
      await held;
      await route.fulfill({ response: res });
    });
    await p.click('#bo-run');
    await p.waitForFunction(() => document.querySelector('#view').dataset.boState === 'running');
    await p.locator('#bo-form').scrollIntoViewIfNeeded();
    await p.waitForTimeout(1200); // the elapsed seconds tick
    await p.screenshot({ path: path.join(out, `analysis-bo-running-${size}.png`) });
    release();
    await p.waitForFunction(() => document.querySelector('#view').dataset.boState !== 'running', null, { timeout: 180000 });
    await p.locator('#an-bo').scrollIntoViewIfNeeded();
    await p.waitForTimeout(300);
    await p.screenshot({ path: path.join(out, `analysis-bo-${size}.png`) });
    await p.goto(`${server.url}/#/campaigns`);
    await p.waitForSelector('#campaigns-table');
    await p.fill('#f-budget', '1');
    await p.click('#create');
    await p.waitForSelector('.invalid');
    await shot(p, path.join(out, `campaigns-${size}.png`), viewport);
    await p.goto(`${server.url}/#/experts`);
    await p.waitForSelector('#experts-table');
    await p.click('#experts-table tbody tr:nth-child(2) button:text("Tokens")');
    await p.waitForSelector('#tokens-table, #token-box .field-error');
    await shot(p, path.join(out, `experts-${size}.png`), viewport);
    await u.context.close();
    if (u.foreign.length) throw new Error('requests left the origin: ' + u.foreign.join(', '));
  }
  console.log('screenshots in ' + out);
} finally {
  await browser.close();
  await server.stop();
}
