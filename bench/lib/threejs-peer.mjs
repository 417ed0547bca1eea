#!/usr/bin/env node
// The three.js r187 / SwiftShader peer: one headless Chromium (Debian's binary, launched with
// parity's flags: WebGL2 on ANGLE over SwiftShader) and one page (bench/page/) for the whole run.
// It reuses parity's launcher pieces read-only: CHROMIUM_FLAGS and findChromium from
// parity/lib/threejs.mjs, startServer from parity/lib/server.mjs, and parity's playwright-core.
// The page is served three.js from bench/node_modules/three (the copy that generated the
// scenes) and the scenes from bench/scenes/, on 127.0.0.1 only.
//
// Modes:
//   node lib/threejs-peer.mjs SCENE.json --size WxH [--camera NAME] [--frames N] [--warmup K] [--warmup-ms T] [-o PNG.rgba]
//       one JSON line (times in ms), like `shadekit bench`;
//   node lib/threejs-peer.mjs --serve
//       JSON lines on stdin/stdout for bench/run: first {"ok":true,"info":{...}}, then one reply
//       per request {"scene": "NAME.json", "camera", "width", "height", "frames", "warmup",
//       "warmup_ms", "capture": bool}; a capture comes back as base64 RGBA, rows top-first.

import fs from 'node:fs';
import path from 'node:path';
import readline from 'node:readline';
import { createRequire } from 'node:module';
import { fileURLToPath } from 'node:url';
import { CHROMIUM_FLAGS, findChromium } from '../../parity/lib/threejs.mjs';
import { startServer } from '../../parity/lib/server.mjs';

const HERE = path.dirname(fileURLToPath(import.meta.url));
const BENCH = path.resolve(HERE, '..');
const PARITY = path.resolve(BENCH, '..', 'parity');
const { chromium } = createRequire(path.join(PARITY, 'lib', 'threejs.mjs'))('playwright-core');

// A 4K frame of two million triangles on two cores must not trip the GPU process's hang watchdog.
const EXTRA_FLAGS = ['--disable-gpu-watchdog'];

const median = (xs) => {
  const s = [...xs].sort((a, b) => a - b);
  const n = s.length;
  return n % 2 ? s[(n - 1) / 2] : (s[n / 2 - 1] + s[n / 2]) / 2;
};
const r3 = (x) => Math.round(x * 1000) / 1000;

export class ThreePeer {
  static async start() {
    const self = new ThreePeer();
    self.server = await startServer({
      '/page/': path.join(BENCH, 'page'),
      '/three/': path.join(BENCH, 'node_modules', 'three'),
      '/scenes/': path.join(BENCH, 'scenes'),
    });
    self.browser = await chromium.launch({ executablePath: findChromium(), headless: true, args: [...CHROMIUM_FLAGS, ...EXTRA_FLAGS] });
    self.page = await self.browser.newPage();
    self.errors = [];
    self.page.on('console', (m) => {
      if (m.type() === 'error') self.errors.push(m.text());
    });
    self.page.on('pageerror', (e) => self.errors.push(String(e)));
    await self.page.goto(`${self.server.url}/page/index.html`);
    await self.page.waitForFunction(() => window.benchReady === true, null, { timeout: 60000 });
    const gl = await self.page.evaluate(() => window.bench.info());
    const threePkg = JSON.parse(fs.readFileSync(path.join(BENCH, 'node_modules', 'three', 'package.json'), 'utf8'));
    self.info = { ...gl, chromium: self.browser.version(), three: threePkg.version, revision: gl.three };
    if (!/swiftshader/i.test(`${gl.renderer} ${gl.unmaskedRenderer}`)) {
      throw new Error(`WebGL renders on ${gl.unmaskedRenderer || gl.renderer}, not SwiftShader`);
    }
    return self;
  }

  /** scene: a file name inside bench/scenes/. */
  async bench({ scene, camera, width, height, frames, warmup, warmup_ms = 0, capture = false }) {
    this.errors = [];
    const load = await this.page.evaluate(([u, c, w, h]) => window.bench.load(u, c, w, h), [`/scenes/${scene}`, camera, width, height]);
    const run = await this.page.evaluate(([f, k, ms]) => window.bench.run(f, k, ms), [frames, warmup, warmup_ms]);
    const image = capture ? await this.page.evaluate(() => window.bench.capture()) : null;
    await this.page.evaluate(() => window.bench.unload());
    const t = run.times;
    return {
      scene: path.basename(scene, '.json'),
      width,
      height,
      camera,
      triangles: run.triangles,
      calls: run.calls,
      frames,
      warmup,
      warmup_frames: run.warmup_frames,
      median_ms: r3(median(t)),
      min_ms: r3(Math.min(...t)),
      max_ms: r3(Math.max(...t)),
      fetch_ms: r3(load.fetch_ms),
      parse_ms: r3(load.parse_ms),
      first_frame_ms: r3(load.first_frame_ms),
      frames_ms: t.map(r3),
      warnings: this.errors.slice(),
      image,
    };
  }

