// rotorftc view: the page's entry point. Reads the embedded flight, builds the 3D view, the
// plots and the timeline, and exposes window.__viewer for tests and the video script.
import { loadFlight, sampleAt, indexAt } from './data.js';
import { Scene3D, speedGradientCss, speedColor } from './scene3d.js';
import { Plot } from './plots.js';

const PALETTE = ['#4e9cff', '#ff8a3d', '#4fd17a', '#ff5c7a', '#b58cff', '#c99a6b', '#ff8de0', '#b0b0b0'];
const EVENT_COLORS = { fault_onset: '#ff5c5c', fault_detected: '#ffb347', mode_switch: '#c77dff' };
const DEG = 180 / Math.PI;

function options() {
  const o = {};
  for (const part of (location.hash || '').replace(/^#/, '').split('&')) {
    if (!part) continue;
    const [k, v] = part.split('=');
    o[decodeURIComponent(k)] = v === undefined ? '1' : decodeURIComponent(v);
  }
  return o;
}

function eventLabel(e) {
  const names = { fault_onset: 'fault onset', fault_detected: 'fault detected', mode_switch: 'mode switch' };
  return (names[e.kind] || e.kind) + (e.detail ? `: ${e.detail}` : '') + ` (t = ${e.t_s.toFixed(2)} s)`;
}

function buildPlots(flight) {
  const c = flight.cols;
  const n = flight.rows;
  const at = (time) => indexAt(flight.t, time);
  const specs = [];
  if (flight.hasReference) {
    const en = new Float64Array(n), ee = new Float64Array(n), ed = new Float64Array(n), norm = new Float64Array(n);
    for (let i = 0; i < n; i++) {
      en[i] = c.x_m[i] - c.x_ref_m[i]; ee[i] = c.y_m[i] - c.y_ref_m[i]; ed[i] = c.z_m[i] - c.z_ref_m[i];
      norm[i] = Math.hypot(en[i], ee[i], ed[i]);
    }
    specs.push({ title: 'position error', unit: 'm', indexAt: at, series: [
      { label: '|e|', color: '#f2f2f2', values: norm },
      { label: 'north', color: PALETTE[0], values: en },
      { label: 'east', color: PALETTE[1], values: ee },
      { label: 'down', color: PALETTE[2], values: ed }] });
  } else {
    const alt = c.z_m.map((v) => -v);
    specs.push({ title: 'position (no reference in this log)', unit: 'm', indexAt: at, series: [
      { label: 'north', color: PALETTE[0], values: c.x_m },
      { label: 'east', color: PALETTE[1], values: c.y_m },
      { label: 'altitude', color: PALETTE[2], values: alt }] });
  }
  const rotorSeries = [];
  for (let k = 1; k <= flight.rotorCount; k++)
    rotorSeries.push({ label: `${k}`, color: PALETTE[(k - 1) % PALETTE.length], values: c[`omega${k}_rpm`] });
  specs.push({ title: 'rotor speeds', unit: 'rpm', indexAt: at, series: rotorSeries });
  const att = [];
  const names = [['phi_rad', 'roll'], ['theta_rad', 'pitch'], ['psi_rad', 'yaw']];
  names.forEach(([col, label], k) => att.push({ label, color: PALETTE[k], values: c[col].map((v) => v * DEG) }));
  names.forEach(([col, label], k) => {
    const cmd = col.replace('_rad', '_cmd_rad');
    if (flight.has(cmd)) att.push({ label: `${label} cmd`, color: PALETTE[k], dash: true, values: c[cmd].map((v) => v * DEG) });
  });
  specs.push({ title: 'attitude', unit: 'deg', indexAt: at, series: att });
  return specs;
}

function main() {
  const t0ms = performance.now();
  const raw = JSON.parse(document.getElementById('flight-data').textContent);
  const flight = loadFlight(raw);
  const timings = { parse_ms: performance.now() - t0ms };
  const meta = flight.meta;
  const opt = options();
  const events = (meta.events || []).map((e) => ({ ...e, color: EVENT_COLORS[e.kind] || '#9fb0c3' }));

  document.getElementById('subtitle').textContent =
    `${meta.run_name || ''} (${meta.source_kind}), ${flight.rotorCount} rotors, ${flight.rows} rows, ` +
    `t = ${flight.t0.toFixed(2)}..${flight.t1.toFixed(2)} s` + (meta.status ? `, ${meta.status}` : '');
  const notesEl = document.getElementById('notes');
  notesEl.textContent = (meta.notes || []).join('; ');
  notesEl.title = notesEl.textContent;

  const canvas = document.getElementById('scene');
  const view = new Scene3D(canvas, flight);
  timings.scene_ms = performance.now() - t0ms;

  // Rotor table and legend.
  const tbody = document.querySelector('#rotor-table tbody');
  const rows = [];
  for (let k = 0; k < flight.rotorCount; k++) {
    const tr = document.createElement('tr');
    tr.className = 'rotor-row';
    const spin = meta.rotors[k].spin || '';
    tr.innerHTML = `<td class="swatch">${k + 1} <small>${spin}</small></td><td class="rpm"></td><td class="eff"></td>`;
    tbody.append(tr);
    rows.push(tr);
  }
  document.getElementById('cb-bar').style.background = speedGradientCss();
  document.getElementById('cb-min').textContent = `${Math.round(meta.rpm_min)} rpm`;
  document.getElementById('cb-max').textContent = `${Math.round(meta.rpm_max)} rpm`;
  const legend = [['#ff9d5c', 'flown'], ['#ffe066', 'thrust']];
  if (flight.hasReference) legend.unshift(['#7fd4ff', 'reference']);
  for (const [k, col] of Object.entries(EVENT_COLORS)) if (events.some((e) => e.kind === k)) legend.push([col, k.replace('_', ' ')]);
  document.getElementById('legend').innerHTML = legend.map(([c, l]) => `<span><i style="background:${c}"></i>${l}</span>`).join('');

  // Timeline.
  const slider = document.getElementById('slider');
  const playBtn = document.getElementById('play');
  const speedSel = document.getElementById('speed');
  const timeLabel = document.getElementById('time-label');
  const steps = 10000;
  slider.max = String(steps);
  const markers = document.getElementById('markers');
  for (const e of events) {
    const m = document.createElement('div');
    m.className = `marker marker-${e.kind}`;
    m.style.left = `${(100 * (e.t_s - flight.t0)) / (flight.t1 - flight.t0 || 1)}%`;
    m.style.background = e.color;
    m.title = eventLabel(e);
    m.addEventListener('click', () => setTime(e.t_s));
    markers.append(m);
  }

  const plotsEl = document.getElementById('plots');
  let plots = [];
  if (opt.plots === '0') plotsEl.style.display = 'none';
  else plots = buildPlots(flight).map((s) => new Plot(plotsEl, flight, s, events, (t) => setTime(t)));

  const state = { time: flight.t0, playing: false, speed: 1, sample: null, lastFrame: 0, frames: 0 };

  function refreshDom(s) {
    document.getElementById('clock').textContent = `t = ${s.time.toFixed(2)} s`;
    timeLabel.textContent = `${s.time.toFixed(2)} / ${flight.t1.toFixed(2)} s`;
    const past = events.filter((e) => e.t_s <= s.time);
    const modeTxt = Number.isFinite(s.mode) ? `mode ${s.mode}` : '';
    const lastEv = past.length ? eventLabel(past[past.length - 1]) : '';
    document.getElementById('mode').textContent = [modeTxt, lastEv].filter(Boolean).join(' | ');
    rows.forEach((tr, k) => {
      const u = meta.rpm_max > meta.rpm_min ? (s.rpm[k] - meta.rpm_min) / (meta.rpm_max - meta.rpm_min) : 0.5;
      const c = speedColor(u).map((v) => Math.round(v * 255));
      tr.children[0].style.borderLeft = `10px solid rgb(${c.join(',')})`;
      tr.children[1].textContent = Number.isFinite(s.rpm[k]) ? s.rpm[k].toFixed(0) : '-';
      const e = 1 - s.loss[k];
      const est = Number.isFinite(s.effHat[k]) ? ` (est ${s.effHat[k].toFixed(2)})` : '';
      tr.children[2].textContent = `${e.toFixed(2)}${est}`;
      tr.children[2].className = s.loss[k] > 1e-6 ? 'eff faulty' : 'eff';
    });
  }

  function setTime(t, fromSlider) {
    state.time = Math.min(Math.max(t, flight.t0), flight.t1);
    state.sample = sampleAt(flight, state.time);
    view.update(state.sample);
    if (!fromSlider) slider.value = String(Math.round(((state.time - flight.t0) / (flight.t1 - flight.t0 || 1)) * steps));
    refreshDom(state.sample);
    for (const p of plots) p.drawCursor(state.time);
  }

  function setPlaying(on) {
    state.playing = on;
    if (on && state.time >= flight.t1) setTime(flight.t0);
    playBtn.textContent = on ? 'pause' : 'play';
    state.lastFrame = performance.now();
  }

  slider.addEventListener('input', () => setTime(flight.t0 + (Number(slider.value) / steps) * (flight.t1 - flight.t0), true));
  playBtn.addEventListener('click', () => setPlaying(!state.playing));
  speedSel.addEventListener('change', () => { state.speed = Number(speedSel.value); });
  window.addEventListener('keydown', (ev) => {
    if (ev.code === 'Space' && ev.target.tagName !== 'SELECT') { ev.preventDefault(); setPlaying(!state.playing); }
  });

  const camButtons = { follow: 'cam-follow', overview: 'cam-overview', top: 'cam-top' };
  function setCamera(mode) {
    view.setVehicleScale(mode === 'follow' ? 1 : Number(opt.scale || 2));
    view.setCameraMode(mode);
    for (const [m, id] of Object.entries(camButtons)) document.getElementById(id).classList.toggle('active', m === mode);
  }
  for (const [m, id] of Object.entries(camButtons)) document.getElementById(id).addEventListener('click', () => setCamera(m));

  function resize() {
    view.resize();
    for (const p of plots) p.resize();
  }
  window.addEventListener('resize', resize);

  if (opt.speed) { state.speed = Number(opt.speed); speedSel.value = opt.speed; }
  timings.dom_ms = performance.now() - t0ms;
  resize();
  timings.plots_ms = performance.now() - t0ms;
  setTime(opt.t !== undefined ? Number(opt.t) : flight.t0);
  setCamera(camButtons[opt.cam] ? opt.cam : 'follow');
  setTime(state.time);
  view.render();
  timings.first_render_ms = performance.now() - t0ms;

  function frame(now) {
    if (state.playing) {
      const dt = Math.min((now - state.lastFrame) / 1000, 0.5);  // a stalled tab does not jump far
      const t = state.time + dt * state.speed;
      if (t >= flight.t1) { setTime(flight.t1); setPlaying(false); } else setTime(t);
    }
    state.lastFrame = now;
    if (view.dirty) { view.render(); state.frames++; }
    requestAnimationFrame(frame);
  }
  requestAnimationFrame(frame);
  if (opt.play === '1') setPlaying(true);

  const bodyPoint = (k) => meta.rotors[k].position_m;
  window.__viewer = {
    ready: true,
    loadMs: performance.now() - t0ms,
    timings,
    rows: flight.rows,
    t0: flight.t0,
    t1: flight.t1,
    rotorCount: flight.rotorCount,
    rotorMeshCount: view.rotorMeshes.length,
    events: events.map((e) => ({ t_s: e.t_s, kind: e.kind, detail: e.detail })),
    get time() { return state.time; },
    get playing() { return state.playing; },
    setTime(t) { setTime(t); view.render(); return state.time; },
    play() { setPlaying(true); },
    pause() { setPlaying(false); },
    setCamera(m) { setCamera(m); view.render(); },
    renderNow() { view.render(); },
    positionNed() { return state.sample.pos.slice(); },
    vehicleScreen() { return view.screenOfBody(0, 0, 0); },
    rotorScreens() {
      return view.rotorMeshes.map((m) => {
        const w = m.getWorldPosition(m.position.clone());
        return view.screenOfThree(w);
      });
    },
    rotorBody: bodyPoint,
  };
}

try {
  main();
} catch (e) {
  console.error(`rotorftc view: ${e && e.stack ? e.stack : e}`);
  document.body.insertAdjacentHTML('afterbegin', `<pre style="color:#ff6b6b">rotorftc view failed: ${String(e)}</pre>`);
}
