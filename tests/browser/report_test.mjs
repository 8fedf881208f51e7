// The report page in a real browser (headless Chromium driven by
// playwright-core): for generated meshes and every mesh in ../shared/meshes,
// `delmesh report` writes a page; the test opens it and asserts no console
// error, no network request, a canvas that is not blank, counts on the page
// equal to the statistics `--json` printed, and toggles that change what is
// drawn. Exits 77 (ctest's skip) without Chromium or playwright-core.
//   node report_test.mjs DELMESH WEB_DIR WORK_DIR [MESH_DIR]

import { execFileSync } from 'node:child_process';
import { existsSync, mkdirSync, readdirSync, rmSync, statSync } from 'node:fs';
import { createRequire } from 'node:module';
import path from 'node:path';

const SKIP = 77;
const [delmesh, webDir, workDir, meshDir] = process.argv.slice(2);
const chromiumPath = process.env.DELMESH_CHROMIUM ?? '/usr/bin/chromium';
if (!existsSync(chromiumPath)) {
  console.log(`SKIP: no Chromium at ${chromiumPath} (apt-get install chromium, or set DELMESH_CHROMIUM)`);
  process.exit(SKIP);
}
let chromium;
try {
  ({ chromium } = createRequire(path.resolve(webDir, 'package.json'))('playwright-core'));
} catch {
  console.log(`SKIP: playwright-core is not installed in ${webDir} (npm ci there)`);
  process.exit(SKIP);
}

// The flags that give headless Chromium WebGL without a GPU (SwiftShader).
export const CHROMIUM_ARGS = ['--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--ignore-gpu-blocklist'];

let failures = 0;
const fail = (what) => { failures += 1; console.log(`FAIL ${what}`); };

// What the page shows against what --json printed: a list of mismatches.
export function compareCounts(shown, stats) {
  const r = stats.report;
  const expected = {
    'count-nld-input': r.nld_edges.input,
    'count-nld-output': r.nld_edges.output,
    'count-added': r.added_vertices.total,
    'count-folded': `${r.folded_edges.input} / ${r.folded_edges.output}`,
  };
  for (const kind of ['tetrefine', 'boundary', 'feature', 'preserve', 'added'])
    expected[`count-added-${kind}`] = r.added_vertices[kind];
  if (r.self_intersecting_faces)
    expected['count-selfint'] = `${r.self_intersecting_faces.input} / ${r.self_intersecting_faces.output}`;
  if (r.voronoi_segments !== null) expected['count-voronoi'] = r.voronoi_segments;
  // make's own counts, from the run rather than from the page's arrays.
  if (stats.make) {
    expected['make nld_edges.before'] = [shown['count-nld-input'], stats.make.nld_edges.before];
    expected['make vertices_added'] = [shown['count-added'], stats.make.vertices_added];
  }
  const mismatches = [];
  for (const [id, want] of Object.entries(expected)) {
    if (Array.isArray(want)) {
      if (String(want[0]) !== String(want[1])) mismatches.push(`${id}: page ${want[0]}, make ${want[1]}`);
    } else if (String(shown[id]) !== String(want)) {
      mismatches.push(`${id}: page ${shown[id]}, --json ${want}`);
    }
  }
  return mismatches;
}

