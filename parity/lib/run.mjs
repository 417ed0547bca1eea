// parity/run: renders each scene with three.js (headless Chromium) and with shadekit, compares,
// prints one row per scene and writes results/<scene>/{expected,actual,diff,ids}.png plus
// results/report.json and results/report.md.
//
// Exit codes: 0 every scene passes (or is a documented exception that still meets its recorded
// figures), 1 some scene fails, 2 harness error (no browser, a three.js error, bad arguments,
// shadekit cannot be built, the readback self-check fails).

import fs from 'node:fs';
import path from 'node:path';
import { spawn, spawnSync } from 'node:child_process';
import { fileURLToPath } from 'node:url';
import { PNG } from 'pngjs';
import { ThreeSide } from './threejs.mjs';
import { backgroundMismatches, compareImages, decodeIds, decodeTriangles, formatPsnr, silhouetteMask } from './compare.mjs';

const HERE = path.dirname(fileURLToPath(import.meta.url));
const PARITY = path.resolve(HERE, '..');
const REPO = path.resolve(PARITY, '..');

export const THRESHOLDS = { within2: 0.995, psnrOff: 45 };

const USAGE = `usage: parity/run [options] [SCENE.json ...]

Renders each scene (default: parity/scenes/*.json) with three.js 0.187.0 in headless Chromium
and with shadekit, and compares them.

options:
  --expected-only     render only the three.js side (expected.png, ids.png)
  --results DIR       output folder (default parity/results)
  --size WxH          image size (default 640x480)
  --shadekit PATH     shadekit binary (default: $SHADEKIT, else cargo build --release)
  --no-build          do not run cargo build; use target/release/shadekit as it is
  --timeout S         seconds one shadekit render may take (default 120)
  -h, --help          this text

environment: SHADEKIT (binary), CHROMIUM (the real Chromium binary, not a wrapper script)
exit: 0 all pass, 1 some scene fails, 2 harness error`;

class UsageError extends Error {}

function parseArgs(argv) {
  const o = {
    expectedOnly: false,
    results: path.join(PARITY, 'results'),
    size: [640, 480],
    shadekit: process.env.SHADEKIT || null,
    build: true,
    timeout: 120,
    scenes: [],
  };
  for (let i = 0; i < argv.length; i++) {
    const a = argv[i];
    const val = () => {
      if (i + 1 >= argv.length) throw new UsageError(`${a} needs a value`);
      return argv[++i];
    };
    if (a === '-h' || a === '--help') o.help = true;
    else if (a === '--expected-only') o.expectedOnly = true;
    else if (a === '--results') o.results = path.resolve(val());
    else if (a === '--shadekit') o.shadekit = path.resolve(val());
    else if (a === '--no-build') o.build = false;
    else if (a === '--timeout') o.timeout = Number(val());
    else if (a === '--size') {
      const m = /^(\d+)[xX](\d+)$/.exec(val());
      if (!m || +m[1] < 1 || +m[2] < 1) throw new UsageError('--size wants WxH, e.g. 640x480');
      o.size = [+m[1], +m[2]];
    } else if (a.startsWith('-')) throw new UsageError(`unknown option ${a}`);
    else o.scenes.push(path.resolve(a));
  }
  if (!(o.timeout > 0)) throw new UsageError('--timeout wants a positive number of seconds');
  if (o.scenes.length === 0) {
    const dir = path.join(PARITY, 'scenes');
    o.scenes = fs
      .readdirSync(dir)
      .filter((f) => f.endsWith('.json'))
      .sort()
      .map((f) => path.join(dir, f));
  }
  for (const s of o.scenes) if (!fs.existsSync(s)) throw new UsageError(`no such scene: ${s}`);
  return o;
}

function sceneName(file) {
  return path.basename(file).replace(/\.json$/, '');
}

function writePng(file, w, h, rgba) {
  const png = new PNG({ width: w, height: h });
  Buffer.from(rgba.buffer, rgba.byteOffset, rgba.byteLength).copy(png.data);
  fs.writeFileSync(file, PNG.sync.write(png));
}

function readPng(file) {
  const png = PNG.sync.read(fs.readFileSync(file));
  if (png.depth && png.depth !== 8) throw new Error(`${file}: ${png.depth}-bit PNG, expected 8-bit`);
  return png;
}

