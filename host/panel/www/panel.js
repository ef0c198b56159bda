// hevlab panel: the page's logic (source choices, run control, SSE telemetry into charts, flow, faults, logs).
"use strict";

const $ = (id) => document.getElementById(id);
const token = new URLSearchParams(location.search).get("token");

const CHARTS = {
  hev: [
    { title: "Vehicle speed", unit: "m/s", series: [
      { key: "ref_mps", label: "commanded", color: "#9ca3af" }, { key: "speed_mps", label: "actual", color: "#2563eb" }] },
    { title: "Component speeds", unit: "rpm", series: [
      { key: "motor_rpm", label: "motor", color: "#2563eb" }, { key: "engine_rpm", label: "engine", color: "#dc2626" },
      { key: "generator_rpm", label: "generator", color: "#059669" }] },
    { title: "Currents (+ consuming)", unit: "A", series: [
      { key: "motor_a", label: "motor", color: "#2563eb" }, { key: "generator_a", label: "generator", color: "#059669" },
      { key: "battery_a", label: "battery", color: "#d97706" }] },
    { title: "State of charge", unit: "", series: [
      { key: "soc_vcu_frac", label: "VCU", color: "#7c3aed" }, { key: "soc_true_frac", label: "true", color: "#9ca3af" }] },
  ],
  bench: [
    { title: "Vehicle speed", unit: "m/s", series: [
      { key: "speed_ref_mps", label: "commanded", color: "#9ca3af" }, { key: "speed_mps", label: "actual", color: "#2563eb" }] },
    { title: "DM and dyno torque", unit: "N m", series: [
      { key: "dm_torque_nm", label: "DM", color: "#2563eb" }, { key: "dyno_torque_nm", label: "dyno", color: "#dc2626" }] },
    { title: "Braking torque", unit: "N m", series: [
      { key: "regen_torque_nm", label: "regen", color: "#059669" }, { key: "friction_torque_nm", label: "friction", color: "#d97706" }] },
    { title: "DC source", unit: "A", series: [{ key: "dc_current_a", label: "current", color: "#7c3aed" }] },
  ],
};
const READOUT = {
  hev: [["speed_mps", "speed", "m/s"], ["ref_mps", "commanded", "m/s"], ["motor_rpm", "motor", "rpm"],
    ["engine_rpm", "engine", "rpm"], ["generator_rpm", "generator", "rpm"], ["pack_v", "pack", "V"],
    ["battery_a", "battery", "A"], ["soc_vcu_frac", "SOC", ""], ["throttle_frac", "throttle", ""],
    ["generator_duty_frac", "generator duty", ""], ["fuel_g", "fuel", "g"]],
  bench: [["speed_mps", "speed", "m/s"], ["speed_ref_mps", "commanded", "m/s"], ["dm_torque_nm", "DM torque", "N m"],
    ["dyno_torque_nm", "dyno torque", "N m"], ["regen_torque_nm", "regen", "N m"], ["friction_torque_nm", "friction", "N m"],
    ["dc_voltage_v", "DC voltage", "V"], ["dc_current_a", "DC current", "A"], ["consumed_wh", "consumed", "Wh"],
    ["recovered_wh", "recovered", "Wh"], ["friction_wh", "friction energy", "Wh"]],
};
const VCU_FLAGS = [[1 << 0, "speed limited (reference beyond the motor's top speed)"], [1 << 1, "BATTERY EMPTY: motor held at 0"],
  [1 << 2, "SOC clamped"], [1 << 3, "ENGINE FAULT: start failed or stalled"], [1 << 4, "generator converter at its duty limit"]];
const BOARD_FAULTS = [[0x1, "DEAD-MAN: no frame from the PC"], [0x2, "watchdog reset"], [0x4, "speed board not answering"],
  [0x8, "gear-lock jumpers do not match the configuration"], [0x10, "OVERSPEED"], [0x20, "pack voltage out of its window"],
  [0x40, "control step overrun"], [0x80, "EEPROM settings invalid: defaults in use"],
  [0x100, "no drive cycle in EEPROM (load one: hevlab hev monitor --load-cycle)"]];
const DRIVE_STATES = ["not ready", "switch-on disabled", "ready", "switched on", "enabled", "quick stop", "fault reaction", "FAULT"];

const panel = { source: null, status: null, charts: [], flow: null, es: null,
  stats: { events: 0, samples: 0, states: 0, last: null, rate: 0 } };
window.panel = panel;

