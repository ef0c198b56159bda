// End-to-end test of the panel page in headless Chromium (Debian's), driven by playwright-core:
//   node e2e.cjs PLAYWRIGHT_DIR URL KIND SHOT_DIR [DOCS_IMG_DIR]
// Prints "ok - name" / "not ok - name" lines and "metric NAME VALUE" lines (tests/cli/panel_e2e.sh).
"use strict";
const fs = require("fs");
const os = require("os");
const path = require("path");
const [pwDir, url, kind, shotDir, docsDir] = process.argv.slice(2);
const { chromium } = require(path.resolve(pwDir, "node_modules", "playwright-core"));

let failures = 0;
const report = (name, cond, detail) => {
  if (cond) console.log("ok - " + kind + ": " + name);
  else { failures++; console.log("not ok - " + kind + ": " + name + (detail !== undefined ? " (" + String(detail).slice(0, 300) + ")" : "")); }
};
const metric = (name, value) => console.log("metric " + kind + " " + name + " " + value);
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

function parseLog(text) {
  const meta = {}, rows = [];
  let header = null;
  for (const line of text.split("\n")) {
    if (!line) continue;
    if (line.startsWith("# ")) { const i = line.indexOf(": "); meta[line.slice(2, i)] = line.slice(i + 2); }
    else if (!header) header = line.split(",");
    else rows.push(line.split(",").map(Number));
  }
  return { meta, header, rows };
}

async function waitFor(page, fn, arg, ms) {
  try { await page.waitForFunction(fn, arg, { timeout: ms }); return true; } catch (e) { return false; }
}