function report(mesh, html, extra = []) {
  const run = (more) => JSON.parse(execFileSync(delmesh,
    ['report', mesh, ...extra, ...more, '-o', html, '--json', '--surface-report', '-q'],
    { encoding: 'utf8', maxBuffer: 1 << 28, stdio: ['ignore', 'pipe', 'pipe'] }));
  rmSync(html, { force: true });  // a page of an earlier run would pass for a written one
  try {
    return run([]);
  } catch (e) {
    // An input make refuses (exit 2, nothing written) is shown repaired, as make --repair runs.
    if (e.status !== 2 || !/--repair` fixes this/.test(e.stderr)) throw e;
    if (existsSync(html)) fail(`${mesh}: exit 2, yet ${html} was written`);
    return run(['--repair']);
  }
}

// Pixel statistics of PNG screenshots, decoded by the browser in a page of
// its own (so that the report page's request log holds only its own).
async function pixelTools(browser) {
  const page = await browser.newPage();
  await page.setContent('<canvas id="c"></canvas>');
  return async (pngs) => page.evaluate(async (images) => {
    const load = (b64) => new Promise((resolve, reject) => {
      const img = new Image();
      img.onload = () => resolve(img);
      img.onerror = reject;
      img.src = `data:image/png;base64,${b64}`;
    });
    const pixels = [];
    for (const b64 of images) {
      const img = await load(b64);
      const c = document.getElementById('c');
      c.width = img.width; c.height = img.height;
      const ctx = c.getContext('2d');
      ctx.drawImage(img, 0, 0);
      pixels.push(ctx.getImageData(0, 0, img.width, img.height).data);
    }
    const stats = pixels.map((d) => {
      let nonWhite = 0, red = 0;
      const colours = new Set();
      for (let i = 0; i < d.length; i += 4) {
        if (d[i] < 245 || d[i + 1] < 245 || d[i + 2] < 245) nonWhite += 1;
        if (d[i] > 180 && d[i + 1] < 60 && d[i + 2] < 60) red += 1;
        colours.add((d[i] >> 3) << 10 | (d[i + 1] >> 3) << 5 | (d[i + 2] >> 3));
      }
      return { pixels: d.length / 4, nonWhite, red, colours: colours.size };
    });
    const diff = (a, b) => {
      let n = 0;
      for (let i = 0; i < a.length; i += 4)
        if (Math.abs(a[i] - b[i]) + Math.abs(a[i + 1] - b[i + 1]) + Math.abs(a[i + 2] - b[i + 2]) > 24) n += 1;
      return n;
    };
    return { stats, diffs: pixels.slice(1).map((p) => diff(pixels[0], p)) };
  }, pngs.map((b) => b.toString('base64')));
}

async function checkPage(browser, pixels, name, html, stats, { toggles }) {
  const context = await browser.newContext({ viewport: { width: 960, height: 700 } });
  const page = await context.newPage();
  const errors = [];
  const requests = [];
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  page.on('pageerror', (e) => errors.push(String(e)));
  page.on('request', (r) => { if (!r.url().startsWith('file:')) requests.push(r.url()); });
  // Anything but the page itself is refused, and counted above.
  await page.route((url) => !url.href.startsWith('file:'), (route) => route.abort());
  const start = Date.now();
  await page.goto(`file://${path.resolve(html)}`);
  await page.waitForFunction(() => document.body.dataset.ready, null, { timeout: 60000 });
  const seconds = (Date.now() - start) / 1000;
  const ready = await page.evaluate(() => document.body.dataset.ready);
  if (ready !== 'true') fail(`${name}: the page reports ${await page.textContent('#error')}`);
  if (errors.length) fail(`${name}: console errors: ${errors.join(' | ').slice(0, 400)}`);
  if (requests.length) fail(`${name}: network requests: ${requests.join(', ')}`);

  const decimated = stats.report.input.decimated || stats.report.output.decimated;
  const notes = await page.textContent('#notes');
  if (decimated !== /shown as a preview/.test(notes)) fail(`${name}: the page's notes do not say whether the surface is a preview: '${notes}'`);
  const shown = await page.evaluate(() => Object.fromEntries([...document.querySelectorAll('#counts td[id]')].map((td) => [td.id, td.textContent])));
  for (const m of compareCounts(shown, stats)) fail(`${name}: ${m}`);

  const shot = () => page.locator('#views').screenshot();
  const base = await shot();
  const { stats: [s] } = await pixels([base]);
  // A blank or failed canvas is one colour; a drawn mesh covers a good part
  // of the views with many shades.
  if (s.nonWhite < 0.02 * s.pixels || s.colours < 16)
    fail(`${name}: the views look blank (${s.nonWhite} of ${s.pixels} pixels drawn, ${s.colours} colours)`);
  if (stats.report.nld_edges.input > 0 && s.red === 0) fail(`${name}: NLD edges are not drawn in red`);

  if (toggles) {
    const variants = [];
    const labels = [];
    // Each change is followed by a redraw; wait for it rather than for a
    // fixed time, which a loaded machine overruns.
    const frames = () => page.evaluate(() => window.delmeshPage.frames);
    const redrawn = async (before) => page.waitForFunction((n) => window.delmeshPage.frames > n, before, { timeout: 60000 });
    const flip = async (id) => { const n = await frames(); await page.click(`#${id}`); await redrawn(n); };
    const colour = async (mode) => { const n = await frames(); await page.selectOption('#color-mode', mode); await redrawn(n); };
    for (const id of ['toggle-nld', 'toggle-wireframe', 'toggle-added', 'toggle-voronoi']) {
      if (await page.isDisabled(`#${id}`)) continue;
      await flip(id); variants.push(await shot()); labels.push(id); await flip(id);
    }
    for (const mode of ['angle', 'sign', 'distance']) {
      await colour(mode);
      variants.push(await shot()); labels.push(`colour ${mode}`);
    }
    await colour('none');
    const { stats: vs, diffs } = await pixels([base, ...variants]);
    labels.forEach((label, i) => {
      if (label === 'toggle-added' && stats.report.added_vertices.total === 0) return;
      if (label === 'colour distance' && stats.report.max_distance_to_input === 0) return;
      if (diffs[i] < 20) fail(`${name}: ${label} changes ${diffs[i]} pixels`);
    });
    const nldOff = vs[1 + labels.indexOf('toggle-nld')];
    if (stats.report.nld_edges.input > 0 && nldOff.red >= s.red)
      fail(`${name}: hiding the NLD edges leaves ${nldOff.red} red pixels of ${s.red}`);
    // Dragging one view moves the other: the cameras are linked.
    const box = await page.locator('#view-input').boundingBox();
    const before = await page.locator('#view-output').screenshot();
    const n = await frames();
    await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
    await page.mouse.down();
    await page.mouse.move(box.x + box.width / 2 + 120, box.y + box.height / 2, { steps: 4 });
    await page.mouse.up();
    await redrawn(n);
    // The last move's frame may still be pending: wait for the page to be idle.
    await page.evaluate(() => new Promise((resolve) => requestAnimationFrame(() => requestAnimationFrame(resolve))));
    const after = await page.locator('#view-output').screenshot();
    const { diffs: [moved] } = await pixels([before, after]);
    if (moved < 50) fail(`${name}: dragging the input view changed ${moved} pixels of the output view`);
  }
  await context.close();
  return seconds;
}

async function main() {
  mkdirSync(workDir, { recursive: true });
  // The comparison itself must catch a mismatch.
  const sample = { report: { nld_edges: { input: 3, output: 0 }, added_vertices: { total: 1, tetrefine: 1, boundary: 0, feature: 0, preserve: 0, added: 0 }, folded_edges: { input: 0, output: 0 }, self_intersecting_faces: null, voronoi_segments: null }, make: null };
  const good = { 'count-nld-input': '3', 'count-nld-output': '0', 'count-added': '1', 'count-folded': '0 / 0', 'count-added-tetrefine': '1', 'count-added-boundary': '0', 'count-added-feature': '0', 'count-added-preserve': '0', 'count-added-added': '0' };
  if (compareCounts(good, sample).length !== 0) fail('compareCounts rejects equal counts');
  if (compareCounts({ ...good, 'count-nld-input': '2' }, sample).length !== 1) fail('compareCounts misses a wrong NLD count');

  const cases = [];
  const generated = [
    ['torus-knot', []], ['hemisphere', []], ['bumpy-torus', ['--faces', '20000']], ['cube', []],
  ];
  for (const [family, options] of generated) {
    const mesh = path.join(workDir, `${family}.obj`);
    execFileSync(delmesh, ['generate', family, ...options, '-o', mesh, '--force']);
    cases.push({ name: `generated ${family}`, mesh, extra: [], toggles: true });
  }
  cases.push({ name: 'generated cube, --feature-threshold 0.9', mesh: path.join(workDir, 'cube.obj'), extra: ['--feature-threshold', '0.9'], toggles: false });
  // Compare mode: a make output given as OUTPUT.
  const made = path.join(workDir, 'torus-knot-made.obj');
  execFileSync(delmesh, ['make', path.join(workDir, 'torus-knot.obj'), '-o', made, '-q', '--force']);
  cases.push({ name: 'compare torus-knot', mesh: path.join(workDir, 'torus-knot.obj'), extra: [made], toggles: false });
  // The face budget: a preview of the surface, exact layers.
  cases.push({ name: 'generated bumpy-torus, --max-faces 5000', mesh: path.join(workDir, 'bumpy-torus.obj'), extra: ['--max-faces', '5000'], toggles: false, decimated: true });

  if (meshDir && existsSync(meshDir)) {
    const walk = (dir) => readdirSync(dir).flatMap((f) => {
      const p = path.join(dir, f);
      if (statSync(p).isDirectory()) return f === 'bad' ? [] : walk(p);
      return /\.(obj|off|ply|stl)$/i.test(f) ? [p] : [];
    });
    for (const mesh of walk(meshDir).sort())
      cases.push({ name: path.relative(meshDir, mesh), mesh, extra: [], toggles: false });
  } else {
    console.log(`note: no shared meshes at ${meshDir} (skipped them)`);
  }

  const browser = await chromium.launch({ executablePath: chromiumPath, args: CHROMIUM_ARGS });
  const pixels = await pixelTools(browser);
  for (const [i, c] of cases.entries()) {
    const html = path.join(workDir, `report-${i}.html`);
    let stats;
    const started = Date.now();
    try {
      stats = report(c.mesh, html, c.extra);
    } catch (e) {
      // make may not converge (exit 3); the page is still written.
      if (e.status === 3 && e.stdout) stats = JSON.parse(e.stdout);
      else { fail(`${c.name}: delmesh report failed: ${e.message.slice(0, 300)}`); continue; }
    }
    if (c.decimated && !(stats.report.output.decimated && stats.report.output.shown_faces <= 5000))
      fail(`${c.name}: no preview within the budget (${JSON.stringify(stats.report.output)})`);
    const written = (Date.now() - started) / 1000;
    const seconds = await checkPage(browser, pixels, c.name, html, stats, c);
    console.log(`ok ${c.name}: ${stats.report.nld_edges.input} NLD edges, ${stats.report.added_vertices.total} added, ` +
                `${(statSync(html).size / 1e6).toFixed(1)} MB written in ${written.toFixed(1)} s, ready in ${seconds.toFixed(1)} s`);
  }
  await browser.close();
  if (failures) {
    console.log(`${failures} failure(s)`);
    process.exit(1);
  }
  console.log(`all ${cases.length} reports passed`);
}

main().catch((e) => { console.log(`FAIL ${e.stack}`); process.exit(1); });