  async close() {
    if (this.browser) await this.browser.close();
    if (this.server) await this.server.close();
  }
}

function parseArgs(argv) {
  const a = { frames: 20, warmup: 3, warmup_ms: 0, size: [512, 512], camera: null, output: null, serve: false, scene: null };
  for (let i = 0; i < argv.length; i++) {
    const v = argv[i];
    if (v === '--serve') a.serve = true;
    else if (v === '--frames') a.frames = Number(argv[++i]);
    else if (v === '--warmup') a.warmup = Number(argv[++i]);
    else if (v === '--warmup-ms') a.warmup_ms = Number(argv[++i]);
    else if (v === '--camera') a.camera = argv[++i];
    else if (v === '-o' || v === '--output') a.output = argv[++i];
    else if (v === '--size') {
      const m = /^(\d+)x(\d+)$/.exec(argv[++i] || '');
      if (!m) throw new Error('--size must be WxH');
      a.size = [Number(m[1]), Number(m[2])];
    } else if (v === '-h' || v === '--help') {
      console.log('usage: node lib/threejs-peer.mjs SCENE.json --size WxH [--camera NAME] [--frames N] [--warmup K] [--warmup-ms T] [-o OUT.rgba]\n       node lib/threejs-peer.mjs --serve');
      process.exit(0);
    } else if (!a.scene) a.scene = v;
    else throw new Error(`unexpected argument ${v}`);
  }
  return a;
}

function cameraFor(width, height) {
  const manifest = JSON.parse(fs.readFileSync(path.join(BENCH, 'scenes', 'manifest.json'), 'utf8'));
  const hit = Object.entries(manifest.cameras).find(([, aspect]) => Math.abs(aspect - width / height) < 1e-3);
  if (!hit) throw new Error(`no camera for aspect ${width}x${height}`);
  return hit[0];
}

async function serve() {
  let peer;
  try {
    peer = await ThreePeer.start();
  } catch (e) {
    process.stdout.write(JSON.stringify({ ok: false, error: String(e && e.message ? e.message : e) }) + '\n');
    return 2;
  }
  process.stdout.write(JSON.stringify({ ok: true, info: peer.info }) + '\n');
  const rl = readline.createInterface({ input: process.stdin });
  for await (const line of rl) {
    if (!line.trim()) continue;
    const req = JSON.parse(line);
    if (req.cmd === 'quit') break;
    try {
      const r = await peer.bench(req);
      process.stdout.write(JSON.stringify({ ok: true, ...r }) + '\n');
    } catch (e) {
      process.stdout.write(JSON.stringify({ ok: false, error: String(e && e.message ? e.message : e), warnings: peer.errors }) + '\n');
    }
  }
  await peer.close();
  return 0;
}

async function main() {
  const a = parseArgs(process.argv.slice(2));
  if (a.serve) return serve();
  if (!a.scene) throw new Error('a scene (a file in bench/scenes/) is needed');
  const peer = await ThreePeer.start();
  try {
    const [w, h] = a.size;
    const r = await peer.bench({ scene: path.basename(a.scene), camera: a.camera || cameraFor(w, h), width: w, height: h, frames: a.frames, warmup: a.warmup, warmup_ms: a.warmup_ms, capture: !!a.output });
    if (a.output) fs.writeFileSync(a.output, Buffer.from(r.image, 'base64'));
    delete r.image;
    delete r.frames_ms;
    console.log(JSON.stringify({ ...r, chromium: peer.info.chromium }));
  } finally {
    await peer.close();
  }
  return 0;
}

if (process.argv[1] && path.resolve(process.argv[1]) === fileURLToPath(import.meta.url)) {
  main().then(
    (code) => process.exit(code),
    (e) => {
      console.error(`threejs-peer: ${e && e.stack ? e.stack : e}`);
      process.exit(2);
    },
  );
}