/** Finds or builds the shadekit binary. Throws (harness error) when it cannot. */
function shadekitBinary(o) {
  if (o.shadekit) {
    if (!fs.existsSync(o.shadekit)) throw new Error(`shadekit binary ${o.shadekit} does not exist`);
    return o.shadekit;
  }
  const target = process.env.CARGO_TARGET_DIR ? path.resolve(REPO, process.env.CARGO_TARGET_DIR) : path.join(REPO, 'target');
  const bin = path.join(target, 'release', 'shadekit');
  if (o.build) {
    log('building shadekit: cargo build --release -p shadekit-cli');
    const r = spawnSync('cargo', ['build', '--release', '--locked', '-p', 'shadekit-cli'], { cwd: REPO, stdio: ['ignore', 'inherit', 'inherit'] });
    if (r.error) throw new Error(`cargo build failed to start: ${r.error.message}`);
    if (r.status !== 0) throw new Error(`cargo build --release -p shadekit-cli exited ${r.status}`);
  }
  if (!fs.existsSync(bin)) throw new Error(`${bin} not found (build it, or set SHADEKIT)`);
  return bin;
}

function runShadekit(bin, scene, out, [w, h], timeoutS) {
  return new Promise((resolve) => {
    const t0 = Date.now();
    const child = spawn(bin, ['render', scene, '-o', out, '--size', `${w}x${h}`], { stdio: ['ignore', 'pipe', 'pipe'] });
    let stdout = '';
    let stderr = '';
    child.stdout.on('data', (d) => (stdout += d));
    child.stderr.on('data', (d) => (stderr += d));
    const timer = setTimeout(() => child.kill('SIGKILL'), timeoutS * 1000);
    child.on('error', (err) => {
      clearTimeout(timer);
      resolve({ code: -1, stdout, stderr: String(err), ms: Date.now() - t0 });
    });
    child.on('close', (code, signal) => {
      clearTimeout(timer);
      resolve({ code: code ?? -1, signal, stdout, stderr, ms: Date.now() - t0 });
    });
  });
}

function loadExceptions() {
  const file = path.join(PARITY, 'exceptions.json');
  if (!fs.existsSync(file)) return {};
  const j = JSON.parse(fs.readFileSync(file, 'utf8'));
  return j.scenes || {};
}

const log = (...a) => console.error(...a);

function pct(x) {
  return (100 * x).toFixed(3) + '%';
}

function verdict(m, exception) {
  const meets = (t) => m.within2 >= t.within2 && m.psnrOff >= t.psnrOff;
  if (meets(THRESHOLDS)) return 'PASS';
  if (exception && meets(exception)) return 'EXCEPTION';
  return 'FAIL';
}

const COLS = [
  ['scene', 26, 'l'],
  ['PSNR off-sil dB', 15, 'r'],
  ['max|Δ| R/G/B', 13, 'r'],
  ['≤2/255', 9, 'r'],
  ['off>2', 6, 'r'],
  ['in>2', 5, 'r'],
  ['sil>2', 6, 'r'],
  ['status', 10, 'l'],
];

function row(cells) {
  return cells.map((c, i) => (COLS[i][2] === 'l' ? String(c).padEnd(COLS[i][1]) : String(c).padStart(COLS[i][1]))).join(' ');
}

function cellsFor(r) {
  if (!r.metrics) return [r.name, '-', '-', '-', '-', '-', '-', r.status];
  const m = r.metrics;
  return [r.name, formatPsnr(m.psnrOff), m.maxDelta.join('/'), pct(m.within2), m.offDiffer, m.innerDiffer, m.silDiffer, r.status];
}

function markdownReport(report) {
  const lines = [];
  lines.push('# shadekit vs three.js parity report', '');
  lines.push(`- three.js r${report.three.three}, ${report.three.unmaskedRenderer}`);
  lines.push(`- Chromium ${report.browserVersion}, size ${report.size.join('×')}`);
  lines.push(`- thresholds: ≥ ${THRESHOLDS.within2 * 100} % of pixels within 2/255, ≥ ${THRESHOLDS.psnrOff} dB PSNR off silhouettes`);
  lines.push(`- total ${(report.totalMs / 1000).toFixed(1)} s`, '');
  lines.push('| scene | PSNR off-sil (dB) | max\\|Δ\\| R/G/B | within 2/255 | off-sil > 2 | inside triangles > 2 | sil > 2 | sil px | status | note |');
  lines.push('|---|---:|---:|---:|---:|---:|---:|---:|---|---|');
  for (const r of report.scenes) {
    const m = r.metrics;
    const note = (r.note || '').replace(/\|/g, '\\|').replace(/\n/g, ' ');
    if (!m) lines.push(`| ${r.name} | | | | | | | | ${r.status} | ${note} |`);
    else
      lines.push(
        `| ${r.name} | ${formatPsnr(m.psnrOff)} | ${m.maxDelta.join('/')} | ${pct(m.within2)} | ${m.offDiffer} | ${m.innerDiffer} | ${m.silDiffer} | ${m.silPixels} | ${r.status} | ${note} |`,
      );
  }
  lines.push('');
  return lines.join('\n');
}