async function main() {
  const profile = fs.mkdtempSync(path.join(os.tmpdir(), "panel-e2e-chromium-"));
  // a fresh profile each run (launchPersistentContext passes it as --user-data-dir)
  const context = await chromium.launchPersistentContext(profile, {
    executablePath: "/usr/bin/chromium",
    args: ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
      "--disable-background-networking", "--disable-component-update", "--disable-sync"],
    viewport: { width: 1366, height: 768 }, acceptDownloads: true,
  });
  const page = await context.newPage();
  const errors = [];
  page.on("pageerror", (e) => errors.push(e.message));
  page.on("console", (m) => { if (m.type() === "error") errors.push(m.text()); });
  let loadBytes = 0;
  const loaded = [];
  page.on("response", async (r) => {
    if (r.url().includes("/api/events")) return;
    try { const b = await r.body(); loadBytes += b.length; loaded.push(r.url()); } catch (e) { /* streamed */ }
  });
  const t0 = Date.now();
  await page.goto(url, { waitUntil: "load" });
  const live = await waitFor(page, () => document.getElementById("link").textContent === "live", null, 10000);
  report("the page loads and the event stream connects", live, await page.textContent("#link"));
  metric("page_load_ms", Date.now() - t0);
  await sleep(300);
  metric("page_load_bytes_with_api", loadBytes);
  const pageBytes = await page.evaluate(async () => {
    let n = 0;
    for (const f of ["/", "/style.css", "/chart.js", "/flow.js", "/panel.js"]) n += (await (await fetch(f)).arrayBuffer()).byteLength;
    return n;
  });
  metric("page_bytes", pageBytes);
  const fits = await page.evaluate(() => ({ w: document.documentElement.scrollWidth, h: document.documentElement.scrollHeight }));
  report("readable at 1366x768 without scrolling the page", fits.w <= 1366 && fits.h <= 768, JSON.stringify(fits));

  // choose a configuration and start a cycle
  const config = kind === "hev" ? "parallel" : "bench_b";
  await page.selectOption("#config", config);
  await page.selectOption("#mode", "drive-cycle");
  await page.selectOption("#cycle", "udds");
  await page.fill("#scale", kind === "hev" ? "20" : "10");
  await page.click("#start");
  const running = await waitFor(page, () => window.panel.status && window.panel.status.state === "running", null, 5000);
  report("choosing a configuration and pressing start runs a cycle", running &&
    (await page.evaluate(() => window.panel.status.settings.config)) === config, await page.textContent("#message"));
  const before = await page.evaluate(() => ({ n: window.panel.stats.samples, f: window.panel.charts.map((c) => c.frames) }));
  await sleep(3000);
  const after = await page.evaluate(() => ({ n: window.panel.stats.samples, f: window.panel.charts.map((c) => c.frames),
    t: window.panel.stats.last.t_s, v: window.panel.stats.last.speed_mps }));
  const rate = (after.n - before.n) / 3;
  metric("sse_samples_per_s", rate.toFixed(1));
  report("telemetry at 20 Hz or more in the browser (" + rate.toFixed(1) + "/s)", rate >= 20, rate);
  // behaviour, not pace: every chart draws 20 more frames and the run passes t = 20 s, however
  // long a slow build or a loaded machine takes (the rate above is the measured figure)
  const moved = await waitFor(page, (b) => window.panel.charts.every((c, i) => c.frames > b[i] + 20), before.f, 30000);
  const ran = await waitFor(page, () => window.panel.stats.last.t_s > 20, null, 30000);
  const now = await page.evaluate(() => ({ f: window.panel.charts.map((c) => c.frames), t: window.panel.stats.last.t_s,
    v: window.panel.stats.last.speed_mps }));
  report("the charts move", moved, JSON.stringify([before.f, now.f]));
  report("the cycle runs (t = " + now.t.toFixed(1) + " s, speed " + now.v.toFixed(2) + " m/s)", ran, now.t);
  fs.mkdirSync(shotDir, { recursive: true });
  await page.screenshot({ path: path.join(shotDir, kind + "-cycle.png") });
  if (docsDir) await page.screenshot({ path: path.join(docsDir, "panel-" + kind + "-cycle.png") });

  // stop: the log appears, downloads and parses
  await page.click("#stop");
  const idle = await waitFor(page, () => window.panel.status.state === "idle", null, 10000);
  report("stop ends the run", idle);
  const linked = await waitFor(page, () => document.querySelector("#logs a.log-csv") !== null, null, 5000);
  report("the log is linked", linked);
  let log = { header: null, rows: [] };
  if (linked) {
    const [dl] = await Promise.all([page.waitForEvent("download"), page.click("#logs li:first-child a.log-csv")]);
    const file = path.join(shotDir, kind + "-log.csv");
    await dl.saveAs(file);
    log = parseLog(fs.readFileSync(file, "utf8"));
    report("the CSV log downloads and parses (" + log.rows.length + " rows)", log.header && log.rows.length > 100 &&
      log.rows.every((r) => r.length === log.header.length) && log.meta.configuration === config && log.meta.end === "stopped",
      JSON.stringify(log.meta));
    const [dx] = await Promise.all([page.waitForEvent("download"), page.click("#logs li:first-child a.log-xlsx")]);
    const xfile = path.join(shotDir, kind + "-log.xlsx");
    await dx.saveAs(xfile);
    const head = fs.readFileSync(xfile).subarray(0, 2).toString();
    report("the .xlsx workbook downloads", head === "PK", head);
  }

  // driver mode: the dial (small car) or the pedal (bench) changes the speed
  await page.selectOption("#mode", "driver");
  await page.fill("#scale", kind === "hev" ? "4" : "4");
  await page.click("#start");
  await waitFor(page, () => window.panel.status.state === "running" && !document.getElementById("dial").disabled, null, 5000);
  await sleep(800);
  const key = kind === "hev" ? "ref_mps" : "demand_nm";
  const target = kind === "hev" ? 0.7 : 0.3;
  const latency = await page.evaluate(([k, v]) => new Promise((resolve) => {
    const es = window.panel.es, before = window.panel.stats.last[k];
    const t0 = performance.now();
    const on = (e) => {
      const s = JSON.parse(e.data).s;
      if (Math.abs(s[k] - before) > 1e-3) { es.removeEventListener("sample", on); resolve(performance.now() - t0); }
    };
    es.addEventListener("sample", on);
    const d = document.getElementById("dial");
    d.value = String(v);
    d.dispatchEvent(new Event("input"));
    setTimeout(() => resolve(-1), 5000);
  }), [key, target]);
  metric("click_to_changed_sample_ms", latency.toFixed(1));
  report("the dial reaches the controller (first changed sample after " + latency.toFixed(0) + " ms)", latency >= 0 && latency < 1000, latency);
  // gated on simulated time, not on the wall clock: 12 s of the run (3 s of wall time at time
  // scale 4 when the simulation keeps pace; a slow build, ASan or a loaded machine take longer)
  const s0 = await page.evaluate(() => ({ t: window.panel.stats.last.t_s, v: window.panel.stats.last.speed_mps }));
  const simS = 12;
  const reached = await waitFor(page, (t) => window.panel.stats.last.t_s >= t, s0.t + simS, 60000);
  const s1 = await page.evaluate(() => ({ t: window.panel.stats.last.t_s, v: window.panel.stats.last.speed_mps }));
  report("the dial changes the speed in driver mode (" + s0.v.toFixed(2) + " -> " + s1.v.toFixed(2) + " m/s in " +
    (s1.t - s0.t).toFixed(1) + " simulated s)", reached && s1.v > s0.v + 0.5, JSON.stringify([s0, s1, reached]));
  await page.screenshot({ path: path.join(shotDir, kind + "-driver.png") });
  if (docsDir) await page.screenshot({ path: path.join(docsDir, "panel-" + kind + "-driver.png") });
  await page.click("#stop");
  await waitFor(page, () => window.panel.status.state === "idle", null, 10000);
  report("no script errors on the page", errors.length === 0, errors.join(" | "));
  await context.close();
  fs.rmSync(profile, { recursive: true, force: true });
}

main().then(() => process.exit(0), (e) => { console.log("not ok - " + kind + ": the browser test ran to its end (" + e.message.split("\n")[0] + ")"); process.exit(0); });
