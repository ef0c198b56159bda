// hevlab panel: a small canvas strip chart (time window, several series, autoscaled y, legend). No dependencies.
"use strict";

// Sizes a canvas to its box at the screen's pixel ratio and clears it: {g, w, h} in CSS pixels.
function fitCanvas(c) {
  const dpr = window.devicePixelRatio || 1, w = c.clientWidth, h = c.clientHeight;
  if (c.width !== Math.round(w * dpr) || c.height !== Math.round(h * dpr)) {
    c.width = Math.round(w * dpr); c.height = Math.round(h * dpr);
  }
  const g = c.getContext("2d");
  g.setTransform(dpr, 0, 0, dpr, 0, 0);
  g.clearRect(0, 0, w, h);
  return { g, w, h };
}

class StripChart {
  // canvas: <canvas>; opts: {title, unit, window_s, series: [{key, label, color}]}
  constructor(canvas, opts) {
    this.canvas = canvas;
    this.title = opts.title;
    this.unit = opts.unit || "";
    this.windowS = opts.window_s || 60;
    this.series = opts.series.map((s) => ({ ...s, t: [], v: [] }));
    this.dirty = true;
    this.frames = 0; // redraws (the browser test reads it: the charts move)
  }
  clear() {
    for (const s of this.series) { s.t.length = 0; s.v.length = 0; }
    this.dirty = true;
  }
  push(t, sample) {
    for (const s of this.series) {
      const v = sample[s.key];
      if (v === null || v === undefined || !isFinite(v)) continue;
      s.t.push(t); s.v.push(v);
      // keep a little more than the window
      while (s.t.length > 2 && s.t[0] < t - this.windowS * 1.1) { s.t.shift(); s.v.shift(); }
    }
    this.latest = t;
    this.dirty = true;
  }
  static niceStep(range, count) {
    const raw = range / Math.max(count, 1);
    const mag = Math.pow(10, Math.floor(Math.log10(raw)));
    const f = raw / mag;
    return (f < 1.5 ? 1 : f < 3 ? 2 : f < 7 ? 5 : 10) * mag;
  }
  draw() {
    if (!this.dirty) return;
    this.dirty = false;
    this.frames++;
    const { g, w, h } = fitCanvas(this.canvas);
    const L = 46, R = 8, T = 36, B = 20, pw = w - L - R, ph = h - T - B;
    g.font = "12px system-ui, sans-serif";
    g.fillStyle = "#111827";
    g.textAlign = "left"; g.textBaseline = "alphabetic";
    g.fillText(this.title + (this.unit ? " (" + this.unit + ")" : ""), L, 15);
    const tEnd = this.latest === undefined ? this.windowS : Math.max(this.latest, this.windowS);
    const tStart = tEnd - this.windowS;
    let lo = Infinity, hi = -Infinity;
    for (const s of this.series)
      for (let i = 0; i < s.v.length; i++) if (s.t[i] >= tStart) { lo = Math.min(lo, s.v[i]); hi = Math.max(hi, s.v[i]); }
    if (!isFinite(lo)) { lo = 0; hi = 1; }
    if (hi - lo < 1e-6) { hi += 0.5; lo -= 0.5; }
    const pad = (hi - lo) * 0.08; lo -= pad; hi += pad;
    const step = StripChart.niceStep(hi - lo, Math.max(2, Math.floor(ph / 40)));
    const x = (t) => L + ((t - tStart) / this.windowS) * pw;
    const y = (v) => T + ph - ((v - lo) / (hi - lo)) * ph;
    g.strokeStyle = "#e5e7eb"; g.fillStyle = "#6b7280"; g.lineWidth = 1;
    g.textAlign = "right"; g.textBaseline = "middle";
    for (let v = Math.ceil(lo / step) * step; v <= hi; v += step) {
      g.beginPath(); g.moveTo(L, y(v)); g.lineTo(L + pw, y(v)); g.stroke();
      g.fillText(Math.abs(step) >= 1 ? v.toFixed(0) : v.toFixed(Math.min(3, -Math.floor(Math.log10(step)))), L - 4, y(v));
    }
    g.textAlign = "center"; g.textBaseline = "top";
    const tStep = StripChart.niceStep(this.windowS, 6);
    for (let t = Math.ceil(tStart / tStep) * tStep; t <= tEnd; t += tStep) {
      g.beginPath(); g.moveTo(x(t), T); g.lineTo(x(t), T + ph); g.stroke();
      g.fillText(t.toFixed(0) + " s", x(t), T + ph + 3);
    }
    g.strokeStyle = "#9ca3af"; g.strokeRect(L, T, pw, ph);
    g.save(); g.beginPath(); g.rect(L, T, pw, ph); g.clip();
    for (const s of this.series) {
      g.strokeStyle = s.color; g.lineWidth = 1.6; g.beginPath();
      let first = true;
      for (let i = 0; i < s.t.length; i++) {
        if (s.t[i] < tStart - 1) continue;
        if (first) { g.moveTo(x(s.t[i]), y(s.v[i])); first = false; } else g.lineTo(x(s.t[i]), y(s.v[i]));
      }
      g.stroke();
    }
    g.restore();
    // legend, top right
    g.textAlign = "right"; g.textBaseline = "alphabetic";
    let lx = L + pw;
    for (let i = this.series.length - 1; i >= 0; i--) {
      const s = this.series[i];
      const last = s.v.length ? s.v[s.v.length - 1] : NaN;
      const text = s.label + (isFinite(last) ? " " + last.toFixed(Math.abs(last) >= 100 ? 0 : 2) : "");
      g.fillStyle = "#111827"; g.fillText(text, lx, 31);
      const tw = g.measureText(text).width;
      g.fillStyle = s.color; g.fillRect(lx - tw - 12, 24, 9, 7);
      lx -= tw + 20;
    }
  }
}
window.StripChart = StripChart;
window.fitCanvas = fitCanvas;
