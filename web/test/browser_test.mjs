// The viewer in a real browser: writes synthetic run directories (a 4-rotor `run` with a
// reference, faults and events, a 6-rotor `replay` without controller columns, a 400 s log at
// 100 Hz), makes their pages with the built `rotorftc view`, loads them in headless Chromium
// (DevTools protocol over a pipe) and checks what a person would see.
//
//   node web/test/browser_test.mjs --rotorftc BUILD/src/app/rotorftc --work DIR [--screenshots DIR]
//
// Exit 0 when every check passes, 1 when one fails, 77 (CTest SKIP_RETURN_CODE) when there is no
// Chromium on this machine (scripts/setup.sh installs it).
import { execFileSync } from 'node:child_process';
import { mkdirSync, rmSync, writeFileSync, statSync } from 'node:fs';
import { join, resolve } from 'node:path';
import { pathToFileURL } from 'node:url';
import { Browser, findChromium } from './cdp.mjs';

const args = process.argv.slice(2);
const arg = (name) => { const i = args.indexOf(name); return i >= 0 ? args[i + 1] : undefined; };
const rotorftc = arg('--rotorftc');
const work = resolve(arg('--work') || 'viewer-browser-test');
const shots = arg('--screenshots');
if (!rotorftc) { console.error('usage: browser_test.mjs --rotorftc BIN --work DIR [--screenshots DIR]'); process.exit(2); }
const chromium = findChromium();
if (!chromium) {
  console.log('SKIP: no Chromium (/usr/bin/chromium); `bash scripts/setup.sh` installs it');
  process.exit(77);
}

// ---------------------------------------------------------------------------------------------
// Synthetic flights with a known trajectory, so the test knows where the vehicle must be.
const R = 2.0, W = (2 * Math.PI) / 20;  // circle of 2 m, one lap in 20 s
const truth = (t) => ({
  x: R * Math.cos(W * t), y: R * Math.sin(W * t), z: -(1 + 0.05 * t),
  phi: 0.05 * Math.sin(t), theta: 0.05 * Math.cos(t) - 0.05, psi: 0.3 * Math.sin(t / 4),
});

function writeRun(dir, { rotors, duration, rate, controller, fault, extra = 0 }) {
  rmSync(dir, { recursive: true, force: true });
  mkdirSync(dir, { recursive: true });
  const n = rotors;
  const cols = ['t_s', 'x_m', 'y_m', 'z_m', 'vx_mps', 'vy_mps', 'vz_mps', 'phi_rad', 'theta_rad', 'psi_rad',
    'p_radps', 'q_radps', 'r_radps'];
  for (let k = 1; k <= n; k++) cols.push(`omega${k}_rpm`);
  for (let k = 1; k <= n; k++) cols.push(`omega${k}_cmd_rpm`);
  cols.push('thrust_N', 'mx_Nm', 'my_Nm', 'mz_Nm');
  for (let k = 1; k <= n; k++) cols.push(`fault${k}`);
  cols.push('wind_n_mps', 'wind_e_mps', 'wind_d_mps');
  if (controller) {
    cols.push('x_ref_m', 'y_ref_m', 'z_ref_m', 'phi_cmd_rad', 'theta_cmd_rad', 'psi_cmd_rad', 'ftc_mode');
    for (let k = 1; k <= n; k++) cols.push(`eff_hat${k}`);
  }
  for (let k = 0; k < extra; k++) cols.push(`telemetry${k}`);
  const lines = [cols.join(',')];
  const rows = Math.round(duration * rate) + 1;
  for (let i = 0; i < rows; i++) {
    const t = i / rate;
    const s = truth(t);
    const loss = fault && t >= fault.t ? fault.loss : 0;
    const v = [t, s.x, s.y, s.z, -R * W * Math.sin(W * t), R * W * Math.cos(W * t), -0.05, s.phi, s.theta, s.psi, 0, 0, 0];
    for (let k = 1; k <= n; k++) v.push(4400 + 300 * Math.sin(t + k) + (k === 1 ? 1400 * (loss > 0 ? 1 : 0) : 0));
    for (let k = 1; k <= n; k++) v.push(4400);
    v.push(15.7 + Math.sin(t), 0, 0, 0);
    for (let k = 1; k <= n; k++) v.push(k === 1 ? loss : 0);
    v.push(0, 0, 0);
    if (controller) {
      v.push(s.x + 0.02, s.y - 0.01, s.z, s.phi, s.theta, s.psi, t >= 5.3 ? 1 : 0);
      for (let k = 1; k <= n; k++) v.push(k === 1 && t >= 5.3 ? 0.62 : 1);
    }
    for (let k = 0; k < extra; k++) v.push(Math.sin(t * k));
    lines.push(v.map((x) => (Number.isInteger(x) ? String(x) : x.toPrecision(9))).join(','));
  }
  writeFileSync(join(dir, 'log.csv'), lines.join('\n') + '\n');
}