async function api(path, body) {
  const opt = body ? { method: "POST", headers: { "Content-Type": "application/json" }, body: JSON.stringify(body) } : {};
  if (body && token) opt.headers["X-Hevlab-Token"] = token;
  const r = await fetch(path, opt);
  const j = await r.json().catch(() => ({ ok: false, error: "HTTP " + r.status }));
  if (!r.ok) throw new Error(j.error || "HTTP " + r.status);
  return j;
}

function fillSelect(sel, names) {
  sel.innerHTML = "";
  for (const n of names) { const o = document.createElement("option"); o.value = o.textContent = n; sel.appendChild(o); }
}

function settingsFromControls() {
  const s = { config: $("config").value, mode: $("mode").value, cycle: $("cycle").value };
  const a = panel.source.settings_apply;
  if (a.soc_window) s.soc_window = [parseFloat($("soc-lo").value), parseFloat($("soc-hi").value)];
  if (a.cs_level) s.cs_level = parseFloat($("cs").value);
  if (a.braking_model) s.braking_model = $("braking").checked;
  if (a.time_scale) s.time_scale = parseFloat($("scale").value);
  return s;
}

function showSettings(s) {
  $("config").value = s.config; $("mode").value = s.mode; $("cycle").value = s.cycle;
  $("soc-lo").value = s.soc_window[0].toFixed(2); $("soc-hi").value = s.soc_window[1].toFixed(2);
  $("cs").value = s.cs_level.toFixed(2); $("braking").checked = s.braking_model; $("scale").value = s.time_scale;
}

function message(text) { $("message").textContent = text || ""; }

function setState(st) {
  const prev = panel.status;
  if (prev && st.version < prev.version) return; // an answer older than an event already seen
  panel.status = st;
  panel.stats.states++;
  const el = $("state");
  el.textContent = st.state; el.className = "pill state-" + st.state;
  const running = st.state !== "idle";
  $("start").disabled = running; $("stop").disabled = st.state !== "running";
  for (const id of ["config", "mode", "cycle", "soc-lo", "soc-hi", "cs", "braking", "scale"]) $(id).disabled = running;
  $("dial").disabled = !(st.state === "running" && st.settings.mode === "driver");
  if (!running) showSettings(st.settings);
  $("cycle-row").style.display = st.settings.mode === "driver" ? "none" : "";
  if (st.last_run) $("run-id").textContent = st.last_run.id;
  if (!prev || !prev.last_run || !st.last_run || prev.last_run.id !== st.last_run.id ||
      prev.last_run.finished !== st.last_run.finished) {
    if (st.state === "running" && st.last_run && (!prev || !prev.last_run || prev.last_run.id !== st.last_run.id))
      for (const c of panel.charts) c.clear();
    refreshLogs();
  }
  showFaults();
}

async function refreshLogs() {
  const j = await api("/api/runs").catch(() => null);
  if (!j) return;
  const ul = $("logs");
  ul.innerHTML = "";
  if (!j.runs.length) { ul.innerHTML = '<li class="none">no runs yet</li>'; return; }
  for (const r of j.runs.slice().reverse()) {
    const li = document.createElement("li");
    const what = `#${r.id} ${r.settings.config} ${r.settings.mode}` + (r.settings.mode === "driver" ? "" : " " + r.settings.cycle);
    li.textContent = what + (r.finished ? ` (${r.end}, ${r.rows} rows)` : " (running)");
    for (const [ext, url] of [["CSV", r.csv], ["XLSX", r.xlsx]]) {
      const a = document.createElement("a");
      a.href = url; a.textContent = ext; a.download = ""; a.className = "log-" + ext.toLowerCase();
      li.appendChild(a);
    }
    ul.appendChild(li);
  }
}

function showFaults() {
  const list = [];
  const s = panel.stats.last;
  const st = panel.status;
  if (s && panel.source.kind === "hev" && st && st.state !== "idle") {
    const board = !panel.source.source.startsWith("sim:");
    for (const [bit, text] of board ? BOARD_FAULTS : VCU_FLAGS) if (s.vcu_flags & bit) list.push(text);
  }
  if (s && panel.source.kind === "bench" && st && st.state !== "idle") {
    if (s.dm_state !== 4) list.push(`DM drive ${DRIVE_STATES[s.dm_state] || s.dm_state}` + (s.dm_fault_code ? ` (0x${s.dm_fault_code.toString(16)})` : ""));
    if (s.dyno_state !== 4) list.push(`dyno drive ${DRIVE_STATES[s.dyno_state] || s.dyno_state}` + (s.dyno_fault_code ? ` (0x${s.dyno_fault_code.toString(16)})` : ""));
  }
  const lr = st && st.last_run;
  if (lr && lr.finished && (lr.end === "fault" || lr.end === "error")) list.push(`run #${lr.id} ${lr.end.toUpperCase()}: ${lr.detail}`);
  const ul = $("faults");
  ul.innerHTML = "";
  if (!list.length) { ul.innerHTML = '<li class="none">none</li>'; return; }
  for (const t of list) { const li = document.createElement("li"); li.textContent = t; ul.appendChild(li); }
}

