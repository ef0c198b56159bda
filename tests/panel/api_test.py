#!/usr/bin/env python3
"""API tests of `hevlab panel` (docs/panel.md) over 127.0.0.1 only: every endpoint, the bad requests,
the logs. Prints "ok - name" / "not ok - name" lines (tests/cli/lib/common.sh convention).
  api_test.py HEVLAB SCRATCH_DIR"""
import csv
import http.client
import io
import json
import os
import re
import signal
import subprocess
import sys
import time
import zipfile

HEVLAB, SCRATCH = sys.argv[1], sys.argv[2]
TOKEN = "panel-test-token-0123456789"
failures = 0


def report(name, cond, detail=""):
    global failures
    if cond:
        print("ok - " + name)
    else:
        failures += 1
        print("not ok - " + name + (" (" + str(detail)[:300] + ")" if detail else ""))
    sys.stdout.flush()


class Panel:
    def __init__(self, source, *extra, runs="runs"):
        self.runs = os.path.join(SCRATCH, runs)
        self.out = open(os.path.join(SCRATCH, runs + ".out"), "w+")
        self.proc = subprocess.Popen([HEVLAB, "panel", "--source", source, "--listen", "127.0.0.1:0",
                                      "--runs", self.runs, "--seconds", "110", *extra],
                                     stdout=self.out, stderr=subprocess.PIPE, text=True)
        self.port = None
        for _ in range(100):
            self.out.seek(0)
            m = re.match(r"panel: http://127\.0\.0\.1:(\d+)/", self.out.readline())
            if m:
                self.port = int(m.group(1))
                break
            time.sleep(0.05)
        if self.port is None:
            raise RuntimeError("the panel did not start: " + self.proc.stderr.read() if self.proc.poll() is not None else "no URL")

    def req(self, method, path, body=None, headers=None, timeout=10):
        c = http.client.HTTPConnection("127.0.0.1", self.port, timeout=timeout)
        c.request(method, path, body=body, headers=headers or {})
        r = c.getresponse()
        data = r.read()
        c.close()
        return r.status, r.getheader("Content-Type") or "", data

    def cmd(self, obj, token=TOKEN, ctype="application/json", raw=None):
        h = {"Content-Type": ctype}
        if token:
            h["X-Hevlab-Token"] = token
        body = raw if raw is not None else json.dumps(obj)
        return self.req("POST", "/api/command", body, h)

    def status(self):
        return json.loads(self.req("GET", "/api/status")[2])

    def wait_state(self, want, seconds=10):
        end = time.time() + seconds
        while time.time() < end:
            if self.status()["state"] == want:
                return True
            time.sleep(0.05)
        return False

    def events(self, seconds):
        """(names, datas) of the SSE events read for `seconds`."""
        c = http.client.HTTPConnection("127.0.0.1", self.port, timeout=5)
        c.request("GET", "/api/events")
        r = c.getresponse()
        names, datas, name = [], [], None
        end = time.time() + seconds
        buf = b""
        while time.time() < end:
            chunk = r.fp.read1(4096) if hasattr(r.fp, "read1") else r.read(1)
            if not chunk:
                break
            buf += chunk
            while b"\n\n" in buf:
                block, buf = buf.split(b"\n\n", 1)
                name, data = None, None
                for line in block.decode().split("\n"):
                    if line.startswith("event: "):
                        name = line[7:]
                    elif line.startswith("data: "):
                        data = line[6:]
                if name:
                    names.append(name)
                    datas.append(json.loads(data))
        c.close()
        return r.status, r.getheader("Content-Type"), names, datas

    def stop(self):
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGTERM)
            try:
                self.proc.wait(10)
            except subprocess.TimeoutExpired:
                self.proc.kill()
        return self.proc.returncode


def read_log(text):
    meta, rows, header = {}, [], None
    for line in text.splitlines():
        if line.startswith("# "):
            k, _, v = line[2:].partition(": ")
            meta[k] = v
        elif header is None:
            header = line.split(",")
        else:
            rows.append(line.split(","))
    return meta, header, rows


