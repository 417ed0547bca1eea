#!/usr/bin/env python3
"""bench/run: shadekit against Mesa llvmpipe and three.js r187 on SwiftShader, side by side, in one
run on one machine. See bench/NOTES.md for what each column means; `bench/run --help` for options.

Per case (scene x resolution), in this order: `shadekit bench` with all threads, with 1 thread
(followed by the machine's own 1→N speed-ups: lib/probe.c, arithmetic alone and reading
memory), the llvmpipe peer (lib/llvmpipe_peer.py, one process for the run), the three.js peer
(lib/threejs-peer.mjs: one Chromium for the run). Every renderer: warm-up frames (at least K and
at least T ms of them), then timed frames, median reported; a frame is the render plus the
read-back of the 8-bit image to memory; scene load/upload/first-frame times are reported apart.
At 512x512 every renderer's last frame is saved under bench/out/pictures/ and compared with
shadekit's.

shadekit (both thread counts) and llvmpipe are measured in R rounds per case, one after the other
in each round (R = 3 by default), and each one's time is the median of its rounds' medians: the
machine's speed drifts over seconds (bench/NOTES.md), and rounds taken in turn give the shadekit
and llvmpipe times of a case the same drift. A renderer whose first round of a case took over
LONG_ROUND_S seconds is not timed again: its frames already span the drift. three.js/SwiftShader
is measured once per case (its frames take up to seconds, and its ratio is far from the target).
Every round, of every renderer, is taken again (at most RETAKES times) when the hypervisor stole
more than STEAL_LIMIT of the CPUs' time during it (take_round, /proc/stat's steal).
"""

import argparse
import datetime as dt
import fnmatch
import json
import math
import os
import platform
import select
import shutil
import statistics
import subprocess
import sys
import time
from pathlib import Path

BENCH = Path(__file__).resolve().parent.parent
ROOT = BENCH.parent
SCENES = BENCH / "scenes"
OUT = BENCH / "out"
RESULTS = BENCH / "results"

SIZES = {"512": (512, 512), "1080": (1920, 1080), "4k": (3840, 2160)}
SIZE_ALIASES = {"512x512": "512", "1080p": "1080", "1920x1080": "1080", "2160": "4k", "2160p": "4k", "3840x2160": "4k", "4K": "4k"}
RENDERERS = ["shadekit", "shadekit-1", "llvmpipe", "threejs"]
# Measured in rounds, taken in turn (three.js once per case).
ROUNDED = ["shadekit", "shadekit-1", "llvmpipe"]
LABELS = {"shadekit": "shadekit", "shadekit-1": "shadekit 1 thr", "llvmpipe": "llvmpipe", "threejs": "three.js/SwiftShader"}
TIMEOUT_S = 1800  # one renderer on one case
LONG_ROUND_S = 30  # a renderer whose first round of a case took longer is not timed again (one_round_is_enough)
MIB = 1024 * 1024
GNU_TIME = "/usr/bin/time"  # Debian package "time"


def log(msg):
    print(msg, file=sys.stderr, flush=True)


class HarnessError(Exception):
    pass


# ---------------------------------------------------------------------------- arguments


def parse_args(argv):
    ap = argparse.ArgumentParser(
        prog="bench/run",
        description="shadekit vs llvmpipe vs three.js/SwiftShader: ms per frame, side by side (bench/NOTES.md).",
        formatter_class=argparse.RawDescriptionHelpFormatter,
        epilog="""examples:
  bench/run                                   everything (writes bench/results/latest.{json,md})
  bench/run --quick                           512x512 and 1920x1080 only, 5 frames after 1 warm-up
  bench/run --scenes bunny --sizes 512        one case, in seconds
  bench/run --scenes 'sphere-*' --renderers shadekit,llvmpipe
  SHADEKIT=/path/to/shadekit bench/run --no-build ...""",
    )
    ap.add_argument("--quick", action="store_true", help="512x512 and 1920x1080 only, fewer frames (5 after 1 warm-up)")
    ap.add_argument("--scenes", help="comma-separated scene names or globs (default: all; --list shows them)")
    ap.add_argument("--sizes", help="comma-separated: 512, 1080, 4k or WxH (default: all three; --quick: 512,1080)")
    ap.add_argument("--renderers", help=f"comma-separated subset of {','.join(RENDERERS)} (default: all)")
    ap.add_argument("--frames", type=int, help="timed frames per case (default 20; --quick 5)")
    ap.add_argument("--warmup", type=int, help="warm-up frames per case (default 3; --quick 1)")
    ap.add_argument("--warmup-ms", type=int, help="and warm up for at least this long, every renderer (default 500; "
                    "--quick 200): on a virtual machine a second thread can take tens of frames to be woken "
                    "as fast as in the steady state")
    ap.add_argument("--rounds", type=int, help="rounds of shadekit and llvmpipe per case, taken in turn; each one's time is "
                    "the median of its rounds' medians (default 3; --quick 1)")
    ap.add_argument("--cli-runs", type=int, default=20, help="runs of the whole `shadekit render` CLI to time (0: skip; default 20)")
    ap.add_argument("--no-build", action="store_true", help="use target/release/shadekit as it is (or $SHADEKIT)")
    ap.add_argument("--no-pictures", action="store_true", help="skip saving and comparing the 512x512 frames")
    ap.add_argument("--regenerate", action="store_true", help="regenerate bench/scenes/ even if up to date")
    ap.add_argument("--results", help="folder for latest.json/latest.md (default: bench/results/ for a full run, "
                    "bench/out/ for --quick or filtered runs)")
    ap.add_argument("--list", action="store_true", help="list the scenes and sizes and exit")
    a = ap.parse_args(argv)
    a.frames = a.frames if a.frames is not None else (5 if a.quick else 20)
    a.warmup = a.warmup if a.warmup is not None else (1 if a.quick else 3)
    a.warmup_ms = a.warmup_ms if a.warmup_ms is not None else (200 if a.quick else 500)
    a.rounds = a.rounds if a.rounds is not None else (1 if a.quick else 3)
    if a.frames < 1 or a.warmup < 0 or a.warmup_ms < 0 or a.rounds < 1:
        ap.error("--frames and --rounds must be >= 1, --warmup and --warmup-ms >= 0")
    a.renderers = split(a.renderers) or list(RENDERERS)
    for r in a.renderers:
        if r not in RENDERERS:
            ap.error(f"unknown renderer {r!r} (choose from {', '.join(RENDERERS)})")
    a.renderers = [r for r in RENDERERS if r in a.renderers]
    sizes = split(a.sizes) or (["512", "1080"] if a.quick else list(SIZES))
    a.sizes_given, a.sizes = bool(split(a.sizes)), []
    for s in sizes:
        key = SIZE_ALIASES.get(s, s.lower())
        if key in SIZES:
            a.sizes.append(SIZES[key])
        else:
            try:
                w, h = (int(v) for v in s.lower().split("x"))
            except ValueError:
                ap.error(f"bad size {s!r}: use 512, 1080, 4k or WxH")
            a.sizes.append((w, h))
    # Only the full, default run writes bench/results/ (what the README quotes); anything else
    # goes to bench/out/ unless --results says otherwise.
    a.canonical = not (a.scenes or a.sizes_given or a.quick) and a.renderers == RENDERERS and (a.frames, a.warmup, a.warmup_ms, a.rounds) == (20, 3, 500, 3)
    return a


