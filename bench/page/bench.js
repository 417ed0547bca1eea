// The three.js side of bench/run, inside headless Chromium (WebGL2 on ANGLE + SwiftShader).
// `window.bench`, driven by lib/threejs-peer.mjs through page.evaluate:
//   info()                         -> GL strings and the three.js revision
//   load(url, camera, w, h)        -> fetches and parses a three.js JSON scene, sizes the canvas,
//                                     draws the first frame (shader compilation and the buffers'
//                                     upload happen there); reports each step's time apart
//   run(frames, warmup, warmupMs)  -> warm-up frames (and more until warmupMs have passed), then
//                                     the timed frames' times (ms)
//   capture()                      -> the last frame, RGBA base64, rows top-first
//   unload()                       -> disposes the scene's GPU resources
// One frame = renderer.render(scene, camera) + gl.readPixels of the whole canvas into a
// preallocated Uint8Array (readPixels waits for the GPU process to finish drawing), timed with
// performance.now(). WebGLRenderer({antialias: false, preserveDrawingBuffer: true}), pixel ratio 1.

import * as THREE from 'three';

const canvas = document.createElement('canvas');
document.body.appendChild(canvas);
const renderer = new THREE.WebGLRenderer({ canvas, antialias: false, preserveDrawingBuffer: true });
renderer.setPixelRatio(1);
const gl = renderer.getContext();

let current = null; // { scene, camera, w, h, pixels }

function frame() {
  const { scene, camera, w, h, pixels } = current;
  renderer.render(scene, camera);
  gl.readPixels(0, 0, w, h, gl.RGBA, gl.UNSIGNED_BYTE, pixels);
}

function unload() {
  if (!current) return;
  current.scene.traverse((o) => {
    if (o.geometry) o.geometry.dispose();
    for (const m of [].concat(o.material || [])) m.dispose();
  });
  renderer.renderLists.dispose();
  current = null;
}

async function load(url, cameraName, w, h) {
  unload();
  const t0 = performance.now();
  const response = await fetch(url);
  if (!response.ok) throw new Error(`${url}: HTTP ${response.status}`);
  const json = await response.json();
  const t1 = performance.now();
  const scene = new THREE.ObjectLoader().parse(json);
  const camera = scene.getObjectByName(cameraName);
  if (!camera || !camera.isCamera) throw new Error(`${url}: no camera named ${cameraName}`);
  camera.updateProjectionMatrix(); // ObjectLoader sets zoom after building the projection
  renderer.setSize(w, h, false);
  if (gl.drawingBufferWidth !== w || gl.drawingBufferHeight !== h) {
    throw new Error(`the drawing buffer is ${gl.drawingBufferWidth}x${gl.drawingBufferHeight}, not ${w}x${h}`);
  }
  current = { scene, camera, w, h, pixels: new Uint8Array(w * h * 4) };
  const t2 = performance.now();
  frame();
  const t3 = performance.now();
  return {
    fetch_ms: t1 - t0,
    parse_ms: t2 - t1,
    first_frame_ms: t3 - t2,
    triangles: renderer.info.render.triangles,
    calls: renderer.info.render.calls,
  };
}

function run(frames, warmup, warmupMs = 0) {
  const warmStart = performance.now();
  let warmupFrames = 0;
  while (warmupFrames < warmup || performance.now() - warmStart < warmupMs) {
    frame();
    warmupFrames++;
  }
  const times = [];
  for (let i = 0; i < frames; i++) {
    const t = performance.now();
    frame();
    times.push(performance.now() - t);
  }
  return { times, warmup_frames: warmupFrames, triangles: renderer.info.render.triangles, calls: renderer.info.render.calls };
}

function capture() {
  const { w, h, pixels } = current;
  const row = w * 4;
  const out = new Uint8Array(w * h * 4);
  for (let y = 0; y < h; y++) out.set(pixels.subarray((h - 1 - y) * row, (h - y) * row), y * row);
  let s = '';
  for (let i = 0; i < out.length; i += 0x8000) s += String.fromCharCode.apply(null, out.subarray(i, i + 0x8000));
  return btoa(s);
}

function info() {
  const ext = gl.getExtension('WEBGL_debug_renderer_info');
  return {
    three: THREE.REVISION,
    webgl2: typeof WebGL2RenderingContext !== 'undefined' && gl instanceof WebGL2RenderingContext,
    version: gl.getParameter(gl.VERSION),
    renderer: gl.getParameter(gl.RENDERER),
    unmaskedRenderer: ext ? gl.getParameter(ext.UNMASKED_RENDERER_WEBGL) : null,
    unmaskedVendor: ext ? gl.getParameter(ext.UNMASKED_VENDOR_WEBGL) : null,
    maxRenderbufferSize: gl.getParameter(gl.MAX_RENDERBUFFER_SIZE),
    userAgent: navigator.userAgent,
    hardwareConcurrency: navigator.hardwareConcurrency,
  };
}

window.bench = { info, load, run, capture, unload };
window.benchReady = true;
