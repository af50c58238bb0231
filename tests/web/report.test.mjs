// The bench's HTML report (`prefpush bench --report`) on a phone: its wide summary table scrolls
// inside the page, which itself does not scroll sideways, and the caption wraps to the page.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { mkdtempSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import path from 'node:path';
import { BIN, PHONE, launch } from './harness.mjs';

let browser, dir;
before(async () => {
  browser = await launch();
  dir = mkdtempSync(path.join(tmpdir(), 'prefpush-report-'));
});
after(async () => {
  await browser?.close();
  rmSync(dir, { recursive: true, force: true });
});

test('the bench report does not widen the page at phone width', async () => {
  const report = path.join(dir, 'bench.html');
  execFileSync(BIN, ['bench', '--problem', 'branin', '--methods', 'random,eubo,hb-ucb', '--seeds', '2', '--init', '3', '--iters', '3', '--json', path.join(dir, 'bench.json'), '--report', report], { stdio: 'ignore' });
  const context = await browser.newContext({ viewport: PHONE, deviceScaleFactor: 1 });
  const page = await context.newPage();
  await page.goto(`file://${report}`);
  const widths = await page.evaluate(() => ({
    page: document.documentElement.scrollWidth,
    table: document.querySelector('.table-wrap table').scrollWidth,
    caption: document.querySelector('.table-caption').getBoundingClientRect().right,
    cellLines: [...document.querySelectorAll('td.num')].map((td) => td.getClientRects().length === 1 && td.scrollHeight < 2 * parseFloat(getComputedStyle(td).lineHeight)),
  }));
  assert.ok(widths.page <= PHONE.width, `no sideways scrolling of the page (${widths.page} px)`);
  assert.ok(widths.table > PHONE.width, `the eight-column table is wider than a phone (${widths.table} px) and scrolls in its wrapper`);
  assert.ok(widths.caption <= PHONE.width, `the caption wraps to the page (right edge ${widths.caption} px)`);
  assert.ok(widths.cellLines.length > 0 && widths.cellLines.every(Boolean), 'each number stays on one line');
  await context.close();
});