def split(text):
    return [t.strip() for t in text.split(",") if t.strip()] if text else []


# ---------------------------------------------------------------------------- dependencies


def check_dependencies(renderers):
    """Everything the chosen renderers need; one message listing all that is missing."""
    missing = []
    py_mods = ["numpy", "PIL"] + (["moderngl", "glcontext"] if "llvmpipe" in renderers else [])
    for mod in py_mods:
        try:
            __import__(mod)
        except ImportError:
            missing.append(f"Python module {mod!r} (pip install -r bench/requirements.txt)")
    if any(r.startswith("shadekit") for r in renderers) and not Path(GNU_TIME).is_file():
        missing.append(f"{GNU_TIME}, GNU time, for shadekit's peak RSS (apt-get install time)")
    if shutil.which("node") is None:
        missing.append("node (Node.js >= 20)")
    for pkg in ["three", "bunny"]:
        if not (BENCH / "node_modules" / pkg / "package.json").is_file():
            missing.append(f"bench/node_modules/{pkg} (cd bench && npm ci)")
    if "threejs" in renderers:
        if not (ROOT / "parity" / "node_modules" / "playwright-core" / "package.json").is_file():
            missing.append("parity/node_modules/playwright-core (cd parity && npm ci)")
        chromium = os.environ.get("CHROMIUM")
        candidates = [chromium] if chromium else ["/usr/lib/chromium/chromium", "/usr/lib/chromium-browser/chromium-browser"]
        if not any(c and Path(c).is_file() for c in candidates):
            missing.append("Chromium (apt-get install chromium; or set CHROMIUM to the real binary)")
    if "llvmpipe" in renderers:
        libs = ["libEGL.so.1", "libEGL_mesa.so.0"]
        for lib in libs:
            if not any(Path(d, lib).exists() for d in ["/usr/lib/x86_64-linux-gnu", "/usr/lib/aarch64-linux-gnu", "/usr/lib64", "/usr/lib"]):
                missing.append(f"{lib} (apt-get install libegl1 libegl-mesa0 libgl1-mesa-dri)")
    if missing:
        raise HarnessError("missing dependencies; run bench/setup, or install them by hand:\n  - " + "\n  - ".join(missing))


def shadekit_binary(no_build):
    env = os.environ.get("SHADEKIT")
    exe = Path(env) if env else ROOT / "target" / "release" / "shadekit"
    if env and not exe.is_file():
        raise HarnessError(f"SHADEKIT={env} does not exist")
    if not env and not no_build:
        if shutil.which("cargo") is None:
            raise HarnessError("cargo not found: install Rust (rustup), or pass --no-build with a built target/release/shadekit")
        log("building shadekit: cargo build --release -p shadekit-cli")
        r = subprocess.run(["cargo", "build", "--release", "-p", "shadekit-cli"], cwd=ROOT)
        if r.returncode != 0:
            raise HarnessError("cargo build --release -p shadekit-cli failed")
    if not exe.is_file():
        raise HarnessError(f"{exe} is missing: build it (cargo build --release -p shadekit-cli) or drop --no-build")
    # A private copy, which the run deletes when it ends: a rebuild of target/ (or of $SHADEKIT)
    # during the run must not change the binary under test.
    copy = OUT / "bin" / f"shadekit-{os.getpid()}"
    copy.parent.mkdir(parents=True, exist_ok=True)
    shutil.copy2(exe, copy)
    return copy


