// Seconds from opening a report page in headless Chromium until it is
// interactive (document.body.dataset.ready, set after the first frame is
// drawn and the controls are bound), and until a drag has been redrawn.
//   node measure_ready.mjs PAGE.html [CHROMIUM]
import { createRequire } from 'node:module';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const { chromium } = createRequire(path.join(here, 'package.json'))('playwright-core');
const [html, executablePath = '/usr/bin/chromium'] = process.argv.slice(2);
const browser = await chromium.launch({ executablePath, args: ['--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--ignore-gpu-blocklist'] });
const page = await browser.newPage({ viewport: { width: 1200, height: 900 } });
const start = Date.now();
await page.goto(`file://${path.resolve(html)}`, { timeout: 120000 });
await page.waitForFunction(() => document.body.dataset.ready, null, { timeout: 120000 });
const ready = (Date.now() - start) / 1000;
const status = await page.evaluate(() => document.body.dataset.ready);
const timings = await page.evaluate(() => window.delmeshPage?.timings ?? null);
const box = await page.locator('#view-input').boundingBox();
const dragStart = Date.now();
await page.mouse.move(box.x + 100, box.y + 100);
await page.mouse.down();
await page.mouse.move(box.x + 200, box.y + 120);
await page.mouse.up();
await page.evaluate(() => new Promise((resolve) => requestAnimationFrame(() => requestAnimationFrame(resolve))));
const drag = (Date.now() - dragStart) / 1000;
console.log(JSON.stringify({ page: html, status, ready_seconds: ready, drag_redraw_seconds: drag, page_ms: timings }));
await browser.close();
