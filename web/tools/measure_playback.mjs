// Measures a view.html in headless Chromium: the page's own load timings, and the frames drawn
// per second while it plays for 3 s. A measurement to report, not a test.
//
//   node web/tools/measure_playback.mjs PAGE.html [--at SECONDS]
import { resolve } from 'node:path';
import { pathToFileURL } from 'node:url';
import { Browser, findChromium } from '../test/cdp.mjs';

const [page, ...rest] = process.argv.slice(2);
if (!page) { console.error('usage: measure_playback.mjs PAGE.html [--at SECONDS]'); process.exit(2); }
const at = rest[0] === '--at' ? Number(rest[1]) : NaN;
const b = await Browser.launch({ executable: findChromium() });
try {
  const p = await b.newPage();
  await p.goto(pathToFileURL(resolve(page)).href);
  await p.waitUntil('window.__viewer && window.__viewer.ready', 120000);
  console.log(`rows ${await p.eval('__viewer.rows')}, load timings (ms from script start) ${await p.eval('JSON.stringify(__viewer.timings)')}`);
  const r = await p.eval(`new Promise((res) => {
    const v = __viewer; v.setTime(${Number.isFinite(at) ? at : 'v.t0 + 0.25 * (v.t1 - v.t0)'}); v.play();
    let n = 0, worst = 0; const t0 = performance.now(); let last = t0;
    function f(now) { n++; worst = Math.max(worst, now - last); last = now;
      if (now - t0 < 3000) requestAnimationFrame(f); else { v.pause(); res({ fps: n / ((now - t0) / 1000), worst_frame_ms: worst }); } }
    requestAnimationFrame(f); })`);
  console.log(`playing: ${r.fps.toFixed(1)} frames/s, worst frame ${r.worst_frame_ms.toFixed(0)} ms`);
} finally {
  await b.close();
}