def take_lock():
    """One bench/run at a time: two would time each other. Returns the open lock file."""
    import fcntl

    f = open(OUT / ".lock", "a+")
    try:
        fcntl.flock(f, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except BlockingIOError:
        f.seek(0)
        raise HarnessError(f"another bench/run is running (pid {f.read().strip() or '?'}); wait for it to finish")
    f.seek(0)
    f.truncate()
    f.write(str(os.getpid()))
    f.flush()
    return f


def ensure_scenes(force):
    """Regenerates bench/scenes/ when it is missing or was written by another generator version."""
    gen = BENCH / "lib" / "generate-scenes.mjs"
    want = subprocess.run(["node", str(gen), "--hash"], capture_output=True, text=True, check=True).stdout.strip()
    manifest = SCENES / "manifest.json"
    have = None
    if manifest.is_file():
        have = json.loads(manifest.read_text()).get("generator")
    if force or have != want:
        log(f"generating scenes into bench/scenes/ ({'forced' if force else 'missing' if have is None else 'generator changed'})")
        subprocess.run(["node", str(gen)], check=True, stdout=sys.stderr)
    m = json.loads(manifest.read_text())
    for name, s in m["scenes"].items():
        for f in set(filter(None, s["files"].values())):
            if not (SCENES / f).is_file():
                raise HarnessError(f"bench/scenes/{f} (scene {name}) is missing: run bench/run --regenerate")
    return m


# ---------------------------------------------------------------------------- peers


class LinePeer:
    """A peer process speaking JSON lines: the first line says it is ready (or why not)."""

    def __init__(self, name, cmd, env=None):
        self.name = name
        self.proc = subprocess.Popen(cmd, cwd=BENCH, stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=sys.stderr,
                                     text=True, env=env, bufsize=1)
        hello = self._read(120)
        if not hello.get("ok"):
            self.close()
            raise HarnessError(f"{name} peer did not start: {hello.get('error')}")
        self.info = hello["info"]

    def _read(self, timeout):
        ready, _, _ = select.select([self.proc.stdout], [], [], timeout)
        if not ready:
            raise HarnessError(f"{self.name} peer: no answer in {timeout} s")
        line = self.proc.stdout.readline()
        if not line:
            raise HarnessError(f"{self.name} peer exited (code {self.proc.poll()})")
        return json.loads(line)

    def request(self, req, timeout=TIMEOUT_S):
        self.proc.stdin.write(json.dumps(req) + "\n")
        self.proc.stdin.flush()
        return self._read(timeout)

    def close(self):
        if self.proc.poll() is None:
            try:
                self.proc.stdin.write(json.dumps({"cmd": "quit"}) + "\n")
                self.proc.stdin.flush()
                self.proc.wait(timeout=30)
            except (OSError, subprocess.TimeoutExpired):
                self.proc.kill()
                self.proc.wait()


def shadekit_bench_rss(exe, scene_file, camera, w, h, frames, warmup, warmup_ms, threads=None, png=None):
    """`shadekit bench` under GNU time, for the process's own peak RSS.

    Not wait4 from here: Python starts children with vfork, and Linux carries the parent's
    high-water RSS into the child's ru_maxrss across exec, so every child would report at least
    this interpreter's size. GNU time forks from a process of a few hundred KiB."""
    cmd = [str(exe), "bench", str(scene_file), "--size", f"{w}x{h}", "--frames", str(frames), "--warmup", str(warmup),
           "--warmup-ms", str(warmup_ms)]
    if camera:
        cmd += ["--camera", camera]
    if threads:
        cmd += ["--threads", str(threads)]
    if png:
        cmd += ["-o", str(png)]
    rss_file = OUT / ".shadekit-rss"
    t0 = time.perf_counter()
    try:
        p = subprocess.run([GNU_TIME, "-f", "%M", "-o", str(rss_file), *cmd], capture_output=True, timeout=TIMEOUT_S)
    except subprocess.TimeoutExpired:
        return {"error": f"timed out after {TIMEOUT_S} s"}
    wall = time.perf_counter() - t0
    out, err = p.stdout.decode(errors="replace"), p.stderr.decode(errors="replace")
    if p.returncode != 0:
        return {"error": f"exit {p.returncode}: {err.strip()[-400:]}"}
    lines = [ln for ln in out.splitlines() if ln.strip().startswith("{")]
    if not lines:
        return {"error": f"no JSON line on stdout: {out[-200:]!r}"}
    r = json.loads(lines[-1])
    r["peak_rss_bytes"] = int(rss_file.read_text().split()[-1]) * 1024  # KiB
    r["wall_s"] = round(wall, 3)
    if err.strip():
        r["stderr"] = err.strip()[-400:]
    return r


PROBE_SOURCE = BENCH / "lib" / "probe.c"


def c_compiler():
    """$CC, else cc or gcc on the PATH (None: none)."""
    return os.environ.get("CC") or shutil.which("cc") or shutil.which("gcc")


def build_probe():
    """lib/probe.c compiled into bench/out/ (None, with a message, where no C compiler works:
    the run goes on without the machine's 1→N columns)."""
    cc = c_compiler()
    exe = OUT / "probe"
    if not cc:
        log("no C compiler (cc, gcc or $CC): the machine's own 1→N speed-up is not measured")
        return None
    r = subprocess.run([cc, "-O2", "-pthread", "-o", str(exe), str(PROBE_SOURCE)], capture_output=True, text=True)
    if r.returncode != 0:
        log(f"{cc} could not build {PROBE_SOURCE.relative_to(ROOT)}: the machine's own 1→N speed-up is not measured\n"
            f"{r.stderr.strip()[-400:]}")
        return None
    return exe


# lib/probe.c's figures, by the key each gets in a one-thread report.
MACHINE = {"machine_speedup": "speedup", "machine_memory_speedup": "memory_speedup"}


def run_probe(probe):
    """The machine's own 1→N speed-ups now (lib/probe.c's medians of 15 pairs of each kind of
    work, ~1 s), by their keys in a one-thread report; None without the probe."""
    if probe is None:
        return None
    try:
        p = subprocess.run([str(probe)], capture_output=True, text=True, timeout=120)
    except subprocess.TimeoutExpired:
        return None
    if p.returncode != 0:
        return None
    line = json.loads(p.stdout)
    return {key: line[k] for key, k in MACHINE.items()}


# ---------------------------------------------------------------------------- the host's steal

# A round during which the hypervisor gave more than this share of the CPUs' time to something
# else is taken again (take_round): on this VM such rounds are the slow spells, a two-thread
# frame then running at one thread's speed (bench/NOTES.md).
STEAL_LIMIT = 0.10
RETAKES = 2  # extra attempts at most; then the least-stolen one is kept


def cpu_ticks(stat="/proc/stat"):
    """The machine's CPU time so far in clock ticks, from the first line of /proc/stat: (stolen,
    total). "steal", its eighth field, is the time the hypervisor ran something else while a vCPU
    had work; guest time is already in "user", so the total is the first eight fields' sum.
    None where there is no such file or field (not Linux, or too old a kernel)."""
    try:
        with open(stat) as f:
            fields = f.readline().split()
    except OSError:
        return None
    if len(fields) < 9 or fields[0] != "cpu":
        return None
    ticks = [int(x) for x in fields[1:9]]
    return ticks[7], sum(ticks)


def steal_share(before, after):
    """The share of the CPUs' time stolen between two `cpu_ticks` readings (None without both,
    or when no tick passed)."""
    if before is None or after is None:
        return None
    stolen, total = after[0] - before[0], after[1] - before[1]
    return stolen / total if total > 0 else None


def take_round(take, ticks=cpu_ticks):
    """One round of a renderer, `take()`, with the share of the CPUs' time the host stole during
    it as `host_steal`. A round stolen from more than STEAL_LIMIT is taken again, at most RETAKES
    times (not one whose frames took over LONG_ROUND_S: they span the spell, and would take
    minutes again), and the least-stolen attempt is kept, with the number of extra attempts as
    `retaken`. Without the host's figures, or on an error, the first attempt is the round."""
    attempts = []
    for _ in range(1 + RETAKES):
        before = ticks()
        rep = take()
        share = steal_share(before, ticks())
        if "error" in rep or share is None:
            return rep
        rep["host_steal"] = round(share, 4)
        attempts.append(rep)
        if share <= STEAL_LIMIT or one_round_is_enough(rep):
            break
    kept = min(attempts, key=lambda r: r["host_steal"])
    kept["retaken"] = len(attempts) - 1
    return kept


# ---------------------------------------------------------------------------- machine


def machine_info():
    cpu = "unknown"
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    mem = None
    try:
        for line in Path("/proc/meminfo").read_text().splitlines():
            if line.startswith("MemTotal"):
                mem = int(line.split()[1]) * 1024
    except OSError:
        pass
    nproc = subprocess.run(["nproc"], capture_output=True, text=True).stdout.strip()
    return {
        "nproc": int(nproc) if nproc.isdigit() else os.cpu_count(),
        "cpu": cpu,
        "memory_bytes": mem,
        "kernel": platform.release(),
        "loadavg_start": [round(x, 2) for x in os.getloadavg()],
    }


def versions(exe):
    def cmd(*c):
        try:
            return subprocess.run(list(c), capture_output=True, text=True, cwd=ROOT, timeout=60).stdout.strip()
        except (OSError, subprocess.TimeoutExpired):
            return None

    dirty = cmd("git", "status", "--porcelain", "--", "crates", "Cargo.toml", "Cargo.lock")
    import hashlib

    return {
        "shadekit": cmd(str(exe), "--version"),
        "shadekit_sha256": hashlib.sha256(Path(exe).read_bytes()).hexdigest()[:16],
        "git": cmd("git", "rev-parse", "--short", "HEAD"),
        "crates_dirty": bool(dirty),
        "rustc": cmd("rustc", "--version"),
        "python": platform.python_version(),
        "node": cmd("node", "--version"),
    }


# ---------------------------------------------------------------------------- pictures


def compare_pictures(name, files):
    """PSNR and share of pixels within 2/255 of shadekit's frame; a side-by-side sheet."""
    import numpy as np
    from PIL import Image, ImageDraw

    imgs = {}
    for r, f in files.items():
        if f and Path(f).is_file():
            imgs[r] = np.asarray(Image.open(f).convert("RGB")).astype(np.int32)
    out = {}
    base = imgs.get("shadekit")
    if base is not None:
        for r, im in imgs.items():
            if r == "shadekit" or im.shape != base.shape:
                continue
            d = np.abs(im - base)
            mse = float((d.astype(np.float64) ** 2).mean())
            dmax = d.max(axis=2)
            out[r] = {
                "psnr_db": round(10 * math.log10(255**2 / mse), 2) if mse > 0 else "inf",
                "within2": round(float((dmax <= 2).mean()), 5),
                "over16_px": int((dmax > 16).sum()),
                "mean_abs": round(float(d.mean()), 3),
            }
    if imgs:
        order = [r for r in ["shadekit", "llvmpipe", "threejs"] if r in imgs]
        h, w = next(iter(imgs.values())).shape[:2]
        sheet = Image.new("RGB", (w * len(order), h * 2 + 16), (0, 0, 0))
        draw = ImageDraw.Draw(sheet)
        for i, r in enumerate(order):
            sheet.paste(Image.fromarray(imgs[r].astype(np.uint8)), (i * w, 16))
            label = {"shadekit": "shadekit", "llvmpipe": "llvmpipe", "threejs": "three.js"}[r]
            if r != "shadekit" and base is not None and r in out:
                diff = np.clip(np.abs(imgs[r] - base) * 8, 0, 255).astype(np.uint8)
                sheet.paste(Image.fromarray(diff), (i * w, 16 + h))
                label += f"  (|diff| x8 below: {out[r]['psnr_db']} dB)"
            draw.text((i * w + 4, 2), label, fill=(255, 255, 255))
        sheet_path = OUT / "pictures" / f"{name}-compare.png"
        sheet.save(sheet_path)
        out["sheet"] = str(sheet_path.relative_to(ROOT))
    return out


# ---------------------------------------------------------------------------- tables


def fmt_ms(r):
    if r is None:
        return "—"
    if "error" in r:
        return "error"
    v = r["median_ms"]
    return f"{v:.1f}" if v >= 10 else f"{v:.2f}"


def ratio(a, b):
    """a's time over b's. For two renderers timed in the same rounds, taken in turn, the median of
    the rounds' ratios: each pairs two times taken seconds apart, so the machine's drift from
    round to round cancels (a ratio of the two medians can pair one's fast round with the
    other's slow one). Otherwise (three.js, one round) the ratio of the two medians."""
    if not a or not b or "error" in a or "error" in b or not b["median_ms"]:
        return None
    by_round = round_ratios(a, b)
    return statistics.median(by_round) if by_round else a["median_ms"] / b["median_ms"]


def machine_speedup(one_thread, key):
    """One of the machine's own 1→N speed-ups (`MACHINE`), taken with the one-thread rounds
    (None: not measured)."""
    return one_thread.get(key) if one_thread and "error" not in one_thread else None


def fmt_ratio(x):
    return "—" if x is None else f"{x:.2f}×"


def case_steal(case):
    """The highest host steal of any renderer's round in a case (None: not measured); three.js's
    one round is not merged, and keeps its `host_steal`."""
    shares = []
    for rep in (case.get(r) for r in RENDERERS):
        if rep:
            shares += rep.get("host_steal_rounds") or ([rep["host_steal"]] if "host_steal" in rep else [])
    return max(shares) if shares else None


def fmt_share(x):
    return "—" if x is None else f"{100 * x:.0f} %"


def fmt_range(xs):
    return "—" if not xs else f"{min(xs):.2f}–{max(xs):.2f}×"


STAGES = [("vertex", "vertex"), ("setup", "set-up"), ("vertex_lighting", "vertex lighting"), ("binning", "binning"),
          ("tiles", "tiles"), ("other", "other")]


def stage_table(cases):
    """Where shadekit's 1080p frames go: each stage's median with all threads and with one, and
    the speed-up (`stages_ms` of `shadekit bench`); no lines without such cases."""
    rows = [c for c in cases if (c["width"], c["height"]) == (1920, 1080)
            and all(c.get(k) and "stages_ms" in c[k] for k in ("shadekit", "shadekit-1"))]
    if not rows:
        return []
    lines = ["", "Where shadekit's 1080p frame goes (`stages_ms`: each stage's median ms with all threads / one thread, "
             "and the speed-up; the median of the rounds' medians):", "",
             "| scene | " + " | ".join(label for _, label in STAGES) + " |", "|---|" + "--:|" * len(STAGES)]
    for c in rows:
        n, one = c["shadekit"]["stages_ms"], c["shadekit-1"]["stages_ms"]
        cells = [stage_cell(n.get(k), one.get(k)) for k, _ in STAGES]
        lines.append(f"| {c['scene']} | " + " | ".join(cells) + " |")
    return lines


def stage_cell(n, one):
    if n is None or one is None:
        return "—"
    fmt = lambda v: f"{v:.1f}" if v >= 10 else f"{v:.2f}"  # noqa: E731
    speed_up = f" ({one / n:.2f}×)" if n >= 0.05 else ""
    return f"{fmt(n)} / {fmt(one)}{speed_up}"


def fmt_tris(n):
    return f"{n / 1e6:.2f} M" if n >= 1e6 else f"{n / 1e3:.1f} k" if n >= 1e3 else str(n)


def tables(res):
    lines = []
    base = res.get("shadekit_baseline_rss_bytes") or 0
    lines.append("| scene | size | triangles | shadekit ms | shadekit 1 thr ms | llvmpipe ms | three.js/SwiftShader ms "
                 "| llvmpipe ÷ shadekit | by round | swiftshader ÷ shadekit | 1→N speed-up | machine's 1→N: arithmetic "
                 "| memory | host steal |")
    lines.append("|---|---|--:|--:|--:|--:|--:|--:|--:|--:|--:|--:|--:|--:|")
    for c in res["cases"]:
        sk, sk1, lp, tj = (c.get(k) for k in ["shadekit", "shadekit-1", "llvmpipe", "threejs"])
        tj_cell = "n/a¹" if c["shading"] == "gouraud" and "threejs" in res["settings"]["renderers"] else fmt_ms(tj)
        lines.append(f"| {c['scene']} | {c['width']}×{c['height']} | {fmt_tris(c['triangles'])} | {fmt_ms(sk)} | {fmt_ms(sk1)} "
                     f"| {fmt_ms(lp)} | {tj_cell} | {fmt_ratio(ratio(lp, sk))} | {fmt_range(round_ratios(lp, sk))} "
                     f"| {fmt_ratio(ratio(tj, sk))} "
                     f"| {fmt_ratio(ratio(sk1, sk))} "
                     + "".join(f"| {fmt_ratio(machine_speedup(sk1, key))} " for key in MACHINE)
                     + f"| {fmt_share(case_steal(c))} |")
    threads = next((c["shadekit"].get("threads") for c in res["cases"] if c.get("shadekit") and "threads" in c["shadekit"]), None)
    lines.append("")
    st = res["settings"]
    rounds = st.get("rounds", 1)
    lines.append(f"Median ms per frame (render + read-back of the 8-bit image), {st['frames']} frames after "
                 f"{st['warmup']} warm-up (and at least {st.get('warmup_ms', 0)} ms of warm-up frames). shadekit = all threads ({threads}); ratios > 1× mean shadekit is faster.")
    if rounds > 1:
        lines.append(f"shadekit (both columns) and llvmpipe: the median of {rounds} rounds' medians, the rounds taken in turn "
                     f"within each case (one round where a renderer's first took over {LONG_ROUND_S} s of frames); \"by round\": the "
                     "lowest and highest llvmpipe ÷ shadekit of one round's two times (how far the machine moved during the "
                     "case). three.js/SwiftShader: one round. A ratio of two renderers timed in the same rounds (llvmpipe ÷ "
                     "shadekit, 1→N) is the median of the rounds' ratios, so that the drift between rounds cancels; the others "
                     "are ratios of the medians.")
    lines.append("1→N speed-up: shadekit 1 thr ÷ shadekit, round by round as above. machine's 1→N: what this machine gave any program at that "
                 "moment, timed by bench/lib/probe.c right after each one-thread round (the median of the rounds'): the "
                 "speed-up of arithmetic alone (eight independent chains per thread, no memory traffic) and of reading an "
                 "8 MiB buffer (each thread its slice), both N× on N free cores with caches of their own; the median of 15 "
                 "pairs each.")
    retaken = sum(c[r].get("retaken", 0) for c in res["cases"] for r in RENDERERS if c.get(r))
    lines.append(f"host steal: the most of the CPUs' time the hypervisor gave to something else during any one round of "
                 f"the case (any renderer's; /proc/stat's steal). A round with over {100 * STEAL_LIMIT:.0f} % is taken again, "
                 f"up to {RETAKES} times, keeping the least-stolen attempt: {retaken} "
                 f"{'round was' if retaken == 1 else 'rounds were'} taken again in this run.")
    lines.append("¹ three.js has no Gouraud shading for MeshPhongMaterial: skipped (shadekit draws the native scene with "
                 "`\"shading\": \"gouraud\"`, llvmpipe lights per vertex).")
    lines.extend(stage_table(res["cases"]))
    lines.append("")
    lines.append(f"Memory and set-up (shadekit: peak RSS of the `shadekit bench` process with all threads, and in brackets net "
                 f"of the process's own {base / MIB:.1f} MiB (a 16×16 frame of 80 triangles); vertex data = "
                 "vertices × 24 B + indices × 4 B; frame = W×H×8 B (RGBA8 + 4-byte depth); budget = vertex data × 3 + frame. "
                 "Set-up, reported apart from the frames: shadekit = load + prepare; llvmpipe = read + upload, then the first "
                 "frame (shader compile); three.js = fetch + ObjectLoader.parse, then the first frame (compile + upload)):")
    lines.append("")
    lines.append("| scene | size | vertex data MiB | frame MiB | budget MiB | shadekit peak RSS MiB (net) | net ≤ budget | shadekit prepare ms "
                 "| llvmpipe upload + 1st frame ms | three.js parse + 1st frame ms |")
    lines.append("|---|---|--:|--:|--:|--:|:-:|--:|--:|--:|")
    for c in res["cases"]:
        sk, lp, tj = c.get("shadekit"), c.get("llvmpipe"), c.get("threejs")
        rss = sk.get("peak_rss_bytes") if sk and "error" not in sk else None
        ok = "—" if rss is None else ("yes" if rss - base <= c["budget_bytes"] else "**no**")
        rss_cell = "—" if rss is None else f"{rss / MIB:.1f} ({(rss - base) / MIB:.1f})"
        prep = f"{sk['prepare_ms']:.1f}" if sk and "error" not in sk else "—"
        lpp = f"{lp['upload_ms']:.1f} + {lp['first_frame_ms']:.1f}" if lp and "error" not in lp else "—"
        tjp = f"{tj['fetch_ms'] + tj['parse_ms']:.1f} + {tj['first_frame_ms']:.1f}" if tj and "error" not in tj else "—"
        lines.append(f"| {c['scene']} | {c['width']}×{c['height']} | {c['vertex_bytes'] / MIB:.1f} | {c['frame_bytes'] / MIB:.1f} "
                     f"| {c['budget_bytes'] / MIB:.1f} | {rss_cell} | {ok} | {prep} | {lpp} | {tjp} |")
    if res.get("cli"):
        cl = res["cli"]
        lines.append("")
        if "error" in cl:
            lines.append(f"Whole CLI (`{cl['command']}`): error: {cl['error']}")
        else:
            lines.append(f"Whole CLI, process start to written PNG (`{cl['command']}`): median {cl['median_ms']:.1f} ms "
                         f"(min {cl['min_ms']:.1f}, max {cl['max_ms']:.1f}) over {cl['runs']} runs.")
    if res.get("pictures"):
        lines.append("")
        lines.append("Picture check at 512×512 (each peer's last frame against shadekit's; sheets in bench/out/pictures/):")
        lines.append("")
        lines.append("| scene | llvmpipe PSNR dB | llvmpipe ≤2/255 | three.js PSNR dB | three.js ≤2/255 |")
        lines.append("|---|--:|--:|--:|--:|")
        for name, p in res["pictures"].items():
            lp, tj = p.get("llvmpipe"), p.get("threejs")
            cell = lambda x, k: "—" if not x else (f"{x[k]}" if k == "psnr_db" else f"{100 * x[k]:.2f} %")  # noqa: E731
            lines.append(f"| {name} | {cell(lp, 'psnr_db')} | {cell(lp, 'within2')} | {cell(tj, 'psnr_db')} | {cell(tj, 'within2')} |")
    errors = [(c["scene"], f"{c['width']}x{c['height']}", r, c[r]["error"]) for c in res["cases"] for r in RENDERERS
              if c.get(r) and "error" in c[r]]
    if errors:
        lines.append("")
        lines.append("Errors:")
        for s, size, r, e in errors:
            lines.append(f"- {s} {size} {LABELS[r]}: {e}")
    if res.get("notes"):
        lines.append("")
        lines.append("Notes:")
        for n in res["notes"]:
            lines.append(f"- {n}")
    return "\n".join(lines)


def header_md(res):
    m, v = res["machine"], res["versions"]
    lp, tj = res["peers"].get("llvmpipe") or {}, res["peers"].get("threejs") or {}
    mem = f", {m['memory_bytes'] / 2**30:.0f} GiB" if m.get("memory_bytes") else ""
    out = [
        f"# shadekit bench — {res['date']}{' (quick)' if res['settings']['quick'] else ''}",
        "",
        f"- Machine: {m['cpu']}, nproc {m['nproc']}{mem}, Linux {m['kernel']}; load average at start "
        f"{' / '.join(map(str, m['loadavg_start']))}, at end {' / '.join(map(str, m.get('loadavg_end', [])))}",
        f"- shadekit: {v['shadekit']} (git {v['git']}{', crates/ modified' if v['crates_dirty'] else ''}), {v['rustc']}",
    ]
    if lp:
        out.append(f"- llvmpipe: {lp.get('GL_RENDERER')}, OpenGL {lp.get('GL_VERSION')} (moderngl {lp.get('moderngl')}, EGL)")
    if tj:
        out.append(f"- three.js {tj.get('three')} (REVISION {tj.get('revision')}) in Chromium {tj.get('chromium')}, "
                   f"WebGL: {tj.get('unmaskedRenderer')}")
    out.append(f"- Harness: {res['harness']['total_s']:.0f} s in all (`{' '.join(['bench/run', *res['argv']])}`)")
    return "\n".join(out)


# ---------------------------------------------------------------------------- main


def main(argv):
    a = parse_args(argv)
    t_start = time.perf_counter()
    phases = {}
    if a.list:
        m = json.loads((SCENES / "manifest.json").read_text()) if (SCENES / "manifest.json").is_file() else None
        print("sizes: 512 (512x512), 1080 (1920x1080), 4k (3840x2160)")
        print("scenes:" if m else "scenes (not generated yet):")
        names = list(m["scenes"]) if m else subprocess.run(["node", str(BENCH / "lib" / "generate-scenes.mjs"), "--list"],
                                                           capture_output=True, text=True).stdout.split()
        for n in names:
            print(f"  {n}" + (f"  ({m['scenes'][n]['triangles']} triangles, {m['scenes'][n]['shading']})" if m else ""))
        return 0

    check_dependencies(a.renderers)
    OUT.mkdir(exist_ok=True)
    lock = take_lock()  # noqa: F841 - held until the process exits
    t = time.perf_counter()
    exe = shadekit_binary(a.no_build)
    try:
        return measure(a, argv, exe, t_start, phases, t)
    finally:
        exe.unlink(missing_ok=True)


def measure(a, argv, exe, t_start, phases, t):
    phases["build_s"] = time.perf_counter() - t
    t = time.perf_counter()
    manifest = ensure_scenes(a.regenerate)
    phases["generate_s"] = time.perf_counter() - t
    names = list(manifest["scenes"])
    if a.scenes:
        pats = split(a.scenes)
        names = [n for n in names if any(fnmatch.fnmatchcase(n, p) for p in pats)]
        if not names:
            raise HarnessError(f"no scene matches {a.scenes!r} (bench/run --list)")
    cams = manifest["cameras"]
    for w, h in a.sizes:
        if not any(abs(asp - w / h) < 1e-3 for asp in cams.values()):
            raise HarnessError(f"no camera for {w}x{h}: the scenes have aspects {', '.join(cams)}")

    OUT.mkdir(exist_ok=True)
    pictures = OUT / "pictures"
    pictures.mkdir(exist_ok=True)
    res = {
        "date": dt.datetime.now(dt.timezone.utc).strftime("%Y-%m-%d %H:%M UTC"),
        "argv": argv,
        "machine": machine_info(),
        "versions": versions(exe),
        "settings": {"quick": a.quick, "frames": a.frames, "warmup": a.warmup, "warmup_ms": a.warmup_ms, "rounds": a.rounds, "renderers": a.renderers,
                     "sizes": [f"{w}x{h}" for w, h in a.sizes], "scenes": names},
        "peers": {},
        "cases": [],
        "notes": [],
    }

    probe = build_probe() if "shadekit-1" in a.renderers else None
    if "shadekit" in a.renderers:
        # The process's own footprint (binary, libraries, thread stacks): a 16x16 frame of 80 triangles.
        base = shadekit_bench_rss(exe, SCENES / manifest["scenes"]["overdraw"]["files"]["shadekit"], "camera-1x1", 16, 16, 1, 0, 0)
        res["shadekit_baseline_rss_bytes"] = base.get("peak_rss_bytes")

    t = time.perf_counter()
    peers = {}
    try:
        if "llvmpipe" in a.renderers:
            env = dict(os.environ, LIBGL_ALWAYS_SOFTWARE="1")
            peers["llvmpipe"] = LinePeer("llvmpipe", [sys.executable, str(BENCH / "lib" / "llvmpipe_peer.py"), "--serve"], env)
            res["peers"]["llvmpipe"] = peers["llvmpipe"].info
        if "threejs" in a.renderers:
            peers["threejs"] = LinePeer("three.js", ["node", str(BENCH / "lib" / "threejs-peer.mjs"), "--serve"])
            res["peers"]["threejs"] = peers["threejs"].info
        phases["peers_start_s"] = time.perf_counter() - t

        cases = [(n, w, h) for n in names for (w, h) in a.sizes]
        t = time.perf_counter()
        picture_files = {}
        for i, (name, w, h) in enumerate(cases, 1):
            s = manifest["scenes"][name]
            camera = next(c for c, asp in cams.items() if abs(asp - w / h) < 1e-3)
            frame_bytes = w * h * 8
            case = {"scene": name, "width": w, "height": h, "shading": s["shading"], "camera": camera,
                    "triangles": s["triangles"], "vertices": s["vertices"], "meshes": s["meshes"],
                    "vertex_bytes": s["vertex_bytes"], "unique_vertex_bytes": s["unique_vertex_bytes"],
                    "frame_bytes": frame_bytes, "budget_bytes": 3 * s["vertex_bytes"] + frame_bytes}
            want_png = (w, h) == (512, 512) and not a.no_pictures
            pngs = picture_files.setdefault(name, {}) if want_png else {}
            sk_file = SCENES / s["files"]["shadekit"]
            # Native scenes (the gouraud variants) have no named cameras: their aspect follows --size.
            sk_cam = camera if s["files"]["shadekit"] == s["files"]["threejs"] else None
            # shadekit and llvmpipe in rounds, taken in turn; the pictures from the first round.
            rounds = {r: [] for r in a.renderers if r in ROUNDED}
            for k in range(a.rounds):
                keep = want_png and k == 0
                for r in rounds:
                    if k > 0 and one_round_is_enough(rounds[r][0]):
                        continue
                    if r == "shadekit":
                        png = pictures / f"{name}-shadekit.png" if keep else None
                        rounds[r].append(take_round(lambda: shadekit_bench_rss(exe, sk_file, sk_cam, w, h, a.frames, a.warmup,
                                                                               a.warmup_ms)))
                        if png:
                            # The picture from a run of its own, so that the PNG encoder's memory is
                            # not in the timed run's peak RSS.
                            shadekit_bench_rss(exe, sk_file, sk_cam, w, h, 1, 0, 0, png=png)
                            pngs["shadekit"] = png
                    elif r == "shadekit-1":
                        rep = take_round(lambda: shadekit_bench_rss(exe, sk_file, sk_cam, w, h, a.frames, a.warmup, a.warmup_ms,
                                                                    threads=1))
                        machine = run_probe(probe)
                        if machine is not None and "error" not in rep:
                            rep.update(machine)
                        rounds[r].append(rep)
                    elif r == "llvmpipe":
                        png = pictures / f"{name}-llvmpipe.png" if keep else None
                        req = {"header": str(SCENES / s["files"]["llvmpipe"]), "camera": camera, "width": w, "height": h,
                               "frames": a.frames, "warmup": a.warmup, "warmup_ms": a.warmup_ms, "png": str(png) if png else None}
                        rounds[r].append(take_round(lambda: peer_report(peers["llvmpipe"].request(req))))
                        if png:
                            pngs["llvmpipe"] = png
            for r, reports in rounds.items():
                case[r] = merge_rounds(reports)
            if "threejs" in a.renderers:
                case["threejs"] = measure_threejs(peers["threejs"], s["files"]["threejs"], camera, w, h, a, want_png,
                                                  pictures / f"{name}-threejs.png")
                if case["threejs"] and case["threejs"].get("picture"):
                    pngs["threejs"] = case["threejs"].pop("picture")
            check_case(case, res["notes"])
            res["cases"].append(case)
            cells = ", ".join(f"{LABELS[r]} {fmt_ms(case.get(r))}" for r in a.renderers)
            log(f"[{i}/{len(cases)}] {name} {w}x{h}: {cells}")
        phases["cases_s"] = time.perf_counter() - t
    finally:
        for p in peers.values():
            p.close()

    if a.cli_runs > 0 and "shadekit" in a.renderers:
        t = time.perf_counter()
        res["cli"] = time_cli(exe, a.cli_runs)
        phases["cli_s"] = time.perf_counter() - t
        log(f"whole CLI: {res['cli'].get('median_ms', res['cli'].get('error'))} ms")

    if not a.no_pictures:
        t = time.perf_counter()
        res["pictures"] = {n: compare_pictures(n, f) for n, f in picture_files.items() if f}
        phases["pictures_s"] = time.perf_counter() - t

    res["machine"]["loadavg_end"] = [round(x, 2) for x in os.getloadavg()]
    phases["total_s"] = time.perf_counter() - t_start
    res["harness"] = {k: round(v, 1) for k, v in phases.items()}

    md = header_md(res) + "\n\n" + tables(res) + "\n"
    dest = Path(a.results) if a.results else (RESULTS if a.canonical else OUT)
    dest.mkdir(parents=True, exist_ok=True)
    (dest / "latest.json").write_text(json.dumps(res, indent=1) + "\n")
    (dest / "latest.md").write_text(md)
    print(md)
    log(f"wrote {(dest / 'latest.md').relative_to(ROOT) if dest.is_relative_to(ROOT) else dest / 'latest.md'} "
        f"and latest.json ({phases['total_s']:.0f} s)")
    return 0


def measure_threejs(peer, scene, camera, w, h, a, want_png, png):
    """One case on the three.js peer (None where the scene has no three.js file); with
    `want_png`, its last frame saved as `png` (named in the report's "picture")."""
    if scene is None:
        return None
    req = {"scene": scene, "camera": camera, "width": w, "height": h, "frames": a.frames, "warmup": a.warmup,
           "warmup_ms": a.warmup_ms, "capture": want_png}
    rep = take_round(lambda: peer_report(peer.request(req)))
    if "error" in rep:
        return rep
    image = rep.pop("image", None)
    if image:
        import base64

        import numpy as np
        from PIL import Image

        rgba = np.frombuffer(base64.b64decode(image), dtype=np.uint8).reshape(h, w, 4)
        Image.fromarray(np.ascontiguousarray(rgba[:, :, :3]), "RGB").save(png)
        rep["picture"] = png
    return rep


def peer_report(rep):
    """A peer's answer as a round's report: without its "ok", or only the error."""
    return rep if rep.pop("ok") else {"error": rep.get("error")}


def one_round_is_enough(report):
    """Whether a renderer's first round of a case spent so long in its frames that they already
    span the machine's drift (an error is not retried either): the 4K overdraw case's llvmpipe
    frames take seconds each, and two more rounds of them would add ten minutes to a run."""
    if "error" in report:
        return True
    frames = report.get("frames", 0) + report.get("warmup_frames", 0)
    return report["median_ms"] * frames / 1000 > LONG_ROUND_S


def merge_rounds(reports):
    """One renderer's rounds of a case as one report: the median of the rounds' medians (their
    list in `rounds_ms`), the extremes of their frames, the highest peak RSS, each stage's median
    of the rounds' (`stages_ms`, shadekit's), the median of the rounds' figures of the machine
    (`MACHINE`, shadekit-1's, where every round has them); the rest (set-up times, warm-up
    frames) from the round whose median is the middle one. An error in any round is the case's
    result."""
    for r in reports:
        if "error" in r:
            return r
    medians = [r["median_ms"] for r in reports]
    middle = sorted(range(len(reports)), key=lambda i: medians[i])[(len(reports) - 1) // 2]
    merged = dict(reports[middle])
    merged["median_ms"] = round(statistics.median(medians), 3)
    merged["rounds_ms"] = medians
    merged["min_ms"] = min(r["min_ms"] for r in reports)
    merged["max_ms"] = max(r["max_ms"] for r in reports)
    rss = [r["peak_rss_bytes"] for r in reports if "peak_rss_bytes" in r]
    if rss:
        merged["peak_rss_bytes"] = max(rss)
    for key in MACHINE:
        # The probe's figures taken with each round (shadekit-1's): the medians of the rounds'.
        machine = [r[key] for r in reports if key in r]
        merged.pop(key, None)
        if machine and len(machine) == len(reports):
            merged[key] = round(statistics.median(machine), 4)
            merged[f"{key}_rounds"] = machine
    # The host's steal in each kept round, and the rounds taken again for it (take_round).
    steal = [r["host_steal"] for r in reports if "host_steal" in r]
    merged.pop("host_steal", None)
    if steal and len(steal) == len(reports):
        merged["host_steal_rounds"] = steal
    merged["retaken"] = sum(r.get("retaken", 0) for r in reports)
    stages = [r["stages_ms"] for r in reports if "stages_ms" in r]
    merged.pop("stages_ms", None)
    if len(stages) == len(reports):
        merged["stages_ms"] = {k: round(statistics.median(s[k] for s in stages), 3) for k in stages[0]}
    return merged


def round_ratios(peer, shadekit):
    """The peer's time over shadekit's, round by round (the rounds were taken in turn); None
    without both, or with one round only."""
    a, b = (x.get("rounds_ms") if x and "error" not in x else None for x in (peer, shadekit))
    if not a or not b or len(a) != len(b) or len(a) < 2 or not all(b):
        return None
    return [x / y for x, y in zip(a, b)]


def check_case(case, notes):
    """Cross-checks: every renderer drew the scene's triangle count."""
    for r in ["shadekit", "threejs"]:
        x = case.get(r)
        if x and "error" not in x and x.get("triangles") not in (None, case["triangles"]):
            notes.append(f"{case['scene']} {case['width']}x{case['height']}: {LABELS[r]} reports {x['triangles']} triangles, "
                         f"the generator {case['triangles']}")


def time_cli(exe, runs):
    """The whole CLI, process start to written PNG: bunny at 512x512, median of `runs`."""
    png = OUT / "cli-bunny.png"
    cmd = [str(exe), "render", str(SCENES / "bunny.json"), "-o", str(png), "--size", "512x512"]
    shown = "shadekit render bench/scenes/bunny.json -o bench/out/cli-bunny.png --size 512x512"
    times = []
    for _ in range(runs + 1):  # the first run warms the page cache, untimed
        if png.exists():
            png.unlink()
        t = time.perf_counter()
        r = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
        dt_ms = (time.perf_counter() - t) * 1000
        if r.returncode != 0 or not png.is_file():
            return {"command": shown, "error": r.stderr.decode(errors="replace").strip()[-300:] or "no PNG written"}
        times.append(dt_ms)
    times = times[1:]
    return {"command": shown, "runs": runs, "median_ms": round(statistics.median(times), 3),
            "min_ms": round(min(times), 3), "max_ms": round(max(times), 3)}


if __name__ == "__main__":
    try:
        sys.exit(main(sys.argv[1:]))
    except HarnessError as e:
        log(f"bench/run: {e}")
        sys.exit(2)
    except KeyboardInterrupt:
        sys.exit(130)
