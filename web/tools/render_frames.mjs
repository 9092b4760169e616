// Renders a view.html flight as numbered PNG frames in headless Chromium, for ffmpeg
// (scripts/make_flight_video.sh). Frame k shows t = from + k * speed / fps.
//
//   node web/tools/render_frames.mjs --page view.html --out DIR [--fps 12] [--speed 1]
//        [--from S] [--to S] [--width 960] [--height 540] [--cam follow|overview|top] [--plots 0|1]
import { mkdirSync, writeFileSync } from 'node:fs';
import { join, resolve } from 'node:path';
import { pathToFileURL } from 'node:url';
import { Browser, findChromium } from '../test/cdp.mjs';

const args = process.argv.slice(2);
const arg = (name, dflt) => { const i = args.indexOf(name); return i >= 0 ? args[i + 1] : dflt; };
const page = arg('--page'), out = arg('--out');
if (!page || !out) { console.error('usage: render_frames.mjs --page view.html --out DIR [options]'); process.exit(2); }
const fps = Number(arg('--fps', 12)), speed = Number(arg('--speed', 1));
const width = Number(arg('--width', 960)), height = Number(arg('--height', 540));
const cam = arg('--cam', 'follow'), plots = arg('--plots', '1');
const chromium = findChromium();
if (!chromium) { console.error('render_frames: no Chromium (/usr/bin/chromium); run scripts/setup.sh'); process.exit(2); }

mkdirSync(out, { recursive: true });
const browser = await Browser.launch({ executable: chromium, width, height });
try {
  const p = await browser.newPage({ width, height });
  await p.goto(`${pathToFileURL(resolve(page)).href}#cam=${cam}&plots=${plots}`);
  await p.waitUntil('window.__viewer && window.__viewer.ready', 120000);
  if (p.errors.length) throw new Error(`the page reported errors: ${p.errors.join(' | ')}`);
  const t0 = await p.eval('__viewer.t0'), t1 = await p.eval('__viewer.t1');
  const from = Math.max(Number(arg('--from', t0)), t0), to = Math.min(Number(arg('--to', t1)), t1);
  const frames = Math.max(1, Math.floor(((to - from) * fps) / speed) + 1);
  for (let k = 0; k < frames; k++) {
    await p.eval(`__viewer.setTime(${from + (k * speed) / fps})`);
    const shot = await p.screenshot();
    writeFileSync(join(out, `${String(k).padStart(5, '0')}.png`), shot.png);
    if (k % 50 === 0) process.stderr.write(`render_frames: ${k + 1}/${frames}\n`);
  }
  console.log(`render_frames: ${frames} frames of ${width}x${height}, t = ${from}..${to} s, in ${out}`);
} finally {
  await browser.close();
}
