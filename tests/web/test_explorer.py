#!/usr/bin/python3
"""The BRDF explorer (web/, docs/explorer.md) in a real browser: Debian's chromium, headless,
driven over the DevTools protocol (python3-websocket).

  test_explorer.py FACET SITE [--screenshots DIR] [--bench]

FACET is the native CLI, SITE the folder scripts/web.sh builds (build/web/site). The page's own
self test (explorer.js, `?selftest`) runs in the browser: every view drawn and not blank, a
roughness slider moved (every view changes), the URL state round-tripped, a MERL file made here by
`facet brdf tabulate` added as a drop would add it, and a `.brdf` file (its GLSL in the browser's
WebGL2, the values compared with the native `facet brdf eval --brdf` to 1e-4 relative, before and
after a slider of its own moves; a GLSL error names the file's line). This script then checks that no console error
or exception was reported and that the WebAssembly module's `brdf eval` values equal the native
CLI's for the same CSV (to 1e-6 relative: they are the same code), prints the redraw time, and
with --screenshots saves the page at 1280×800 and at a phone's 390×844. --bench adds the
measurements of docs/explorer.md's Speed section (the sphere to 256 spp, the module's eval cost):
numbers, not checks, so the CTest run leaves them out.

Exit 77 (CTest: skipped) when the site has not been built or chromium is not installed.
"""
import argparse
import base64
import csv as csv_module
import functools
import http.server
import json
import os
import shutil
import socketserver
import subprocess
import sys
import tempfile
import threading
import time
import urllib.parse
import urllib.request

try:
    import websocket  # python3-websocket
except ImportError:
    websocket = None


def skip(msg):
    print(f"SKIP: {msg}")
    sys.exit(77)


class Cdp:
    """A minimal DevTools protocol client for one page target."""

    def __init__(self, ws_url):
        self.ws = websocket.create_connection(ws_url, timeout=60)
        self.next_id = 0
        self.events = []

    def call(self, method, **params):
        self.next_id += 1
        my_id = self.next_id
        self.ws.send(json.dumps({"id": my_id, "method": method, "params": params}))
        while True:
            msg = json.loads(self.ws.recv())
            if msg.get("id") == my_id:
                if "error" in msg:
                    raise RuntimeError(f"{method}: {msg['error']}")
                return msg.get("result", {})
            if "method" in msg:
                self.events.append(msg)

    def evaluate(self, expression):
        r = self.call("Runtime.evaluate", expression=expression, returnByValue=True, awaitPromise=True)
        if "exceptionDetails" in r:
            raise RuntimeError(f"evaluate {expression!r}: {r['exceptionDetails']}")
        return r["result"].get("value")


