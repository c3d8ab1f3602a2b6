// End-to-end test of `sqe edit` in a real browser (headless Chromium through puppeteer-core):
// a generated planar grid and a generated curved surface; regions picked on the page (typed and
// by a box drawn with the mouse), one dragged with the mouse; the mesh the page shows equals
// `sqe deform --config` of the run file the page saved to 1e-12 (ASAP, beta 0 and 0.3; ARAP);
// undo and redo; the token and the one-page rule refuse requests; a bad region is an error on
// the page. Exit 77 (ctest: skipped) without Chromium or puppeteer-core.
//
//   node editor_browser_test.mjs SQE_PROGRAM WORK_DIR [SCREENSHOT_DIR]
import { spawn, spawnSync } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';

const [sqe, work, shots] = process.argv.slice(2);
if (!sqe || !work) { console.error('usage: editor_browser_test.mjs SQE_PROGRAM WORK_DIR [SCREENSHOT_DIR]'); process.exit(2); }
const chromium = ['/usr/bin/chromium', '/usr/bin/chromium-browser', '/usr/bin/google-chrome'].find((p) => fs.existsSync(p));
if (!chromium) { console.log('SKIP: no Chromium (Debian package chromium)'); process.exit(77); }
let puppeteer;
try { puppeteer = (await import('puppeteer-core')).default; } catch (e) {
  console.log('SKIP: no puppeteer-core in tests/node/node_modules (scripts/install-deps.sh runs npm ci there)');
  process.exit(77);
}
fs.rmSync(work, { recursive: true, force: true });
fs.mkdirSync(work, { recursive: true });
if (shots) fs.mkdirSync(shots, { recursive: true });

let failures = 0;
function check(ok, what) {
  console.log(`${ok ? 'ok  ' : 'FAIL'} ${what}`);
  if (!ok) failures += 1;
}
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

// ---- generated meshes ----
function writeGrid(file, nx, ny, width, height, lift) {
  const lines = [];
  for (let j = 0; j <= ny; ++j)
    for (let i = 0; i <= nx; ++i) {
      const x = width * i / nx, y = height * j / ny;
      lines.push(`v ${x} ${y} ${lift ? lift(x, y) : 0}`);
    }
  for (let j = 0; j < ny; ++j)
    for (let i = 0; i < nx; ++i) {
      const a = j * (nx + 1) + i + 1, b = a + 1, c = a + nx + 1, d = c + 1;
      lines.push(`f ${a} ${b} ${d}`, `f ${a} ${d} ${c}`);
    }
  fs.writeFileSync(file, lines.join('\n') + '\n');
}
function readObjVertices(file) {
  return fs.readFileSync(file, 'utf8').split('\n').filter((l) => l.startsWith('v ')).map((l) => l.split(/\s+/).slice(1).map(Number));
}

// ---- the program ----
function startEditor(mesh, name) {
  const child = spawn(sqe, ['edit', mesh, '--save-dir', work, '--save-name', name], { stdio: ['ignore', 'pipe', 'pipe'] });
  let out = '';
  child.exited = new Promise((r) => child.on('exit', r));
  child.stderr.on('data', (d) => process.stderr.write(d));
  return new Promise((resolve, reject) => {
    const timer = setTimeout(() => reject(new Error('sqe edit printed no URL in 30 s')), 30000);
    child.stdout.on('data', (d) => {
      out += d;
      const m = out.match(/http:\/\/127\.0\.0\.1:\d+\/\?token=[0-9a-f]+/);
      if (m) { clearTimeout(timer); resolve({ child, url: m[0] }); }
    });
    child.on('exit', (code) => reject(new Error(`sqe edit exited with ${code}: ${out}`)));
  });
}
function deformAgain(runFile, out) {
  const r = spawnSync(sqe, ['deform', '--config', runFile, '--out', out, '--report', out + '.json'], { encoding: 'utf8' });
  check(r.status === 0, `sqe deform --config ${path.basename(runFile)} exits 0 (${(r.stderr || '').trim().slice(0, 200)})`);
}
function maxDifference(shown, vertices, d) {
  let worst = 0;
  vertices.forEach((v, i) => { for (let c = 0; c < d; ++c) worst = Math.max(worst, Math.abs(shown[i * d + c] - v[c])); });
  return worst;
}

