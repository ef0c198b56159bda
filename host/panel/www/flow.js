// hevlab panel: the power-flow diagram (nodes and links; arrows sized by |P| and pointed by its sign). Canvas, no dependencies.
"use strict";

// A link's p(sample) is the power flowing from `a` to `b` (W); negative flows the other way.
const FLOW_LAYOUTS = {
  hev: {
    title: "Power flow (W)",
    nodes: {
      battery: { x: 0.12, y: 0.50, label: "Battery" },
      motor: { x: 0.45, y: 0.22, label: "Motor" },
      generator: { x: 0.45, y: 0.78, label: "Generator" },
      engine: { x: 0.85, y: 0.80, label: "Engine" },
      gear: { x: 0.72, y: 0.55, label: "Planetary" },
      wheels: { x: 0.88, y: 0.22, label: "Wheels" },
    },
    links: [
      { a: "battery", b: "motor", p: (s) => (s.pack_v ?? NaN) * (s.motor_a ?? NaN) },
      { a: "generator", b: "battery", p: (s) => -(s.pack_v ?? NaN) * (s.generator_a ?? NaN) },
      { a: "motor", b: "wheels", p: (s) => s.motor_w },
      { a: "engine", b: "gear", p: (s) => s.engine_w },
      { a: "gear", b: "generator", p: (s) => -s.generator_w },
      { a: "gear", b: "wheels", p: (s) => s.engine_w + s.generator_w },
    ],
    node_power: { battery: (s) => -s.battery_w, wheels: (s) => s.wheels_w },
  },
  bench: {
    title: "Power flow (W)",
    nodes: {
      battery: { x: 0.15, y: 0.15, label: "DC source" },
      dm: { x: 0.15, y: 0.70, label: "DM" },
      shaft: { x: 0.55, y: 0.70, label: "Vehicle" },
      dyno: { x: 0.88, y: 0.30, label: "Dyno" },
      brakes: { x: 0.88, y: 0.95, label: "Friction" },
    },
    links: [
      { a: "battery", b: "dm", p: (s) => -s.battery_w },
      { a: "dm", b: "shaft", p: (s) => s.dm_w },
      { a: "shaft", b: "dyno", p: (s) => -s.dyno_w },
      { a: "shaft", b: "brakes", p: (s) => -s.friction_w },
    ],
    node_power: { battery: (s) => -s.battery_w },
  },
};

class PowerFlow {
  constructor(canvas, kind) {
    this.canvas = canvas;
    this.layout = FLOW_LAYOUTS[kind] || FLOW_LAYOUTS.hev;
    this.sample = null;
    this.dirty = true;
  }
  update(sample) { this.sample = sample; this.dirty = true; }
  draw() {
    if (!this.dirty) return;
    this.dirty = false;
    const { g, w, h } = fitCanvas(this.canvas);
    g.font = "12px system-ui, sans-serif";
    g.fillStyle = "#111827"; g.textAlign = "left"; g.textBaseline = "alphabetic";
    g.fillText(this.layout.title, 8, 15);
    const s = this.sample || {};
    const pos = (n) => ({ x: 8 + n.x * (w - 16), y: 24 + n.y * (h - 40) });
    const links = this.layout.links.map((l) => ({ ...l, w: l.p(s) }));
    const maxP = Math.max(5, ...links.map((l) => (isFinite(l.w) ? Math.abs(l.w) : 0)));
    for (const l of links) {
      const A = pos(this.layout.nodes[l.a]), B = pos(this.layout.nodes[l.b]);
      const p = l.w, known = isFinite(p), active = known && Math.abs(p) >= 0.5;
      const width = active ? 2 + 12 * Math.abs(p) / maxP : 1.5;
      g.strokeStyle = !known ? "#d1d5db" : active ? (p > 0 ? "#2563eb" : "#059669") : "#9ca3af";
      g.lineWidth = width; g.setLineDash(known ? [] : [4, 4]);
      g.beginPath(); g.moveTo(A.x, A.y); g.lineTo(B.x, B.y); g.stroke(); g.setLineDash([]);
      const mx = (A.x + B.x) / 2, my = (A.y + B.y) / 2;
      if (active) { // arrow head at the middle, pointing with the power
        const dir = Math.atan2(B.y - A.y, B.x - A.x) + (p < 0 ? Math.PI : 0), k = 6 + width;
        g.fillStyle = g.strokeStyle; g.beginPath();
        g.moveTo(mx + k * Math.cos(dir), my + k * Math.sin(dir));
        g.lineTo(mx + k * Math.cos(dir + 2.5), my + k * Math.sin(dir + 2.5));
        g.lineTo(mx + k * Math.cos(dir - 2.5), my + k * Math.sin(dir - 2.5));
        g.fill();
      }
      g.fillStyle = "#374151"; g.textAlign = "center"; g.textBaseline = "bottom";
      g.fillText(known ? Math.abs(p).toFixed(Math.abs(p) >= 100 ? 0 : 1) : "n/a", mx, my - 8);
    }
    for (const [key, n] of Object.entries(this.layout.nodes)) {
      const P = pos(n);
      g.fillStyle = "#f9fafb"; g.strokeStyle = "#374151"; g.lineWidth = 1.5;
      g.beginPath(); g.roundRect ? g.roundRect(P.x - 38, P.y - 14, 76, 28, 6) : g.rect(P.x - 38, P.y - 14, 76, 28);
      g.fill(); g.stroke();
      g.fillStyle = "#111827"; g.textAlign = "center"; g.textBaseline = "middle";
      const np = this.layout.node_power[key];
      const v = np ? np(s) : NaN;
      g.fillText(n.label, P.x, isFinite(v) ? P.y - 5 : P.y);
      if (isFinite(v)) { g.fillStyle = "#4b5563"; g.fillText(v.toFixed(Math.abs(v) >= 100 ? 0 : 1), P.x, P.y + 7); }
    }
  }
}
window.PowerFlow = PowerFlow;