function vehicleYaml(positions, spins) {
  const items = positions.map((p, k) => `      - {position_m: [${p.map((c) => c.toFixed(4)).join(', ')}], spin: ${spins[k]}}`);
  return `name: {value: test, provenance: "browser test"}\nrotor_speed_min_rpm: {value: 1000, unit: rpm}\n` +
    `rotor_speed_max_rpm: {value: 6250, unit: rpm}\nrotors:\n  value:\n${items.join('\n')}\n  unit: m\n  provenance: "browser test"\n`;
}

const l = 0.25;
const quad = join(work, 'quad_run');
writeRun(quad, { rotors: 4, duration: 12, rate: 100, controller: true, fault: { t: 5, loss: 0.4 } });
// PX4 quad X: 1 front-right, 2 rear-left, 3 front-left, 4 rear-right.
const s2 = l / Math.SQRT2;
writeFileSync(join(quad, 'vehicle.yaml'), vehicleYaml([[s2, s2, 0], [-s2, -s2, 0], [s2, -s2, 0], [-s2, s2, 0]], ['ccw', 'ccw', 'cw', 'cw']));
writeFileSync(join(quad, 'metrics.json'), JSON.stringify({ status: 'completed', fault_onset_s: 5, detected_rotor: 1, detection_delay_s: 0.25 }));
writeFileSync(join(quad, 'events.csv'), 't_s,kind,detail\n5.3,mode_switch,nominal -> rotor 1 degraded\n');

const hexa = join(work, 'hexa_replay');
writeRun(hexa, { rotors: 6, duration: 12, rate: 100, controller: false, fault: null });
const hexPos = [...Array(6).keys()].map((k) => [0.3 * Math.cos((k * Math.PI) / 3), 0.3 * Math.sin((k * Math.PI) / 3), 0]);
writeFileSync(join(hexa, 'vehicle.yaml'), vehicleYaml(hexPos, ['cw', 'ccw', 'cw', 'ccw', 'cw', 'ccw']));
writeFileSync(join(hexa, 'summary.json'), JSON.stringify({ command: 'replay', status: 'completed', fault_onset_s: null }));

const long = join(work, 'long_400s');
writeRun(long, { rotors: 4, duration: 400, rate: 100, controller: true, fault: { t: 100, loss: 0.3 }, extra: 17 });

for (const dir of [quad, hexa, long]) execFileSync(rotorftc, ['view', dir], { stdio: ['ignore', 'ignore', 'inherit'] });

// ---------------------------------------------------------------------------------------------
let passed = 0, failed = 0;
function check(name, ok, detail = '') {
  if (ok) { passed++; console.log(`ok   ${name}`); } else { failed++; console.log(`FAIL ${name} ${detail}`); }
}

const BG = [0x1b, 0x22, 0x30];  // the scene's background colour
const isBg = (px, i) => Math.abs(px[i] - BG[0]) < 20 && Math.abs(px[i + 1] - BG[1]) < 20 && Math.abs(px[i + 2] - BG[2]) < 20;