const browser = await puppeteer.launch({
  executablePath: chromium,
  headless: 'new',
  args: ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--ignore-gpu-blocklist'],
  defaultViewport: { width: 1200, height: 760 },
});

async function openPage(url) {
  const page = await browser.newPage();
  page.on('pageerror', (e) => { console.log('page error: ' + e.message); failures += 1; });
  await page.goto(url);
  await page.waitForFunction(() => window.sqeEditor && window.sqeEditor.state() !== null, { timeout: 30000 });
  return page;
}
async function waitIdle(page, what) {
  await sleep(100);
  try {
    await page.waitForFunction(() => window.sqeEditor.idle(), { timeout: 60000, polling: 50 });
  } catch (e) {
    check(false, `${what}: the page settles (error shown: '${await page.evaluate(() => window.sqeEditor.error())}')`);
  }
}
async function save(page, before) {
  await page.click('#save');
  await page.waitForFunction((b) => { const s = window.sqeEditor.saved(); return s && s !== b; }, { timeout: 60000 }, before);
  return page.evaluate(() => window.sqeEditor.saved());
}
async function dragVertex(page, vertex, dx, dy, shift) {
  const s = await page.evaluate((v) => window.sqeEditor.screenOf(v), vertex);
  await page.click('input[name="tool"][value="drag"]');
  if (shift) await page.keyboard.down('Shift');
  await page.mouse.move(s.x, s.y);
  await page.mouse.down();
  for (let k = 1; k <= 10; ++k) { await page.mouse.move(s.x + dx * k / 10, s.y + dy * k / 10); await sleep(15); }
  await page.mouse.up();
  if (shift) await page.keyboard.up('Shift');
}
async function compareWithDeform(page, name, label) {
  const before = await page.evaluate(() => window.sqeEditor.saved());
  const written = await save(page, before);
  const run = written.find((f) => f.endsWith('_run.json'));
  check(!!run && written.some((f) => f.endsWith('.png')) && written.some((f) => f.endsWith('.glb')),
    `${label}: Save wrote the run file, the handles, the mesh, a PNG and a .glb (${written.map((f) => path.basename(f)).join(', ')})`);
  const again = path.join(work, `${name}_again.obj`);
  deformAgain(run, again);
  const shown = await page.evaluate(() => window.sqeEditor.positions());
  const state = await page.evaluate(() => window.sqeEditor.state());
  const diff = maxDifference(shown, readObjVertices(again), state.dimension);
  check(diff <= 1e-12, `${label}: the page shows what sqe deform --config computes (max difference ${diff.toExponential(2)})`);
  return { shown, state };
}