def start_chromium(profile):
    exe = shutil.which("chromium")
    if not exe:
        skip("chromium is not installed (scripts/setup.sh web installs it)")
    proc = subprocess.Popen([exe, "--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage", "--no-first-run",
                             "--remote-debugging-port=0", f"--user-data-dir={profile}", "about:blank"],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    port_file = os.path.join(profile, "DevToolsActivePort")
    for _ in range(300):
        if os.path.exists(port_file):
            lines = open(port_file).read().split()
            if len(lines) >= 1 and lines[0].isdigit():
                return proc, int(lines[0])
        if proc.poll() is not None:
            raise RuntimeError("chromium exited before opening its DevTools port")
        time.sleep(0.1)
    proc.kill()
    raise RuntimeError("chromium did not open its DevTools port within 30 s")


def page_target(port):
    with urllib.request.urlopen(f"http://127.0.0.1:{port}/json/list") as r:
        targets = json.load(r)
    for t in targets:
        if t.get("type") == "page":
            return t["webSocketDebuggerUrl"]
    raise RuntimeError("no page target")


class QuietHandler(http.server.SimpleHTTPRequestHandler):
    def log_message(self, *args):
        pass


def serve(folder):
    handler = functools.partial(QuietHandler, directory=folder)
    httpd = socketserver.TCPServer(("127.0.0.1", 0), handler)
    threading.Thread(target=httpd.serve_forever, daemon=True).start()
    return httpd


def compare_csv(native, wasm, label, tol=1e-6, floor=1e-30, other="WebAssembly"):
    a = [r.split(",") for r in native.strip().splitlines()]
    b = [r.split(",") for r in wasm.strip().splitlines()]
    assert a[0] == b[0], f"{label}: header {a[0]} vs {b[0]}"
    assert len(a) == len(b), f"{label}: {len(a)} vs {len(b)} rows"
    worst = 0.0
    for ra, rb in zip(a[1:], b[1:]):
        for x, y in zip(ra, rb):
            x, y = float(x), float(y)
            rel = abs(x - y) / max(abs(x), floor)
            worst = max(worst, rel)
            assert rel <= tol, f"{label}: native {x} vs {other} {y}"
    return worst


def compare_brdf_file(facet, brdf_path, result):
    """The page's WebGL2 values of a .brdf file (its GLSL translated to GLSL ES 3.00 by the library)
    against the native `facet brdf eval --brdf` (desktop GLSL on Mesa): two GLSL implementations,
    so equal to float rounding of their transcendentals, not bit for bit."""
    b = result["brdf"]
    worst = 0.0
    for label, extra, wasm in (("defaults", [], b["eval"]), (b["param"], ["--param", b["param"]], b["eval_moved"])):
        native = subprocess.run([facet, "brdf", "eval", "--brdf", brdf_path] + extra, input=b["input"],
                                capture_output=True, text=True, check=True).stdout
        worst = max(worst, compare_csv(native, wasm, f".brdf {label}", tol=1e-4, floor=1e-6, other="WebGL2"))
    assert b["eval"] != b["eval_moved"], "the slider did not change the values"
    return worst


def compare_sphere(facet, site, result):
    """The page's 4-pass sphere against the native estimator with the same passes: the same code
    on the same seeds, so the same numbers up to the last bits of libm's transcendentals."""
    with tempfile.TemporaryDirectory() as tmp:
        csv = os.path.join(tmp, "sphere.csv")
        subprocess.run([facet, "plot", "sphere", result["sphere_material"], "--env", os.path.join(site, "env", "studio.hdr"),
                        "--light", "0", "--samples", "16", "--passes", "4", "--resolution", "64", "--quiet",
                        "-o", os.path.join(tmp, "sphere.png"), "--csv", csv], check=True)
        with open(csv, newline="") as f:
            lines = list(csv_module.reader(f))
    cols = lines[0]
    ix, iy, il = cols.index("px"), cols.index("py"), cols.index("L_r")
    mean = result["sphere_mean"]
    assert len(mean) == 64 * 64 * 3, len(mean)
    worst, count, off = 0.0, 0, 0
    for r in lines[1:]:
        i = (int(float(r[iy])) * 64 + int(float(r[ix]))) * 3
        for ch in range(3):
            x, y = float(r[il + ch]), mean[i + ch]
            rel = abs(x - y) / max(abs(x), 1e-6)
            worst = max(worst, rel)
            off += rel > 1e-5
        count += 1
    assert count > 2500, f"only {count} sphere pixels in the native table"
    # A last-bit difference in a transcendental can move one sample across a lobe's boundary:
    # a few channels may differ by more than rounding, never many.
    assert off <= 3, f"{off} sphere channels differ from the native by more than 1e-5 relative (worst {worst:.2e})"
    return worst, count, off


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("facet")
    ap.add_argument("site")
    ap.add_argument("--screenshots", help="save the page's screenshots into this folder")
    ap.add_argument("--bench", action="store_true",
                    help="also measure: the sphere's time to 256 spp at 256² and the module's eval cost (docs/explorer.md, Speed)")
    args = ap.parse_args()
    if websocket is None:
        skip("python3-websocket is not installed (scripts/setup.sh web installs it)")
    if not os.path.exists(os.path.join(args.site, "facet_explorer.wasm")):
        skip(f"{args.site} has no facet_explorer.wasm (scripts/web.sh builds it)")

    with tempfile.TemporaryDirectory() as tmp:
        site = os.path.join(tmp, "site")
        shutil.copytree(args.site, site)
        subprocess.run([args.facet, "brdf", "tabulate", "metallic=1,roughness=0.35,baseColor=0.95/0.64/0.54",
                        "-o", os.path.join(site, "selftest.binary")], check=True)
        brdf_file = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "data", "brdf", "ward.brdf")
        shutil.copy(brdf_file, os.path.join(site, "selftest.brdf"))
        rgl_file = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "..", "shared", "data", "rgl", "vch_golden_yellow_rgb.bsdf")
        if os.path.exists(rgl_file):  # not part of facet: served from ../shared/data where present
            shutil.copy(rgl_file, os.path.join(site, "selftest.bsdf"))
        httpd = serve(site)
        proc, port = start_chromium(os.path.join(tmp, "profile"))
        try:
            cdp = Cdp(page_target(port))
            cdp.call("Runtime.enable")
            cdp.call("Page.enable")
            cdp.call("Log.enable")
            cdp.call("Emulation.setDeviceMetricsOverride", width=1280, height=800, deviceScaleFactor=1, mobile=False)
            base = f"http://127.0.0.1:{httpd.server_address[1]}/index.html"
            cdp.call("Page.navigate", url=base + "?selftest=1" + ("&bench=1" if args.bench else ""))
            result = None
            for _ in range(1800):
                text = cdp.evaluate("(document.getElementById('selftest') || {}).textContent || null")
                if text:
                    result = json.loads(text)
                    break
                time.sleep(0.1)
            assert result is not None, "the page's self test did not finish within 180 s: " + str(
                cdp.evaluate("document.getElementById('error').textContent"))
            # Anything the page reported as an error or threw.
            problems = []
            for e in cdp.events:
                m, p = e["method"], e.get("params", {})
                if m == "Runtime.exceptionThrown":
                    problems.append(json.dumps(p.get("exceptionDetails", {}))[:300])
                elif m == "Runtime.consoleAPICalled" and p.get("type") in ("error", "assert"):
                    problems.append(json.dumps(p.get("args", []))[:300])
                elif m == "Log.entryAdded" and p.get("entry", {}).get("level") == "error":
                    problems.append(p["entry"].get("text", "")[:300])
            assert not problems, "console errors: " + "; ".join(problems)
            assert result["ok"], "self test: " + "; ".join(result["errors"])
            for view, colours in result["nonblank"].items():
                assert colours >= 20, f"the {view} view is blank ({colours} colours)"
            assert all(result["changed"].values()), result["changed"]
            assert result["url_roundtrip"]
            assert result.get("lobe_webgl2"), "the lobe was not drawn with WebGL2"
            assert result.get("merl_added"), "the MERL file was not added"
            assert result.get("merl_sphere"), "the MERL file was not drawn on the sphere"
            if os.path.exists(rgl_file):
                assert result.get("rgl_added") and result.get("rgl_sphere"), "the RGL file was not drawn in the polar view and on the sphere"
                print("RGL file (vch_golden_yellow_rgb.bsdf) dropped: drawn in the polar view and on the sphere")
            b = result.get("brdf")
            assert b and b.get("added") and b.get("slider_changed") and b.get("sphere"), f"the .brdf file: {b}"
            assert "broken.brdf:9: GLSL:" in b.get("error", ""), f"a GLSL error did not name the file's line: {b.get('error')}"
            worst = compare_brdf_file(args.facet, brdf_file, result)
            print(f".brdf file (tests/data/brdf/ward.brdf) in WebGL2 = native desktop GLSL (worst relative difference {worst:.1e}); "
                  f"added in {b['add_ms']:.0f} ms, a slider move {b['slider_ms']:.0f} ms, its table for the sphere {b['table_ms']} ms")
            print(f"  a GLSL error: {b['error']}")
            for model in ("principled", "disney2012"):
                native = subprocess.run([args.facet, "brdf", "eval", "--model", model], input=result["eval_input"],
                                        capture_output=True, text=True, check=True).stdout
                worst = compare_csv(native, result[f"eval_{model}"], model)
                print(f"brdf eval, {model}: WebAssembly = native (worst relative difference {worst:.1e})")
            assert result.get("openpbr_panel") and result.get("openpbr_slider_changed") and result.get("openpbr_back"), \
                "the openpbr panel: " + str({k: result.get(k) for k in ("openpbr_panel", "openpbr_slider_changed", "openpbr_back")})
            native = subprocess.run([args.facet, "brdf", "eval", "--model", "openpbr"], input=result["eval_openpbr_input"],
                                    capture_output=True, text=True, check=True).stdout
            worst = compare_csv(native, result["eval_openpbr"], "openpbr")
            print(f"brdf eval, openpbr: WebAssembly = native (worst relative difference {worst:.1e}); its panel is the library's "
                  f"parameter table, a coat_weight slider moves the views")
            # The Disney panel's every field (fx_disney_params): set through its controls, the page's
            # material is the CLI's from the same inline text.
            controls = result.get("extra_controls", {})
            assert controls.get("p-thin") == "checkbox" and controls.get("c-khrSheenColor") == "color" and \
                all(controls.get(k) == "range" for k in ("p-specTrans", "p-diffTrans", "p-ior", "p-khrSheenRoughness")), controls
            j = result["extra_json"]
            lin = lambda v: v / 12.92 if v <= 0.04045 else ((v + 0.055) / 1.055) ** 2.4
            want = [lin(c / 255) for c in (0x33, 0x66, 0x99)]
            assert j.get("thin") is True and abs(j.get("diffTrans", -1) - 0.4) < 1e-6 and abs(j.get("khrSheenRoughness", -1) - 0.5) < 1e-6 \
                and all(abs(a - b) < 1e-6 for a, b in zip(j.get("khrSheenColor", []), want)), j
            assert abs(result["extra_picker_channel"] - want[2]) < 1e-4, result["extra_picker_channel"]
            with tempfile.TemporaryDirectory() as t2:
                csv_path = os.path.join(t2, "p.csv")
                subprocess.run([args.facet, "plot", "polar", result["extra_inline"], "--theta-i", "45", "-o", os.path.join(t2, "p.png"),
                                "--csv", csv_path], check=True, capture_output=True)
                native = {}
                for row in list(csv_module.reader(open(csv_path)))[1:]:
                    native[round(float(row[1]), 3)] = [float(x) for x in row[8:11]]
            worst = 0.0
            for row in result["extra_polar"]:
                ref = native[round(row[0], 3)]
                for a, b in zip(row[7:10], ref):
                    worst = max(worst, abs(a - b) / max(abs(b), 1e-30))
            assert len(result["extra_polar"]) > 100 and worst < 1e-5, f"the page's material differs from the CLI's: {worst}"
            print(f"the Disney panel: specTrans, diffTrans, ior, thin (a checkbox), khrSheenColor (a colour picker), khrSheenRoughness "
                  f"set through the controls; polar numbers = `facet plot polar {result['extra_inline'][:40]}...` (worst {worst:.1e})")
            print("text on screen per view (px): " + ", ".join(f"{k} {v:.1f}" for k, v in result["text_px"].items())
                  + "; the slice's colour bar: " + ", ".join(label for _, label in result["slice_bar"]))
            # The sphere is on the first screen at 1280 × 1000.
            cdp.call("Emulation.setDeviceMetricsOverride", width=1280, height=1000, deviceScaleFactor=1, mobile=False)
            time.sleep(0.3)
            rect = cdp.evaluate("JSON.stringify(document.getElementById('sphere').getBoundingClientRect())")
            rect = json.loads(rect)
            assert rect["top"] >= 0 and rect["bottom"] <= 1000 and rect["width"] >= 200, f"the sphere at 1280 x 1000: {rect}"
            print(f"the sphere at 1280 x 1000: visible without scrolling (y {rect['top']:.0f} to {rect['bottom']:.0f})")
            worst, pixels, off = compare_sphere(args.facet, site, result)
            print(f"lit sphere, 64x64, 4 passes of 16 samples under env/studio.hdr, {result['sphere']['workers']} workers: "
                  f"WebAssembly = native `facet plot sphere --passes 4` on {pixels} pixels "
                  f"(worst relative difference {worst:.1e}; {off} channels beyond 1e-5)")
            if args.bench:
                print("lit sphere, 256x256 to 256 spp: "
                      + ", ".join(f"{k[len('ms_256spp_'):]} {v / 1000:.2f} s" for k, v in result["sphere"].items() if k.startswith("ms_")))
            print(f"redraw after a slider move (polar, 90x90 slice, albedo, terms; one material; the lobe follows "
                  f"in the next frame): "
                  f"{result['redraw_ms_median']:.1f} ms median of 12; the last, per view: "
                  + ", ".join(f"{k} {v:.1f} ms" for k, v in result["view_ms"].items()))
            if args.bench:
                print("WebAssembly DisneyBrdf::eval, ns per call (bench_brdf's BM_eval inputs): "
                      + ", ".join(f"{k} {v:.1f}" for k, v in result["eval_ns"].items()))
            # The bake viewer (bake.html): a folder baked here, its own shader compiled by WebGL2, the
            # KTX2 cube with its mips and the DFG table uploaded; a broken shader is named.
            bake_dir = os.path.join(site, "bake-test")
            subprocess.run([args.facet, "bake", os.path.join(site, "env", "studio.hdr"), "--out", bake_dir, "--size", "32", "--levels", "4",
                            "--samples", "64", "-q"], check=True)
            broken = os.path.join(site, "bake-broken")
            shutil.copytree(bake_dir, broken)
            with open(os.path.join(broken, "facet_ibl.glsl"), "a") as f:
                f.write("\nvoid broken( {\n")
            views = {}
            for name in ("bake-test", "bake-broken"):
                cdp.call("Page.navigate", url=f"http://127.0.0.1:{httpd.server_address[1]}/bake.html?selftest=1&dir={name}")
                views[name] = None
                for _ in range(300):
                    text = cdp.evaluate("(document.getElementById('selftest') || {}).textContent || null")
                    if text:
                        views[name] = json.loads(text)
                        break
                    time.sleep(0.1)
            v = views["bake-test"]
            assert v and v.get("ok"), f"the bake viewer: {v}"
            assert v["levels"] == 4 and v["size"] == 32 and v["faces"] == 6 and v["dfg"] == 128 and v["error"] == 0, v
            assert v["colours"] >= 50, f"the bake viewer's picture is nearly blank ({v['colours']} colours)"
            lin = {(c["metallic"], c["roughness"]): c["linear"] for c in v["centres"]}
            assert all(all(x == x and 0 < x < 100 for x in c) for c in lin.values()), lin
            assert lin[(1, 0)] != lin[(1, 1)] and lin[(0, 0.5)] != lin[(1, 0.5)], lin
            if args.screenshots:
                cdp.call("Page.navigate", url=f"http://127.0.0.1:{httpd.server_address[1]}/bake.html?dir=bake-test")
                time.sleep(2.0)
                shot = cdp.call("Page.captureScreenshot", format="png")
                os.makedirs(args.screenshots, exist_ok=True)
                with open(os.path.join(args.screenshots, "bake-viewer.png"), "wb") as f:
                    f.write(base64.b64decode(shot["data"]))
            b = views["bake-broken"]
            assert b and not b.get("ok") and "bake-broken/facet_ibl.glsl" in b.get("error", ""), f"a broken bake shader: {b}"
            print(f"bake viewer: bake-test/ (32-px cube, 4 mips, KTX2) shaded by its own facet_ibl.glsl in WebGL2, {v['colours']} colours; "
                  f"metal centres roughness 0 / 1: {lin[(1, 0)][1]:.3f} / {lin[(1, 1)][1]:.3f}; a broken shader: {b['error'][:60]}...")
            if args.screenshots:
                os.makedirs(args.screenshots, exist_ok=True)
                # Two materials overlaid, the furnace on: principled keeps E = 1 on rough metal, disney2012 loses.
                state = {"v": {"thetaI": 45, "polarLog": False, "exposure": 0, "gamma": 2.2, "sliceLog": False, "white": True},
                         "s": 0, "m": [{"n": "principled gold", "i": "model=principled,metallic=1,roughness=0.6,baseColor=1/0.71/0.29"},
                                       {"n": "disney2012 gold", "i": "model=disney2012,metallic=1,roughness=0.6,baseColor=1/0.71/0.29"}]}
                cdp.call("Page.navigate", url=base + "#" + urllib.parse.quote(json.dumps(state, separators=(",", ":")), safe=""))
                time.sleep(0.5)
                for _ in range(100):
                    if cdp.evaluate("document.getElementById('status').textContent.startsWith('facet 0')"):
                        break
                    time.sleep(0.1)
                for _ in range(300):
                    if "done" in cdp.evaluate("document.getElementById('sphere-status').textContent"):
                        break
                    time.sleep(0.1)
                for name, w, h, mobile in (("explorer.png", 1280, 800, False), ("explorer-phone.png", 390, 844, True)):
                    cdp.call("Emulation.setDeviceMetricsOverride", width=w, height=h, deviceScaleFactor=1, mobile=mobile)
                    time.sleep(0.5)
                    shot = cdp.call("Page.captureScreenshot", format="png")
                    with open(os.path.join(args.screenshots, name), "wb") as f:
                        f.write(base64.b64decode(shot["data"]))
                    print(f"wrote {os.path.join(args.screenshots, name)}")
                # The whole page at 1280 wide (the sphere sits below the first screen).
                cdp.call("Emulation.setDeviceMetricsOverride", width=1280, height=800, deviceScaleFactor=1, mobile=False)
                time.sleep(0.3)
                size = cdp.call("Page.getLayoutMetrics")["cssContentSize"]
                shot = cdp.call("Page.captureScreenshot", format="png", captureBeyondViewport=True,
                                clip={"x": 0, "y": 0, "width": 1280, "height": size["height"], "scale": 1})
                with open(os.path.join(args.screenshots, "explorer-full.png"), "wb") as f:
                    f.write(base64.b64decode(shot["data"]))
                print(f"wrote {os.path.join(args.screenshots, 'explorer-full.png')}")
        finally:
            proc.kill()
            proc.wait()
            httpd.shutdown()
    print("explorer: OK")


if __name__ == "__main__":
    main()