def startup_errors():
    cases = [
        ("bus: source says not available yet", ["--source", "bus:can0"], "not available yet"),
        ("unknown source refused", ["--source", "udp:x"], "is unknown"),
        ("missing source refused", [], "--source is required"),
        ("non-loopback listen needs --allow-remote", ["--source", "sim:hev", "--listen", "0.0.0.0:0"], "--allow-remote"),
        ("short token refused", ["--source", "sim:hev", "--token", "abc"], "--token needs"),
        ("missing serial device refused", ["--source", "serial:/dev/hevlab-no-such-tty"], "No such file"),
        ("bad --listen refused", ["--source", "sim:hev", "--listen", "localhost"], "--listen needs"),
    ]
    for name, args, pat in cases:
        p = subprocess.run([HEVLAB, "panel", *args, "--seconds", "0"], capture_output=True, text=True, timeout=20)
        lines = p.stderr.strip().splitlines()
        report(name, p.returncode == 2 and len(lines) == 1 and pat in p.stderr and not p.stdout,
               f"rc={p.returncode} stderr={p.stderr!r}")


def api_hev():
    p = Panel("sim:hev", "--token", TOKEN)
    try:
        st, ct, body = p.req("GET", "/")
        report("GET / serves the page", st == 200 and "text/html" in ct and b"<canvas" in body, st)
        for f, t in (("/panel.js", "javascript"), ("/chart.js", "javascript"), ("/flow.js", "javascript"), ("/style.css", "text/css")):
            st, ct, _ = p.req("GET", f)
            report("GET %s" % f, st == 200 and t in ct, (st, ct))
        report("unknown page is 404", p.req("GET", "/nope.html")[0] == 404)
        report("POST on the page is 405", p.req("POST", "/", "x", {"Content-Type": "application/json"})[0] == 405)
        st, ct, body = p.req("GET", "/api/status")
        s = json.loads(body)
        report("GET /api/status", st == 200 and "application/json" in ct and s["state"] == "idle" and s["kind"] == "hev", body[:200])
        st, _, body = p.req("GET", "/api/source")
        src = json.loads(body)
        report("GET /api/source lists the choices", st == 200 and "series" in src["configs"] and "udds" in src["cycles"]
               and src["token_required"] is True and "speed_mps" in src["signals"], body[:200])
        st, _, body = p.req("GET", "/api/runs")
        report("GET /api/runs (none yet)", st == 200 and json.loads(body) == {"runs": []}, body)
        report("unknown endpoint is 404", p.req("GET", "/api/nope")[0] == 404)
        report("DELETE /api/status is 405", p.req("DELETE", "/api/status")[0] == 405)
        report("GET /api/command is 405", p.req("GET", "/api/command")[0] == 405)
        report("POST /api/events is 405", p.cmd({}, raw="{}")[0] == 400 and p.req(
            "POST", "/api/events", "{}", {"Content-Type": "application/json", "X-Hevlab-Token": TOKEN})[0] == 405)
        st, _, body = p.cmd({"command": "stop"}, token=None)
        report("missing token is 401", st == 401 and b"token" in body, (st, body))
        st, _, body = p.req("POST", "/api/command", '{"command":"stop"}', {"Content-Type": "application/json",
                                                                             "Authorization": "Bearer wrong-token-000000"})
        report("wrong token is 403", st == 403, (st, body))
        st, _, body = p.cmd(None, raw='{"command":"start",')
        report("malformed JSON is 400 with the byte", st == 400 and b"malformed JSON: at byte" in body, body)
        st, _, body = p.cmd({"command": "launch"})
        report("unknown command is 400", st == 400 and b"unknown command 'launch'" in body, body)
        st, _, body = p.cmd({"command": "configure", "colour": "red"})
        report("unknown member is 400", st == 400 and b"unknown member 'colour'" in body, body)
        st, _, body = p.cmd(None, raw='{"command":"stop","pad":"' + "x" * 5000 + '"}')
        report("oversized body is 413", st == 413, (st, body[:100]))
        st, _, body = p.cmd({"command": "stop"}, ctype="text/plain")
        report("non-JSON content type is 415", st == 415, (st, body))
        st, _, body = p.cmd({"command": "configure", "config": "diesel"})
        report("unknown configuration is 400", st == 400 and b"diesel" in body, body)
        st, _, body = p.cmd({"command": "configure", "soc_window": [0.7, 0.3]})
        report("reversed SOC window is 400", st == 400 and b"soc_window" in body, body)
        report("stop while idle is 409", p.cmd({"command": "stop"})[0] == 409)
        report("dial while idle is 409", p.cmd({"command": "dial", "value": 0.3})[0] == 409)
        st, _, body = p.cmd({"command": "configure", "config": "electric", "cycle": "nycc", "soc_window": [0.35, 0.65]})
        s = json.loads(body)
        report("configure changes the settings", st == 200 and s["settings"]["config"] == "electric"
               and s["settings"]["soc_window"] == [0.35, 0.65], body[:300])
        report("the server keeps serving after bad requests", p.req("GET", "/api/status")[0] == 200)
        st, _, body = p.cmd({"command": "start", "time_scale": 20})
        report("start runs", st == 200 and json.loads(body)["state"] == "running", body[:200])
        report("start while running is 409", p.cmd({"command": "start"})[0] == 409)
        report("configure while running is 409", p.cmd({"command": "configure", "mode": "driver"})[0] == 409)
        report("dial in a drive-cycle run is 409", p.cmd({"command": "dial", "value": 0.3})[0] == 409)
        st, ct, names, datas = p.events(2.0)
        samples = [d for n, d in zip(names, datas) if n == "sample"]
        report("GET /api/events streams text/event-stream", st == 200 and ct.startswith("text/event-stream"), ct)
        report("the stream starts with the state", names[:1] == ["state"] and datas[0]["state"] == "running", names[:3])
        report("samples at 20 Hz or more (%d in 2 s)" % len(samples), len(samples) >= 40, len(samples))
        ts = [d["s"]["t_s"] for d in samples]
        report("sample time advances at the time scale", len(ts) > 2 and all(b > a for a, b in zip(ts, ts[1:]))
               and 20 <= ts[-1] - ts[0] <= 60, ts[:1] + ts[-1:])
        st, _, body = p.cmd({"command": "stop"})
        report("stop", st == 200 and json.loads(body)["state"] in ("stopping", "idle"), body[:100])
        report("back to idle", p.wait_state("idle"))
        runs = json.loads(p.req("GET", "/api/runs")[2])["runs"]
        report("the run is listed", len(runs) == 1 and runs[0]["finished"] and runs[0]["end"] == "stopped"
               and runs[0]["rows"] > 0, runs)
        st, ct, body = p.req("GET", runs[0]["csv"])
        meta, header, rows = read_log(body.decode())
        report("GET /api/runs/1.csv downloads the log", st == 200 and "text/csv" in ct, (st, ct))
        report("the log has its metadata", meta.get("configuration") == "electric" and meta.get("cycle") == "nycc"
               and "soc_window=0.350 .. 0.650" in meta.get("parameters", "") and "hevlab" in meta.get("hevlab panel log", "")
               and meta.get("end") == "stopped" and "firmware" in meta, meta)
        report("the log header has units", header is not None and header[:4] == ["t_s", "cycle_mps", "ref_mps", "speed_mps"]
               and "battery_a" in header and "soc_vcu_frac" in header, header)
        report("the log rows are whole and numeric", len(rows) == runs[0]["rows"] and all(len(r) == len(header) for r in rows)
               and all(float(x) == float(x) for x in rows[-1]), (len(rows), runs[0]["rows"]))
        st, ct, body = p.req("GET", runs[0]["xlsx"])
        ok = False
        try:
            z = zipfile.ZipFile(io.BytesIO(body))
            sheet = z.read("xl/worksheets/sheet1.xml").decode()
            ok = "spreadsheetml" in ct and "<row" in sheet and len(z.namelist()) > 5
        except Exception as e:  # noqa: BLE001
            ok = str(e)
        report("GET /api/runs/1.xlsx downloads a workbook", st == 200 and ok is True, (st, ct, ok))
        report("an unknown run is 404", p.req("GET", "/api/runs/99.csv")[0] == 404)
        bad = ["/api/runs/1.txt", "/api/runs/../x", "/api/runs/1.csvx", "/api/runs/x1.csv", "/api/runs/-1.csv",
               "/api/runs/+1.csv", "/api/runs/%201.csv", "/api/runs/1", "/api/runs/99999999999999999999.csv"]
        codes = [p.req("GET", b)[0] for b in bad]
        report("a bad log name is 404", codes == [404] * len(bad), list(zip(bad, codes)))
        # driver mode: the dial moves the reference
        st, _, body = p.cmd({"command": "start", "mode": "driver", "time_scale": 5})
        report("a driver-mode run starts", st == 200, body[:200])
        time.sleep(0.3)
        st, _, body = p.cmd({"command": "dial", "value": 0.8})
        report("dial in a driver-mode run", st == 200 and json.loads(body)["dial"] == 0.8, body[:200])
        report("dial out of range is 400", p.cmd({"command": "dial", "value": -0.5})[0] == 400)
        _, _, names, datas = p.events(1.0)
        refs = [d["s"]["ref_mps"] for n, d in zip(names, datas) if n == "sample"]
        report("the dial sets the reference (0.8 x 4.47 m/s)", refs and abs(refs[-1] - 0.8 * 4.4704) < 0.05, refs[-3:])
        # a killed panel leaves a readable log up to its last second
        time.sleep(2.2)
        p.proc.kill()
        p.proc.wait()
        path = os.path.join(p.runs, "run-0002.csv")
        meta, header, rows = read_log(open(path).read())
        report("a killed run leaves whole rows", len(rows) > 0 and all(len(r) == len(header) for r in rows), len(rows))
        last_t = float(rows[-1][0]) if rows else 0
        report("... up to its last second (t = %.1f s of about %.1f s)" % (last_t, 2.5 * 5), last_t >= (2.4 - 1.1) * 5, last_t)
    finally:
        p.stop()


