// Linked 2D plots on canvases: a static layer drawn once per resize from min/max-decimated
// series (one bin per pixel column, so a 40k-row log costs as much as a 600-row one), and an
// overlay with the time cursor, redrawn every frame.

/// Min/max per bin over [t0, t1]: returns Float32Array [t, lo, hi] * bins (NaN for empty bins).
export function decimate(t, y, t0, t1, bins) {
  const out = new Float32Array(bins * 3).fill(NaN);
  const span = t1 - t0 || 1;
  for (let i = 0; i < t.length; i++) {
    const v = y[i];
    if (!Number.isFinite(v)) continue;
    let b = Math.floor(((t[i] - t0) / span) * bins);
    if (b < 0 || b >= bins) { if (b === bins) b = bins - 1; else continue; }
    const o = b * 3;
    if (Number.isNaN(out[o + 1])) { out[o] = t[i]; out[o + 1] = v; out[o + 2] = v; } else {
      if (v < out[o + 1]) out[o + 1] = v;
      if (v > out[o + 2]) out[o + 2] = v;
    }
  }
  return out;
}

export class Plot {
  /// spec: { title, unit, series: [{ label, color, values, dash }] }
  constructor(container, flight, spec, events, onSeek) {
    this.flight = flight;
    this.spec = spec;
    this.events = events;
    this.el = document.createElement('div');
    this.el.className = 'plot';
    this.el.setAttribute('aria-label', `${spec.title} [${spec.unit}]`);
    this.base = document.createElement('canvas');
    this.over = document.createElement('canvas');
    this.el.append(this.base, this.over);
    container.append(this.el);
    this.margin = { l: 52, r: 12, t: 18, b: 18 };
    this.time = flight.t0;
    const seek = (ev) => {
      const r = this.over.getBoundingClientRect();
      const u = (ev.clientX - r.left - this.margin.l) / (r.width - this.margin.l - this.margin.r);
      onSeek(flight.t0 + Math.min(Math.max(u, 0), 1) * (flight.t1 - flight.t0));
    };
    let down = false;
    this.over.addEventListener('pointerdown', (ev) => { down = true; this.over.setPointerCapture(ev.pointerId); seek(ev); });
    this.over.addEventListener('pointermove', (ev) => { if (down) seek(ev); });
    this.over.addEventListener('pointerup', () => { down = false; });
  }

  resize() {
    const dpr = window.devicePixelRatio || 1;
    const w = this.el.clientWidth, h = this.el.clientHeight;
    for (const c of [this.base, this.over]) { c.width = Math.max(1, Math.round(w * dpr)); c.height = Math.max(1, Math.round(h * dpr)); }
    this.dpr = dpr; this.w = w; this.h = h;
    this.drawBase();
    this.drawCursor(this.time);
  }

  x(t) { const f = this.flight; return this.margin.l + ((t - f.t0) / (f.t1 - f.t0 || 1)) * (this.w - this.margin.l - this.margin.r); }
  y(v) { return this.margin.t + (1 - (v - this.lo) / (this.hi - this.lo)) * (this.h - this.margin.t - this.margin.b); }