/// Pixels of the rectangle r of a screenshot that are not the background, and distinct colours.
function contentOf(shot, r) {
  let content = 0, total = 0;
  const colours = new Set();
  for (let y = Math.max(0, Math.floor(r.y)); y < Math.min(shot.height, r.y + r.h); y++)
    for (let x = Math.max(0, Math.floor(r.x)); x < Math.min(shot.width, r.x + r.w); x++) {
      const i = (y * shot.width + x) * 4;
      total++;
      if (!isBg(shot.rgba, i)) content++;
      colours.add((shot.rgba[i] >> 3) << 10 | (shot.rgba[i + 1] >> 3) << 5 | (shot.rgba[i + 2] >> 3));
    }
  return { fraction: content / Math.max(total, 1), colours: colours.size };
}

function changedFraction(a, b, r) {
  let changed = 0, total = 0;
  for (let y = Math.max(0, Math.floor(r.y)); y < Math.min(a.height, r.y + r.h); y++)
    for (let x = Math.max(0, Math.floor(r.x)); x < Math.min(a.width, r.x + r.w); x++) {
      const i = (y * a.width + x) * 4;
      total++;
      if (Math.abs(a.rgba[i] - b.rgba[i]) + Math.abs(a.rgba[i + 1] - b.rgba[i + 1]) + Math.abs(a.rgba[i + 2] - b.rgba[i + 2]) > 30) changed++;
    }
  return changed / Math.max(total, 1);
}

const rectOf = (page, sel) => page.eval(`(() => { const r = document.querySelector(${JSON.stringify(sel)}).getBoundingClientRect(); return { x: r.left, y: r.top, w: r.width, h: r.height }; })()`);
async function clickOn(page, sel, fx = 0.5) {
  const r = await rectOf(page, sel);
  await page.click(r.x + fx * r.w, r.y + r.h / 2);
  await page.eval('new Promise((r) => requestAnimationFrame(() => r()))');
}

async function open(browser, dir, hash = '') {
  const page = await browser.newPage({ width: 1280, height: 720 });
  const t0 = Date.now();
  await page.goto(pathToFileURL(join(dir, 'view.html')).href + hash);
  await page.waitUntil('window.__viewer && window.__viewer.ready', 120000);
  page.openMs = Date.now() - t0;
  return page;
}

function pageIsClean(name, page) {
  check(`${name}: no console errors or exceptions`, page.errors.length === 0, page.errors.join(' | '));
  const outside = page.requests.filter((u) => !u.startsWith('file:') && !u.startsWith('data:') && !u.startsWith('blob:'));
  check(`${name}: nothing fetched but the file itself`, outside.length === 0, outside.join(' '));
}