function onSample(d) {
  const s = d.s;
  panel.stats.samples++;
  panel.stats.last = s;
  for (const c of panel.charts) c.push(s.t_s, s);
  panel.flow.update(s);
  $("elapsed").textContent = s.t_s.toFixed(1);
  $("e-out").textContent = d.energy_out_wh.toFixed(3);
  $("e-in").textContent = d.energy_in_wh.toFixed(3);
  if (panel.source.kind === "hev") $("e-extra").textContent = isFinite(s.fuel_g) && s.fuel_g !== null ? s.fuel_g.toFixed(2) : "n/a";
  else $("e-extra").textContent = s.friction_wh.toFixed(3);
  const rows = READOUT[panel.source.kind].map(([k, label, unit]) => {
    const v = s[k];
    return `<tr><td>${label}</td><td>${v === null || v === undefined ? "n/a" : (+v).toFixed(Math.abs(v) >= 100 ? 0 : 3)} ${unit}</td></tr>`;
  });
  $("readout").innerHTML = "<table>" + rows.join("") + "</table>";
  showFaults();
}

function connect() {
  const es = new EventSource("/api/events");
  panel.es = es;
  es.onopen = () => { $("link").textContent = "live"; $("link").className = "pill link-up"; };
  es.onerror = () => { $("link").textContent = "reconnecting"; $("link").className = "pill link-down"; };
  es.addEventListener("state", (e) => { panel.stats.events++; setState(JSON.parse(e.data)); });
  es.addEventListener("sample", (e) => { panel.stats.events++; onSample(JSON.parse(e.data)); });
}

let dialTimer = null, dialPending = null;
function sendDial() {
  if (dialPending === null) { dialTimer = null; return; }
  const v = dialPending; dialPending = null;
  api("/api/command", { command: "dial", value: v }).catch((e) => message(e.message));
  dialTimer = setTimeout(sendDial, 50); // at most 20 dial commands a second
}

function frame() {
  for (const c of panel.charts) c.draw();
  panel.flow.draw();
  requestAnimationFrame(frame);
}

async function main() {
  panel.source = await api("/api/source");
  const src = panel.source;
  $("source").textContent = src.source;
  fillSelect($("config"), src.configs); fillSelect($("mode"), src.modes); fillSelect($("cycle"), src.cycles);
  const a = src.settings_apply;
  $("soc-row").style.display = a.soc_window ? "" : "none";
  $("cs-row").style.display = a.cs_level ? "" : "none";
  $("brake-row").style.display = a.braking_model ? "" : "none";
  $("scale-row").style.display = a.time_scale ? "" : "none";
  $("dial-label").textContent = src.dial.label;
  $("dial").min = src.dial.min; $("dial").max = src.dial.max;
  $("dial-unit").textContent = `(full scale ${src.dial.full_scale.toFixed(2)} ${src.dial.unit})`;
  if (src.kind === "bench") { $("e-extra-name").textContent = "friction"; $("e-extra-unit").textContent = "Wh"; }
  CHARTS[src.kind].forEach((o, i) => panel.charts.push(new StripChart($("chart" + i), { ...o, window_s: 60 })));
  panel.flow = new PowerFlow($("flow"), src.kind);
  setState(await api("/api/status"));
  $("start").onclick = async () => {
    message("");
    try { setState(await api("/api/command", { command: "start", ...settingsFromControls() })); }
    catch (e) { message(e.message); }
  };
  $("stop").onclick = async () => {
    try { setState(await api("/api/command", { command: "stop" })); } catch (e) { message(e.message); }
  };
  $("dial").oninput = () => {
    const v = parseFloat($("dial").value);
    $("dial-value").textContent = v.toFixed(2);
    dialPending = v;
    if (!dialTimer) sendDial();
  };
  setInterval(() => { panel.stats.rate = panel.stats.samples - (panel.stats.prevSamples || 0);
    panel.stats.prevSamples = panel.stats.samples; $("rate").textContent = panel.stats.rate; }, 1000);
  connect();
  requestAnimationFrame(frame);
}
main().catch((e) => message("cannot load the panel: " + e.message));