// ---- the planar grid ----
{
  const mesh = path.join(work, 'grid.obj');
  writeGrid(mesh, 40, 20, 2, 1);
  const { child, url } = await startEditor(mesh, 'grid_edit');
  const base = url.replace(/\/\?token=.*/, '');
  const token = url.replace(/.*token=/, '');

  // The token and the one-page rule.
  check((await fetch(base + '/')).status === 403, 'a request without the token is refused (403)');
  check((await fetch(base + '/?token=' + '0'.repeat(32))).status === 403, 'a request with a wrong token is refused (403)');
  check((await fetch(base + '/static/three.min.js')).status === 403, 'the page\'s files need the token too');
  const noPage = await fetch(base + '/api/state', { method: 'POST', headers: { 'X-Sqe-Token': token }, body: '{}' });
  check(noPage.status === 409, 'an API request of a page that did not open is refused (409)');

  const page = await openPage(url);
  // A typed region, and a bad one (an error on the page, nothing changed).
  await page.type('#region', 'fixed box 0 0');
  await page.click('#add-region');
  await page.waitForFunction(() => window.sqeEditor.error() !== '', { timeout: 10000 });
  const error = await page.evaluate(() => window.sqeEditor.error());
  check(/region:1/.test(error), `a malformed region is refused with its line on the page ('${error.slice(0, 80)}')`);
  await page.$eval('#region', (e) => { e.value = ''; });
  await page.type('#region', 'fixed box 0 0 0.1 1');
  await page.click('#add-region');
  await page.waitForFunction(() => window.sqeEditor.state().groups.length === 1, { timeout: 10000 });
  // A box drawn with the mouse around the right end (x >= 1.9): a moved region.
  await page.click('input[name="tool"][value="box"]');
  const corner = await page.evaluate(() => {
    const s = window.sqeEditor.state();
    return [window.sqeEditor.screenOf(38), window.sqeEditor.screenOf(40 + 20 * 41)];  // (1.9, 0) and (2, 1)
  });
  const x0 = Math.min(corner[0].x, corner[1].x) - 4, x1 = Math.max(corner[0].x, corner[1].x) + 4;
  const y0 = Math.min(corner[0].y, corner[1].y) - 4, y1 = Math.max(corner[0].y, corner[1].y) + 4;
  await page.mouse.move(x0, y0);
  await page.mouse.down();
  await page.mouse.move((x0 + x1) / 2, (y0 + y1) / 2);
  await page.mouse.move(x1, y1);
  await page.mouse.up();
  await page.waitForFunction(() => window.sqeEditor.state().groups.length === 2, { timeout: 10000 })
    .catch(async () => { console.log('box: ' + JSON.stringify([x0, y0, x1, y1]) + ' error: ' + await page.evaluate(() => window.sqeEditor.error())); });
  const groups = await page.evaluate(() => window.sqeEditor.state().groups);
  check(groups[1].moved && groups[1].vertices.length === 3 * 21, `the box selected the 63 vertices with x >= 1.9 (${groups[1].vertices.length})`);
  await waitIdle(page, 'two regions');

  // Drag the moved region with the mouse.
  await dragVertex(page, 40 + 10 * 41, 90, -60, false);
  await waitIdle(page, 'drag');
  const dragged = await page.evaluate(() => window.sqeEditor.state().groups[1].translation);
  check(Math.hypot(dragged[0], dragged[1]) > 0.1 && dragged[2] === 0, `the drag moved the region in the plane (${dragged.map((x) => x.toFixed(3))})`);
  {
    const { shown, state } = await compareWithDeform(page, 'grid_asap', 'ASAP beta 0');
    const g = state.groups[1], t = g.translation;
    const worst = Math.max(...g.vertices.map((v) => Math.abs(shown[2 * v] - (2 * (v % 41) / 40 + t[0])) + Math.abs(shown[2 * v + 1] - (Math.floor(v / 41) / 20 + t[1]))));
    check(worst < 1e-12, `the dragged handles sit at their rest positions moved by the drag (${worst.toExponential(2)})`);
  }
  if (shots) await page.screenshot({ path: path.join(shots, 'editor-planar.png') });

  // beta on the slider's number field.
  const er0 = await page.$eval('#er', (e) => e.textContent);
  await page.$eval('#beta-value', (e) => { e.value = '0.3'; e.dispatchEvent(new Event('change')); });
  await page.waitForFunction(() => window.sqeEditor.state().beta === 0.3, { timeout: 10000 });
  await waitIdle(page, 'beta 0.3');
  check(await page.$eval('#er', (e) => e.textContent) !== er0, 'a new beta gives a new E_R on the page');
  await compareWithDeform(page, 'grid_beta', 'ASAP beta 0.3');

  // ARAP from the menu: the page settles to what sqe deform computes.
  await page.select('#energy', 'arap');
  await page.waitForFunction(() => window.sqeEditor.state().energy === 'arap', { timeout: 10000 });
  await waitIdle(page, 'arap');
  await dragVertex(page, 40 + 20 * 41, -30, 0, true);  // Shift at the corner: rotate about the centroid
  await waitIdle(page, 'arap rotation');
  const rotation = await page.evaluate(() => window.sqeEditor.state().groups[1].rotation);
  check(Math.abs(rotation[1]) > 1e-3 && Math.abs(rotation[0] * rotation[0] + rotation[3] * rotation[3] - 1) < 1e-9,
    `Shift-drag turned the region about its centroid (cos ${rotation[0].toFixed(4)}, sin ${rotation[3].toFixed(4)})`);
  await compareWithDeform(page, 'grid_arap', 'ARAP beta 0.3');
  if (shots) await page.screenshot({ path: path.join(shots, 'editor-planar-arap.png') });

  // Undo the rotation, then the drag: the moved region back at rest, so is the whole mesh.
  await page.click('#undo');
  await waitIdle(page, 'undo');
  const undone = await page.evaluate(() => window.sqeEditor.state().groups[1]);
  check(Math.abs(undone.rotation[1]) < 1e-15 && Math.hypot(...undone.translation) > 0.1, 'undo took back the rotation, not the drag');
  await page.click('#undo');
  await waitIdle(page, 'undo twice');
  const atRest = await page.evaluate(() => window.sqeEditor.positions());
  let worst = 0;
  for (let v = 0; v < 41 * 21; ++v) worst = Math.max(worst, Math.abs(atRest[2 * v] - 2 * (v % 41) / 40), Math.abs(atRest[2 * v + 1] - Math.floor(v / 41) / 20));
  check(worst < 1e-9, `with every handle back at rest the mesh is at rest (${worst.toExponential(2)})`);
  await page.click('#redo');
  await waitIdle(page, 'redo');
  const redone = await page.evaluate(() => window.sqeEditor.state().groups[1].translation);
  check(Math.abs(redone[0] - dragged[0]) < 1e-15 && Math.abs(redone[1] - dragged[1]) < 1e-15, 'redo puts the drag back');

  // A second page takes over; the first is refused from then on.
  const second = await openPage(url);
  await page.bringToFront();
  await page.click('#undo');
  await page.waitForFunction(() => /another page/.test(window.sqeEditor.error()), { timeout: 10000 });
  check(true, 'a second page takes over and the first is told so');
  await second.bringToFront();
  await second.click('#quit');
  const code = await child.exited;
  check(code === 0, `Quit ends sqe edit with exit 0 (${code})`);
  await page.close();
  await second.close();
}

