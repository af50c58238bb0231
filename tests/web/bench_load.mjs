// Speed of the web UI on loopback (a benchmark, not a test):
//   node tests/web/bench_load.mjs [--votes N]
// Prints: first load of the duel page (navigation start -> first duel playing, bytes on the wire),
// first load of the model view (with ECharts), and vote click -> next duel playing, for a remote
// expert on recorded duels (the server has them prepared) and for the campaign's own expert
// (the server fits the model and runs both pushes after each vote).
import { startServer, launch, openPage, api, simCampaign, expert, nextDuel } from './harness.mjs';

const argVotes = process.argv.indexOf('--votes');
const VOTES = argVotes > 0 ? Number(process.argv[argVotes + 1]) : 10;
const median = (xs) => {
  const s = [...xs].sort((a, b) => a - b);
  return s.length % 2 ? s[(s.length - 1) / 2] : (s[s.length / 2 - 1] + s[s.length / 2]) / 2;
};
const ms = (x) => `${x.toFixed(0)} ms`;

async function firstLoad(browser, server, tok, hash, ready) {
  const u = await openPage(browser, server, { token: tok });
  let bytes = 0;
  let requests = 0;
  u.page.on('requestfinished', async (req) => {
    const s = await req.sizes().catch(() => null);
    if (s) {
      bytes += s.responseBodySize + s.responseHeadersSize;
      requests += 1;
    }
  });
  await u.page.goto(server.url + '/' + hash);
  const t = await ready(u.page);
  await u.page.waitForTimeout(300); // let the sizes of the last responses arrive
  return { u, t, bytes, requests };
}

// Vote clicks on the duel page; returns click -> next duel playing per vote.
const phases = [];
async function clickToPlaying(page, n) {
  const out = [];
  phases.length = 0;
  let id = await nextDuel(page, null, 60000);
  await page.evaluate(() => {
    for (const sel of ['#vote-a', '#vote-b'])
      document.querySelector(sel).addEventListener('click', () => (window.prefpushClickAt = performance.now()), { capture: true });
  });
  for (let i = 0; i < n; i++) {
    await page.click(i % 2 ? '#vote-b' : '#vote-a');
    const next = await nextDuel(page, id, 60000).catch(() => null);
    if (!next) break;
    out.push(await page.evaluate(() => window.prefpushDuel.playingAt - window.prefpushClickAt));
    const t = await page.evaluate(() => window.prefpushTimings);
    if (t && t.acked) phases.push({ vote: t.acked - t.click, gap: t.nextSent - t.acked, next: t.nextGot - t.nextSent });
    id = next;
  }
  return out;
}

const server = await startServer();
const browser = await launch();
try {
  const c = await simCampaign(server, server.admin, { name: 'bench', budget: 2 * VOTES + 10, init_duels: 2 });
  for (let i = 0; i < VOTES + 2; i++) {
    const n = await api(server, server.admin, 'POST', `/campaigns/${c.id}/duels:next?wait=30&trajectories=false`);
    await api(server, server.admin, 'POST', `/duels/${n.body.duel.id}/vote`, { outcome: i % 2 ? 'b' : 'a', vote_id: 'bench-' + i });
  }
  await api(server, server.admin, 'POST', `/campaigns/${c.id}:remote`, { open: true });
  const rita = await expert(server, 'rita', 'remote');

  const duelLoad = await firstLoad(browser, server, rita.token, `#/duel/${c.id}`, async (p) => {
    await nextDuel(p, null, 60000);
    return p.evaluate(() => window.prefpushDuel.playingAt);
  });
  console.log(`first load of the duel page: ${ms(duelLoad.t)} to the first duel playing, ${duelLoad.bytes} bytes in ${duelLoad.requests} responses`);

  const remote = await clickToPlaying(duelLoad.u.page, VOTES);
  console.log(`vote click -> next duel playing, remote expert, recorded duels (prepared): median ${ms(median(remote))}, max ${ms(Math.max(...remote))} over ${remote.length} votes`);
  const med = (k) => ms(median(phases.map((p) => p[k])));
  console.log(`  medians: click -> vote acknowledged ${med('vote')}, -> duels:next sent ${med('gap')}, duels:next answer ${med('next')}, rest (drawing the first frame) by difference`);
  duelLoad.u.check();
  await duelLoad.u.context.close();

  const modelLoad = await firstLoad(browser, server, server.admin, `#/model/${c.id}`, async (p) => {
    await p.waitForSelector('#slices .chart.slice[data-hash]', { timeout: 60000 });
    return p.evaluate(() => performance.now());
  });
  console.log(`first load of the model view (ECharts): ${ms(modelLoad.t)}, ${modelLoad.bytes} bytes in ${modelLoad.requests} responses`);
  await modelLoad.u.context.close();

  const own = await openPage(browser, server, { token: server.admin });
  await own.page.goto(`${server.url}/#/duel/${c.id}`);
  const live = await clickToPlaying(own.page, Math.min(5, VOTES));
  console.log(`vote click -> next duel playing, campaign expert (fit + 2 pushes after each vote): median ${ms(median(live))}, max ${ms(Math.max(...live))} over ${live.length} votes`);
  await own.context.close();
} finally {
  await browser.close();
  await server.stop();
}
