// Benchmark (not a test): the time from a mouse move of a drag to the updated mesh on the page of
// `sqe edit`, in headless Chromium (software WebGL), for generated planar grids; ASAP and ARAP (1
// and 5 steps per frame). Each round is one mouse move; the time runs until the page has drawn
// the frame that move asked for. Medians of the rounds; prints a Markdown table.
//
//   node tests/node/editor_page_latency.mjs build/cli/sqe [--rounds N] [--sizes 71,224,708]
import { spawn } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import puppeteer from 'puppeteer-core';

const args = process.argv.slice(2);
const sqe = args[0];
const option = (name, fallback) => { const i = args.indexOf(name); return i > 0 ? args[i + 1] : fallback; };
const rounds = +option('--rounds', 15);
const sizes = option('--sizes', '71,224').split(',').map(Number);
const work = fs.mkdtempSync(path.join(os.tmpdir(), 'sqe-latency-'));

function writeGrid(file, n) {
  const lines = [];
  for (let j = 0; j <= n; ++j) for (let i = 0; i <= n; ++i) lines.push(`v ${i / n} ${j / n} 0`);
  for (let j = 0; j < n; ++j)
    for (let i = 0; i < n; ++i) {
      const a = j * (n + 1) + i + 1, b = a + 1, c = a + n + 1, d = c + 1;
      lines.push(`f ${a} ${b} ${d}`, `f ${a} ${d} ${c}`);
    }
  fs.writeFileSync(file, lines.join('\n') + '\n');
}
const median = (v) => v.slice().sort((a, b) => a - b)[Math.floor(v.length / 2)];

const browser = await puppeteer.launch({
  executablePath: '/usr/bin/chromium', headless: 'new',
  args: ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader'],
  defaultViewport: { width: 1200, height: 760 },
});
const rows = [];
for (const n of sizes) {
  const mesh = path.join(work, `grid${n}.obj`);
  writeGrid(mesh, n);
  for (const [energy, steps] of [['asap', 1], ['arap', 1], ['arap', 5]]) {
    const child = spawn(sqe, ['edit', mesh, '--energy', energy, '--steps-per-frame', String(steps), '--beta', '0.3',
      '--save-dir', work], { stdio: ['ignore', 'pipe', 'inherit'] });
    let out = '';
    const url = await new Promise((r) => child.stdout.on('data', (d) => { out += d; const m = out.match(/http:\S+token=[0-9a-f]+/); if (m) r(m[0]); }));
    const page = await browser.newPage();
    await page.goto(url);
    await page.waitForFunction(() => window.sqeEditor && window.sqeEditor.state(), { timeout: 120000 });
    for (const region of ['fixed box 0 0 0.02 1', 'moved box 0.98 0 1 1 translate 0 0']) {
      await page.$eval('#region', (e, r) => { e.value = r; }, region);
      await page.click('#add-region');
      await page.waitForFunction((k) => window.sqeEditor.state().groups.length === k, { timeout: 120000 }, region.startsWith('fixed') ? 1 : 2);
    }
    await page.waitForFunction(() => window.sqeEditor.idle(), { timeout: 300000, polling: 50 });
    const s = await page.evaluate((v) => window.sqeEditor.screenOf(v), n + (n >> 1) * (n + 1));
    await page.mouse.move(s.x, s.y);
    await page.mouse.down();
    const times = [];
    for (let r = 1; r <= rounds; ++r) {
      const before = await page.evaluate(() => window.sqeEditor.frames());
      const t0 = performance.now();
      await page.mouse.move(s.x - 3 * r, s.y - 2 * r);
      await page.waitForFunction((b) => window.sqeEditor.frames() > b && !window.sqeEditor.busy(), { timeout: 120000, polling: 'raf' }, before);
      times.push(performance.now() - t0);
    }
    await page.mouse.up();
    const inPage = await page.evaluate(() => window.sqeEditor.latencies());
    rows.push({ triangles: 2 * n * n, energy: steps > 1 || energy === 'arap' ? `${energy} ${steps}/frame` : energy,
                ms: median(times), page: median(inPage.slice(-rounds)) });
    console.error(`${2 * n * n} ${energy} ${steps}: ${median(times).toFixed(1)} ms (page ${median(inPage).toFixed(1)} ms)`);
    await page.close();
    child.kill('SIGTERM');
  }
}
await browser.close();
fs.rmSync(work, { recursive: true, force: true });
console.log('| triangles | energy | pointer event to the mesh drawn, in the page, ms | mouse move to the frame seen by the driver, ms |');
console.log('|---|---|---|---|');
for (const r of rows) console.log(`| ${r.triangles} | ${r.energy} | ${r.page.toFixed(1)} | ${r.ms.toFixed(1)} |`);
