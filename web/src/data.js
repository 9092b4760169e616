// Decodes the flight data that `rotorftc view` embeds, and samples it at any time.
//
// Embedded format (written by src/rotorftc/viewer/viewer.cpp):
//   { format: "rotorftc-view-1", meta: {...}, columns: { name: { scale, v: [int deltas] } } }
// Each column is stored as integers: value[i] = scale * (v[0] + v[1] + ... + v[i]).

import { quatFromEuler } from './frames.js';

export function decodeColumn(col) {
  const n = col.v.length;
  const out = new Float64Array(n);
  let acc = 0;
  for (let i = 0; i < n; i++) {
    const d = col.v[i];
    if (d === null) { out[i] = NaN; continue; }
    acc += d;
    out[i] = acc * col.scale;
  }
  return out;
}

export function loadFlight(raw) {
  if (!raw || raw.format !== 'rotorftc-view-1') throw new Error('flight data: unknown format');
  const cols = {};
  for (const [name, col] of Object.entries(raw.columns)) cols[name] = decodeColumn(col);
  const t = cols.t_s;
  if (!t || t.length === 0) throw new Error('flight data: no rows');
  if (!cols.qw) {
    // Old logs have no quaternion: build it from the ZYX Euler angles.
    const n = t.length;
    cols.qw = new Float64Array(n); cols.qx = new Float64Array(n);
    cols.qy = new Float64Array(n); cols.qz = new Float64Array(n);
    for (let i = 0; i < n; i++) {
      const q = quatFromEuler(cols.phi_rad[i], cols.theta_rad[i], cols.psi_rad[i]);
      cols.qw[i] = q[0]; cols.qx[i] = q[1]; cols.qy[i] = q[2]; cols.qz[i] = q[3];
    }
  }
  const meta = raw.meta;
  const n = meta.rotor_count;
  const flight = {
    meta,
    cols,
    t,
    rows: t.length,
    t0: t[0],
    t1: t[t.length - 1],
    rotorCount: n,
    has(name) { return Object.prototype.hasOwnProperty.call(cols, name); },
  };
  flight.hasReference = flight.has('x_ref_m') && flight.has('y_ref_m') && flight.has('z_ref_m');
  flight.hasThrust = flight.has('thrust_N');
  return flight;
}

/// Index i with t[i] <= time < t[i+1] (clamped to [0, rows - 1]).
export function indexAt(t, time) {
  let lo = 0, hi = t.length - 1;
  if (time <= t[0]) return 0;
  if (time >= t[hi]) return hi;
  while (hi - lo > 1) {
    const mid = (lo + hi) >> 1;
    if (t[mid] <= time) lo = mid; else hi = mid;
  }
  return lo;
}

/// The state at `time`: position and attitude interpolated, rotors from the sample at or before.
export function sampleAt(flight, time) {
  const { cols, t } = flight;
  const i = indexAt(t, time);
  const j = Math.min(i + 1, t.length - 1);
  const span = t[j] - t[i];
  const a = span > 0 ? Math.min(Math.max((time - t[i]) / span, 0), 1) : 0;
  const lerp = (c) => c[i] + (c[j] - c[i]) * a;
  let qw = cols.qw[i], qx = cols.qx[i], qy = cols.qy[i], qz = cols.qz[i];
  let bw = cols.qw[j], bx = cols.qx[j], by = cols.qy[j], bz = cols.qz[j];
  if (qw * bw + qx * bx + qy * by + qz * bz < 0) { bw = -bw; bx = -bx; by = -by; bz = -bz; }
  qw += (bw - qw) * a; qx += (bx - qx) * a; qy += (by - qy) * a; qz += (bz - qz) * a;
  const qn = Math.hypot(qw, qx, qy, qz) || 1;
  const s = {
    index: i,
    time,
    pos: [lerp(cols.x_m), lerp(cols.y_m), lerp(cols.z_m)],
    q: [qw / qn, qx / qn, qy / qn, qz / qn],
    euler: [cols.phi_rad[i], cols.theta_rad[i], cols.psi_rad[i]],
    rpm: [],
    loss: [],
    effHat: [],
    thrust: flight.hasThrust ? cols.thrust_N[i] : NaN,
    mode: flight.has('ftc_mode') ? cols.ftc_mode[i] : NaN,
  };
  for (let k = 1; k <= flight.rotorCount; k++) {
    s.rpm.push(cols[`omega${k}_rpm`][i]);
    s.loss.push(flight.has(`fault${k}`) ? cols[`fault${k}`][i] : 0);
    s.effHat.push(flight.has(`eff_hat${k}`) ? cols[`eff_hat${k}`][i] : NaN);
  }
  return s;
}