  drawBase() {
    const g = this.base.getContext('2d');
    const { flight, spec, margin } = this;
    g.setTransform(this.dpr, 0, 0, this.dpr, 0, 0);
    g.clearRect(0, 0, this.w, this.h);
    const bins = Math.max(16, Math.round(this.w - margin.l - margin.r));
    const dec = spec.series.map((s) => decimate(flight.t, s.values, flight.t0, flight.t1, bins));
    let lo = Infinity, hi = -Infinity;
    for (const d of dec) for (let b = 0; b < bins; b++) {
      if (d[b * 3 + 1] < lo) lo = d[b * 3 + 1];
      if (d[b * 3 + 2] > hi) hi = d[b * 3 + 2];
    }
    if (!Number.isFinite(lo)) { lo = 0; hi = 1; }
    if (hi - lo < 1e-9) { lo -= 0.5; hi += 0.5; }
    const pad = 0.06 * (hi - lo);
    this.lo = lo - pad; this.hi = hi + pad;

    g.fillStyle = '#171b21';
    g.fillRect(margin.l, margin.t, this.w - margin.l - margin.r, this.h - margin.t - margin.b);
    g.font = '11px DejaVu Sans, Arial, sans-serif';
    g.fillStyle = '#9fb0c3';
    g.textBaseline = 'middle';
    g.strokeStyle = '#2a313b';
    g.lineWidth = 1;
    for (const v of niceTicks(this.lo, this.hi, 4)) {
      const yy = Math.round(this.y(v)) + 0.5;
      g.beginPath(); g.moveTo(margin.l, yy); g.lineTo(this.w - margin.r, yy); g.stroke();
      g.textAlign = 'right';
      g.fillText(fmt(v), margin.l - 4, yy);
    }
    g.textAlign = 'center';
    g.textBaseline = 'top';
    const xt = niceTicks(flight.t0, flight.t1, 6);
    const xd = xt.length > 1 && xt[1] - xt[0] < 1 ? 1 : 0;
    xt.forEach((v, k) => {
      g.textAlign = k === xt.length - 1 && this.x(v) > this.w - margin.r - 12 ? 'right' : 'center';
      g.fillText(v.toFixed(xd) + (k === xt.length - 1 ? ' s' : ''), this.x(v), this.h - margin.b + 3);
    });
    // Events: fault onset, detection, mode switches.
    for (const e of this.events) {
      const xx = Math.round(this.x(e.t_s)) + 0.5;
      g.strokeStyle = e.color;
      g.setLineDash([4, 3]);
      g.beginPath(); g.moveTo(xx, margin.t); g.lineTo(xx, this.h - margin.b); g.stroke();
      g.setLineDash([]);
    }
    // Series.
    spec.series.forEach((s, k) => {
      const d = dec[k];
      g.strokeStyle = s.color;
      g.lineWidth = 1.3;
      g.setLineDash(s.dash ? [5, 3] : []);
      g.beginPath();
      let pen = false;
      for (let b = 0; b < bins; b++) {
        const tt = d[b * 3];
        if (Number.isNaN(tt)) { pen = false; continue; }
        const xx = this.x(tt);
        const y1 = this.y(d[b * 3 + 1]), y2 = this.y(d[b * 3 + 2]);
        if (!pen) { g.moveTo(xx, y1); pen = true; } else g.lineTo(xx, y1);
        if (y2 !== y1) g.lineTo(xx, y2);
      }
      g.stroke();
      g.setLineDash([]);
    });
    // Title and legend.
    g.textAlign = 'left';
    g.textBaseline = 'top';
    g.font = 'bold 11px DejaVu Sans, Arial, sans-serif';
    g.fillStyle = '#dde3ea';
    g.fillText(`${spec.title} [${spec.unit}]`, margin.l, 2);
    let lx = margin.l + g.measureText(`${spec.title} [${spec.unit}]`).width + 12;
    g.font = '11px DejaVu Sans, Arial, sans-serif';
    for (const s of spec.series) {
      if (lx > this.w - 40) break;
      g.fillStyle = s.color;
      g.fillRect(lx, 7, 12, 2);
      g.fillStyle = '#b8c4d2';
      g.fillText(s.label, lx + 15, 2);
      lx += 15 + g.measureText(s.label).width + 10;
    }
  }

  drawCursor(time) {
    this.time = time;
    const g = this.over.getContext('2d');
    g.setTransform(this.dpr, 0, 0, this.dpr, 0, 0);
    g.clearRect(0, 0, this.w, this.h);
    const xx = Math.round(this.x(time)) + 0.5;
    g.strokeStyle = '#ffffff';
    g.lineWidth = 1;
    g.beginPath(); g.moveTo(xx, this.margin.t); g.lineTo(xx, this.h - this.margin.b); g.stroke();
    // Values at the cursor.
    const i = this.spec.indexAt(time);
    g.font = '10px DejaVu Sans, Arial, sans-serif';
    g.textBaseline = 'top';
    const right = xx > this.w - 120;
    g.textAlign = right ? 'right' : 'left';
    this.spec.series.slice(0, 8).forEach((s, k) => {
      const v = s.values[i];
      if (!Number.isFinite(v)) return;
      g.fillStyle = s.color;
      g.beginPath(); g.arc(xx, this.y(v), 2.5, 0, 2 * Math.PI); g.fill();
      g.fillText(`${s.label} ${fmt(v)}`, xx + (right ? -4 : 4), this.margin.t + 2 + 11 * k);
    });
  }
}

function fmt(v) {
  const a = Math.abs(v);
  if (a >= 1000) return v.toFixed(0);
  if (a >= 10) return v.toFixed(1);
  if (a >= 1) return v.toFixed(2);
  if (a === 0) return '0';
  return v.toPrecision(2);
}

function niceTicks(lo, hi, n) {
  const span = hi - lo;
  if (!(span > 0)) return [lo];
  const raw = span / n;
  const mag = Math.pow(10, Math.floor(Math.log10(raw)));
  const step = [1, 2, 5, 10].map((m) => m * mag).find((s) => s >= raw) || raw;
  const out = [];
  for (let v = Math.ceil(lo / step) * step; v <= hi + 1e-9 * span; v += step) out.push(Math.abs(v) < 1e-12 * span ? 0 : v);
  return out;
}