async function main() {
  let o;
  try {
    o = parseArgs(process.argv.slice(2));
  } catch (e) {
    if (e instanceof UsageError) {
      log(`parity/run: ${e.message}\n\n${USAGE}`);
      return 2;
    }
    throw e;
  }
  if (o.help) {
    console.log(USAGE);
    return 0;
  }
  const t0 = Date.now();
  const [w, h] = o.size;
  const exceptions = loadExceptions();
  const harnessErrors = [];

  let bin = null;
  if (!o.expectedOnly) {
    try {
      bin = shadekitBinary(o);
    } catch (e) {
      log(`parity/run: ${e.message}`);
      return 2;
    }
  }

  const tBuilt = Date.now();
  let three;
  try {
    three = await ThreeSide.start({ log });
  } catch (e) {
    log(`parity/run: cannot start Chromium: ${e.message}`);
    return 2;
  }
  const tStarted = Date.now();
  const report = { size: o.size, browserVersion: three.browserVersion, executablePath: three.executablePath, scenes: [] };
  try {
    report.three = await three.info();
    log(`three.js r${report.three.three} on ${report.three.unmaskedRenderer} (${report.three.version}); Chromium ${three.browserVersion}`);
    if (!/swiftshader/i.test(report.three.unmaskedRenderer || '')) {
      log('parity/run: warning: the WebGL renderer is not SwiftShader; pixels may differ from the recorded figures');
    }
    const check = await three.selfCheck(w, h);
    report.selfCheck = check;
    if (!check.ok) {
      log(`parity/run: readback self-check failed: ${JSON.stringify(check)}`);
      return 2;
    }
    log(`self-check: background hex and MeshBasicMaterial 0x808080 -> 128 read back exactly`);

    fs.mkdirSync(o.results, { recursive: true });
    if (o.expectedOnly) console.log(['scene'.padEnd(26), 'three.js ms', 'draws', 'meshes', 'bg exact'].join(' '));
    else console.log(row(COLS.map((c) => c[0])));
    let threeMs = 0;
    let shadekitMs = 0;
    for (const file of o.scenes) {
      const name = sceneName(file);
      const dir = path.join(o.results, name);
      fs.rmSync(dir, { recursive: true, force: true });
      fs.mkdirSync(dir, { recursive: true });
      const r = { name, file: path.relative(process.cwd(), file) };
      report.scenes.push(r);
      const text = fs.readFileSync(file, 'utf8');

      // shadekit renders in its own process while the browser renders the same scene.
      const actualFile = path.join(dir, 'actual.png');
      const sk = bin ? runShadekit(bin, file, actualFile, o.size, o.timeout) : null;

      let ex;
      const ts = Date.now();
      try {
        ex = await three.render(text, w, h);
      } catch (e) {
        const msg = String(e.message || e).split('\n')[0];
        harnessErrors.push(`${name}: three.js: ${msg}`);
        r.status = 'ERROR';
        r.note = `three.js: ${msg}`;
        if (sk) await sk;
        console.log(row(cellsFor(r)));
        continue;
      }
      threeMs += Date.now() - ts;
      writePng(path.join(dir, 'expected.png'), w, h, ex.image);
      writePng(path.join(dir, 'ids.png'), w, h, ex.ids);
      writePng(path.join(dir, 'triangles.png'), w, h, ex.triangles);
      const { ids, unknown } = decodeIds(ex.ids, ex.idTable, w, h);
      const bgBad = backgroundMismatches(ex.image, ids, ex.background, w, h);
      r.threejs = { ms: Math.round(ex.renderMs + ex.idMs), draws: ex.draws, objects: ex.idTable.length, camera: ex.camera };
      r.threejs.backgroundMismatches = bgBad;
      if (unknown) harnessErrors.push(`${name}: ${unknown} id-image pixels with no known id colour`);
      if (bgBad) harnessErrors.push(`${name}: ${bgBad} background pixels differ from the background hex`);
      if (ex.warnings.length) r.threejs.warnings = ex.warnings;

      if (!sk) {
        r.status = unknown || bgBad ? 'ERROR' : 'RENDERED';
        console.log(
          [name.padEnd(26), String(r.threejs.ms).padStart(11), String(ex.draws).padStart(5), String(ex.idTable.length).padStart(6), bgBad ? `NO (${bgBad})` : 'yes'].join(' '),
        );
        continue;
      }

      const res = await sk;
      shadekitMs += res.ms;
      r.shadekit = { ms: res.ms, exit: res.code };
      if (res.code !== 0 || !fs.existsSync(actualFile)) {
        const msg = (res.stderr || res.stdout || `exit ${res.code}${res.signal ? ' ' + res.signal : ''}`).trim().split('\n').slice(-1)[0];
        r.status = 'FAIL';
        r.note = `shadekit: ${msg}`;
        r.shadekit.stderr = res.stderr.trim();
        console.log(row(cellsFor(r)) + `  ${r.note}`);
        continue;
      }
      let act;
      try {
        act = readPng(actualFile);
      } catch (e) {
        r.status = 'FAIL';
        r.note = `shadekit output: ${e.message}`;
        console.log(row(cellsFor(r)) + `  ${r.note}`);
        continue;
      }
      if (act.width !== w || act.height !== h) {
        r.status = 'FAIL';
        r.note = `shadekit wrote ${act.width}x${act.height}, expected ${w}x${h}`;
        console.log(row(cellsFor(r)) + `  ${r.note}`);
        continue;
      }
      const mask = silhouetteMask(ids, w, h);
      const triangleMask = silhouetteMask(decodeTriangles(ex.triangles, w, h), w, h);
      const m = compareImages(ex.image, act.data, mask, w, h, { triangleMask });
      writePng(path.join(dir, 'diff.png'), w, h, m.diff);
      delete m.diff;
      r.metrics = m;
      const exc = exceptions[name];
      r.status = verdict(m, exc);
      if (exc) r.note = `documented exception, floors ${pct(exc.within2)} and ${exc.psnrOff} dB (exceptions.json)`;
      console.log(row(cellsFor(r)));
    }
    report.threeMs = threeMs;
    report.shadekitMs = shadekitMs;
  } finally {
    await three.close();
  }
  report.buildMs = tBuilt - t0;
  report.startupMs = tStarted - tBuilt;
  report.totalMs = Date.now() - t0;
  report.harnessErrors = harnessErrors;

  const counts = {};
  for (const r of report.scenes) counts[r.status] = (counts[r.status] || 0) + 1;
  report.counts = counts;
  fs.writeFileSync(path.join(o.results, 'report.json'), JSON.stringify(report, (k, v) => (v === Infinity ? 'inf' : v), 2) + '\n');
  if (!o.expectedOnly) fs.writeFileSync(path.join(o.results, 'report.md'), markdownReport(report));

  const summary = Object.entries(counts)
    .map(([k, v]) => `${v} ${k}`)
    .join(', ');
  log(
    `\n${report.scenes.length} scenes: ${summary}; total ${(report.totalMs / 1000).toFixed(1)} s ` +
      `(${o.expectedOnly ? '' : `shadekit build ${(report.buildMs / 1000).toFixed(1)} s, `}browser start ${(report.startupMs / 1000).toFixed(1)} s, three.js ${(report.threeMs / 1000).toFixed(1)} s` +
      (o.expectedOnly ? '' : `, shadekit ${(report.shadekitMs / 1000).toFixed(1)} s (overlapped)`) +
      `); results in ${path.relative(process.cwd(), o.results) || '.'}`,
  );
  for (const e of harnessErrors) log(`harness error: ${e}`);
  if (harnessErrors.length) return 2;
  if (!o.expectedOnly && report.scenes.some((r) => r.status === 'FAIL' || r.status === 'ERROR')) return 1;
  return 0;
}

main().then(
  (code) => process.exit(code),
  (e) => {
    log(`parity/run: harness error: ${e.stack || e}`);
    process.exit(2);
  },
);