// ---- a generated curved surface ----
{
  const mesh = path.join(work, 'patch.obj');
  writeGrid(mesh, 24, 24, 2, 2, (x, y) => 0.3 * ((x - 1) * (x - 1) - (y - 1) * (y - 1)));
  const { child, url } = await startEditor(mesh, 'patch_edit');
  const page = await openPage(url);
  for (const region of ['fixed box 0 0 -1 0.1 2 1', 'moved box 1.9 0 -1 2 2 1 translate 0 0 0.2']) {
    await page.$eval('#region', (e) => { e.value = ''; });
    await page.type('#region', region);
    await page.click('#add-region');
    await sleep(200);
  }
  await page.waitForFunction(() => window.sqeEditor.state().groups.length === 2, { timeout: 10000 });
  await waitIdle(page, 'surface regions');
  await dragVertex(page, 24 + 12 * 25, 0, -80, false);
  await waitIdle(page, 'surface drag');
  const t = await page.evaluate(() => window.sqeEditor.state().groups[1].translation);
  check(Math.hypot(...t) > 0.05, `the surface region was dragged (${t.map((x) => x.toFixed(3))})`);
  await compareWithDeform(page, 'patch_arap', 'surface ARAP beta 0');
  if (shots) await page.screenshot({ path: path.join(shots, 'editor-surface.png') });
  await page.click('#quit');
  const code = await child.exited;
  check(code === 0, `Quit ends sqe edit with exit 0 (${code})`);
}

await browser.close();
console.log(failures ? `${failures} check(s) failed` : 'all checks passed');
process.exit(failures ? 1 : 0);
