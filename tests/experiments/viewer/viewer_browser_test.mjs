// Opens a motionopt report page in headless Chromium (Playwright's playwright-core) and
// checks what a person would: it loads offline, shows the right number of frames and bodies,
// scrubbing changes the picture, and the picture is not blank. Saves a screenshot.
//
// node viewer_browser_test.mjs PAGE.html EXPECTED.json SCREENSHOT.png
// EXPECTED.json: {frames, bodies, motions} as the C++ side that wrote the page knows them.
// Environment: MOTIONOPT_VIEWER_DIR (experiments/viewer, holds node_modules),
// CHROMIUM (default /usr/bin/chromium).
import { createRequire } from 'node:module';
import { mkdtempSync, readFileSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join, resolve } from 'node:path';
import { pathToFileURL } from 'node:url';

const [pagePath, expectedPath, screenshotPath] = process.argv.slice(2);
if (!screenshotPath) {
  console.error('usage: node viewer_browser_test.mjs PAGE.html EXPECTED.json SCREENSHOT.png');
  process.exit(2);
}
const expected = JSON.parse(readFileSync(expectedPath, 'utf8'));
const framesArg = expected.frames, bodiesArg = expected.bodies, motionsArg = expected.motions;
const viewerDir = process.env.MOTIONOPT_VIEWER_DIR;
const require = createRequire(join(viewerDir, 'package.json'));
const { chromium } = require('playwright-core');

let passed = 0, failed = 0;
function check(condition, what) {
  if (condition) { passed += 1; console.log(`ok: ${what}`); }
  else { failed += 1; console.log(`FAILED: ${what}`); }
}

const userDataDir = mkdtempSync(join(tmpdir(), 'motionopt-chromium-'));
const context = await chromium.launchPersistentContext(userDataDir, {
  executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
  headless: true,
  viewport: { width: 1280, height: 720 },
  args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
         '--disable-background-networking', '--disable-component-update', '--disable-sync',
         // WebGL on the CPU (SwiftShader) since there is no GPU.
         '--use-angle=swiftshader', '--enable-unsafe-swiftshader'],
});
context.setDefaultTimeout(120000);  // two shared cores and software WebGL can be slow
try {
  const page = context.pages()[0] || await context.newPage();
  const errors = [], external = [];
  page.on('pageerror', (error) => errors.push(String(error)));
  page.on('console', (message) => { if (message.type() === 'error') errors.push(message.text()); });
  await page.route('**/*', (route) => {
    const url = route.request().url();
    if (url.startsWith('file:') || url.startsWith('data:')) return route.continue();
    external.push(url);
    return route.abort();
  });
  await page.goto(pathToFileURL(resolve(pagePath)).href);
  await page.waitForFunction(() => window.motionopt && (window.motionopt.ready || window.motionopt.error),
                             null, { timeout: 120000 });
  const info = await page.evaluate(() => ({ ...window.motionopt }));
  check(info.ready === true, `page ready (${info.error || 'no error'})`);
  check(info.frames === Number(framesArg), `frames ${info.frames} == ${framesArg}`);
  check(info.bodies === Number(bodiesArg), `bodies ${info.bodies} == ${bodiesArg}`);
  check(info.motions === Number(motionsArg), `motions ${info.motions} == ${motionsArg}`);
  check(info.webgl === true, 'WebGL scene built');

  // Fraction of pixels of the 3D canvas that are not background, and the raw pixels.
  const snapshot = () => page.evaluate(() => {
    const source = document.querySelector('#mo-view canvas');
    const canvas = document.createElement('canvas');
    canvas.width = source.width; canvas.height = source.height;
    const ctx = canvas.getContext('2d');
    ctx.drawImage(source, 0, 0);
    const pixels = ctx.getImageData(0, 0, canvas.width, canvas.height).data;
    let foreground = 0;
    for (let i = 0; i < pixels.length; i += 4) {
      const d = Math.abs(pixels[i] - 0xee) + Math.abs(pixels[i + 1] - 0xf2) + Math.abs(pixels[i + 2] - 0xf6);
      if (d > 30) foreground += 1;
    }
    return { foreground: foreground / (pixels.length / 4), pixels: Array.from(pixels.filter((_, i) => i % 16 === 0)) };
  });
  const first = await snapshot();
  check(first.foreground > 0.05, `3D view shows something (${(100 * first.foreground).toFixed(1)}% non-background)`);

  const target = Math.floor(Number(framesArg) / 2);
  await page.evaluate((f) => window.motionopt.setFrame(f), target);
  const scrubbed = await page.evaluate(() => ({
    frame: window.motionopt.frame,
    slider: document.getElementById('mo-frame').value,
    label: document.getElementById('mo-frame-label').textContent,
  }));
  check(scrubbed.frame === target, `setFrame(${target}) -> frame ${scrubbed.frame}`);
  check(scrubbed.slider === String(target), `slider at ${scrubbed.slider}`);
  check(scrubbed.label.startsWith(`${target + 1} /`), `label "${scrubbed.label}"`);
  const second = await snapshot();
  let changed = 0;
  for (let i = 0; i < first.pixels.length; ++i) if (first.pixels[i] !== second.pixels[i]) changed += 1;
  check(changed > 0.001 * first.pixels.length, `scrubbing changed the picture (${changed} samples)`);

  // The slider drives the same thing a person would drag.
  await page.locator('#mo-frame').fill('3');
  check(await page.evaluate(() => window.motionopt.frame) === 3, 'dragging the slider to 3');
  await page.evaluate((f) => window.motionopt.setFrame(f), target);

  await page.click('#mo-play');
  await page.waitForTimeout(500);
  await page.click('#mo-play');
  check(await page.evaluate(() => document.getElementById('mo-play').textContent) === 'Play', 'play/pause toggles');
  await page.evaluate((f) => window.motionopt.setFrame(f), target);

  check(external.length === 0, `no network requests (${external.join(', ') || 'none'})`);
  check(errors.length === 0, `no page errors (${errors.join(' | ') || 'none'})`);
  await page.screenshot({ path: screenshotPath });
  console.log(`screenshot: ${resolve(screenshotPath)}`);
} finally {
  await context.close();
  rmSync(userDataDir, { recursive: true, force: true });
}
console.log(`${passed} passed, ${failed} failed`);
process.exit(failed === 0 ? 0 : 1);