def api_bench():
    p = Panel("sim:bench", runs="runs-bench")
    try:
        src = json.loads(p.req("GET", "/api/source")[2])
        report("sim:bench: the source", src["kind"] == "bench" and "bench_a" in src["configs"] and src["dial"]["min"] == -1
               and src["token_required"] is False, src)
        report("sim:bench: loopback needs no token", p.cmd({"command": "configure", "braking_model": False}, token=None)[0] == 200)
        st, _, body = p.cmd({"command": "start", "time_scale": 10}, token=None)
        report("sim:bench: start", st == 200, body[:200])
        _, _, names, datas = p.events(1.5)
        samples = [d for n, d in zip(names, datas) if n == "sample"]
        report("sim:bench: samples stream (%d in 1.5 s)" % len(samples), len(samples) >= 30 and "dm_torque_nm" in samples[-1]["s"], len(samples))
        p.cmd({"command": "stop"}, token=None)
        report("sim:bench: back to idle", p.wait_state("idle"))
        runs = json.loads(p.req("GET", "/api/runs")[2])["runs"]
        meta, header, rows = read_log(p.req("GET", runs[0]["csv"])[2].decode())
        report("sim:bench: the log", header[:3] == ["t_s", "speed_ref_mps", "speed_mps"] and "dyno_torque_nm" in header and rows
               and meta.get("configuration") == "bench_a" and "braking_model=off" in meta.get("parameters", ""), (header, meta))
        rc = p.stop()
        report("SIGTERM ends the panel with status 0", rc == 0, rc)
    finally:
        p.stop()


startup_errors()
api_hev()
api_bench()
sys.exit(0)