const browser = await Browser.launch({ executable: chromium });
try {
  // ---- 4 rotors: a `run` directory ----
  {
    const page = await open(browser, quad);
    pageIsClean('quad', page);
    const canvas = await rectOf(page, '#scene');
    let shot = await page.screenshot();
    const c = contentOf(shot, canvas);
    check('quad: the 3D canvas is not blank', c.fraction > 0.01 && c.colours > 20, JSON.stringify(c));
    check('quad: four rotors', (await page.eval('__viewer.rotorCount')) === 4 &&
      (await page.eval('document.querySelectorAll("#rotor-table .rotor-row").length')) === 4);
    const ev = await page.eval('__viewer.events');
    const kinds = ev.map((e) => e.kind).join(',');
    check('quad: events are fault onset 5 s, detection 5.25 s, mode switch 5.3 s',
      kinds === 'fault_onset,fault_detected,mode_switch' && Math.abs(ev[0].t_s - 5) < 1e-9 &&
      Math.abs(ev[1].t_s - 5.25) < 1e-9 && Math.abs(ev[2].t_s - 5.3) < 1e-9, JSON.stringify(ev));
    check('quad: three markers on the timeline', (await page.eval('document.querySelectorAll("#markers .marker").length')) === 3);

    // Top view at t = 0 (yaw 0): north is up on the screen, east right. PX4 rotor 1 is front-right
    // (north-east of the centre), 2 rear-left, 3 front-left, 4 rear-right.
    await clickOn(page, '#cam-top');
    await page.eval('__viewer.setTime(0)');
    const centre = await page.eval('__viewer.vehicleScreen()');
    const rs = await page.eval('__viewer.rotorScreens()');
    const quadrant = rs.map((p) => [Math.sign(p.x - centre.x), Math.sign(centre.y - p.y)]);
    check('quad: top view puts rotor 1 NE, 2 SW, 3 NW, 4 SE (NED -> screen)',
      JSON.stringify(quadrant) === JSON.stringify([[1, 1], [-1, -1], [-1, 1], [1, -1]]), JSON.stringify(quadrant));

    // Yaw: at t = 2 pi s the log has psi = 0.3 rad, which turns the vehicle clockwise seen from
    // above, so rotor 1 moves from 45 deg east of north to 45 deg + 17.2 deg.
    const tYaw = 2 * Math.PI;
    await page.eval(`__viewer.setTime(${tYaw})`);
    const c2 = await page.eval('__viewer.vehicleScreen()');
    const r1 = (await page.eval('__viewer.rotorScreens()'))[0];
    const bearing = (Math.atan2(r1.x - c2.x, c2.y - r1.y) * 180) / Math.PI;
    const wantBearing = 45 + (truth(tYaw).psi * 180) / Math.PI;
    check('quad: yaw turns the vehicle clockwise seen from above (rotor 1 bearing)', Math.abs(bearing - wantBearing) < 2.5,
      `bearing ${bearing.toFixed(1)} deg, expected ${wantBearing.toFixed(1)} deg`);

    // Move the timeline as a user would: overview camera, then a click at 75% of the slider.
    await clickOn(page, '#cam-overview');
    await page.eval('__viewer.setTime(0)');
    const before = { shot: await page.screenshot(), screen: await page.eval('__viewer.vehicleScreen()') };
    await clickOn(page, '#slider', 0.75);
    const t = await page.eval('__viewer.time');
    const span = 12;
    check('quad: a click at 75% of the timeline seeks to about 75% of the flight', Math.abs(t - 0.75 * span) < 0.04 * span, `t = ${t}`);
    const ned = await page.eval('__viewer.positionNed()');
    const want = truth(t);
    const err = Math.hypot(ned[0] - want.x, ned[1] - want.y, ned[2] - want.z);
    check('quad: the vehicle is where the log says at that time (within 1 cm)', err < 0.01, `error ${err} m`);
    const after = { shot: await page.screenshot(), screen: await page.eval('__viewer.vehicleScreen()') };
    const moved = Math.hypot(after.screen.x - before.screen.x, after.screen.y - before.screen.y);
    check('quad: the vehicle moves on the screen (> 20 px)', moved > 20, `${moved.toFixed(1)} px`);
    const box = (p) => ({ x: p.x - 12, y: p.y - 12, w: 24, h: 24 });
    check('quad: the pixels where the vehicle now is have changed', changedFraction(before.shot, after.shot, box(after.screen)) > 0.2,
      `${changedFraction(before.shot, after.shot, box(after.screen))}`);
    check('quad: the pixels where the vehicle was have changed', changedFraction(before.shot, after.shot, box(before.screen)) > 0.2);
    check('quad: the rotor table shows rotor 1 faulty (effectiveness 0.60)',
      (await page.eval('document.querySelector("#rotor-table .rotor-row .eff").textContent')).startsWith('0.60'));

    // Play for a moment.
    await page.eval('__viewer.setTime(1)');
    await clickOn(page, '#play');
    await new Promise((r) => setTimeout(r, 600));
    const t2 = await page.eval('__viewer.time');
    await clickOn(page, '#play');
    check('quad: play advances the time and pause stops it', t2 > 1.05 && !(await page.eval('__viewer.playing')), `t = ${t2}`);
    await page.eval('__viewer.setCamera("follow"); __viewer.setTime(6)');
    shot = await page.screenshot();
    if (shots) { mkdirSync(shots, { recursive: true }); writeFileSync(join(shots, 'quad_run.png'), shot.png); }
  }

  // ---- 6 rotors: a `replay` directory (no reference, no controller columns) ----
  {
    const page = await open(browser, hexa, '#cam=top');
    pageIsClean('hexa', page);
    const canvas = await rectOf(page, '#scene');
    const shot = await page.screenshot();
    const c = contentOf(shot, canvas);
    check('hexa: the 3D canvas is not blank', c.fraction > 0.01 && c.colours > 20, JSON.stringify(c));
    check('hexa: six rotors in the page', (await page.eval('__viewer.rotorCount')) === 6 &&
      (await page.eval('__viewer.rotorMeshCount')) === 6 &&
      (await page.eval('document.querySelectorAll("#rotor-table .rotor-row").length')) === 6);
    const rs = await page.eval('__viewer.rotorScreens()');
    const centre = await page.eval('__viewer.vehicleScreen()');
    const d = rs.map((p) => Math.hypot(p.x - centre.x, p.y - centre.y));
    let minPair = Infinity;
    for (let a = 0; a < rs.length; a++) for (let b = a + 1; b < rs.length; b++) minPair = Math.min(minPair, Math.hypot(rs[a].x - rs[b].x, rs[a].y - rs[b].y));
    check('hexa: six distinct rotors around the centre, seen from above as a hexagon',
      minPair > 5 && Math.max(...d) / Math.min(...d) < 1.25 && Math.abs(minPair / Math.min(...d) - 1) < 0.25,
      `distances ${d.map((x) => x.toFixed(1))}, closest pair ${minPair.toFixed(1)}`);
    const drawn = rs.filter((p) => !isBg(shot.rgba, (Math.round(p.y) * shot.width + Math.round(p.x)) * 4)).length;
    check('hexa: each of the six rotors is drawn (not background at its hub)', drawn === 6, `${drawn} drawn`);
    const titles = await page.eval('[...document.querySelectorAll(".plot")].map((p) => p.getAttribute("aria-label"))');
    check('hexa: three plots, the position one saying there is no reference in a replay',
      titles.length === 3 && titles[0].includes('no reference'), JSON.stringify(titles));
    await page.eval('__viewer.setCamera("follow"); __viewer.setTime(4)');
    if (shots) writeFileSync(join(shots, 'hexa_replay.png'), (await page.screenshot()).png);
  }

  // ---- 400 s at 100 Hz, 4 rotors, no vehicle.yaml ----
  {
    const page = await open(browser, long);
    pageIsClean('long', page);
    const rows = await page.eval('__viewer.rows');
    check('long: all 40001 rows embedded', rows === 40001, `${rows}`);
    const notes = await page.eval('document.getElementById("notes").textContent');
    check('long: the page says the rotor layout is a guess', notes.includes('no vehicle.yaml'), notes);
    await clickOn(page, '#slider', 0.995);
    const t = await page.eval('__viewer.time');
    check('long: scrubbing reaches the end', t > 390, `t = ${t}`);
    const timings = await page.eval('JSON.stringify(__viewer.timings)');
    const size = statSync(join(long, 'view.html')).size;
    console.log(`info long: view.html ${(size / 1e6).toFixed(2)} MB, opened in ${page.openMs} ms, page timings ${timings}`);
  }
} catch (e) {
  check('no exception in the test', false, e.stack);
} finally {
  await browser.close();
}
console.log(`${passed} passed, ${failed} failed`);
process.exit(failed ? 1 : 0);
