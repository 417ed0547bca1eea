// The three.js side of the parity harness, run inside headless Chromium (WebGL2 on ANGLE +
// SwiftShader). It exposes `window.parity` with three calls the Node driver makes through
// page.evaluate:
//   info()                       -> which GL implementation renders, and the three.js revision
//   selfCheck(w, h)              -> renders a known scene and checks exact bytes (background hex,
//                                   MeshBasicMaterial 0x808080 reads back 128)
//   render(jsonText, w, h)       -> renders a three.js JSON scene three times: the real render, an
//                                   id image (every mesh drawn in one flat unique colour) and a
//                                   triangle-id image (every triangle in its own colour, for
//                                   diagnosis only), as base64 RGBA, rows top-first.
// One renderer and one canvas serve every scene; each scene's GPU resources are disposed after it.

import * as THREE from 'three';

const canvas = document.createElement('canvas');
document.body.appendChild(canvas);
const renderer = new THREE.WebGLRenderer({ canvas, antialias: false, preserveDrawingBuffer: true });
renderer.setPixelRatio(1);
const gl = renderer.getContext();

/** Id number k (1-based) -> a distinct non-zero 24-bit colour. k·odd mod 2^24 is a bijection. */
function idColor(k) {
  return (Math.imul(k, 0x9e3779) >>> 0) & 0xffffff || 0xffffff;
}

function readPixels(w, h) {
  const buf = new Uint8Array(w * h * 4);
  gl.bindFramebuffer(gl.FRAMEBUFFER, null);
  gl.readPixels(0, 0, w, h, gl.RGBA, gl.UNSIGNED_BYTE, buf);
  // GL rows are bottom-up; images here are top-first.
  const out = new Uint8Array(w * h * 4);
  const row = w * 4;
  for (let y = 0; y < h; y++) out.set(buf.subarray((h - 1 - y) * row, (h - y) * row), y * row);
  return out;
}

function toBase64(bytes) {
  let s = '';
  const CHUNK = 0x8000;
  for (let i = 0; i < bytes.length; i += CHUNK) {
    s += String.fromCharCode.apply(null, bytes.subarray(i, i + CHUNK));
  }
  return btoa(s);
}

/** The first camera in a depth-first (pre-order) walk, the same rule shadekit uses. */
function firstCamera(root) {
  let camera = null;
  root.traverse((o) => {
    if (camera === null && o.isCamera) camera = o;
  });
  return camera;
}

function disposeScene(root) {
  root.traverse((o) => {
    if (o.geometry) o.geometry.dispose();
    const mats = Array.isArray(o.material) ? o.material : o.material ? [o.material] : [];
    for (const m of mats) m.dispose();
  });
  renderer.renderLists.dispose();
}

function copyRasterState(from, to) {
  to.side = from.side;
  to.visible = from.visible;
  to.wireframe = from.wireframe;
  to.depthTest = from.depthTest;
  to.depthWrite = from.depthWrite;
  to.depthFunc = from.depthFunc;
  to.colorWrite = from.colorWrite;
  to.polygonOffset = from.polygonOffset;
  to.polygonOffsetFactor = from.polygonOffsetFactor;
  to.polygonOffsetUnits = from.polygonOffsetUnits;
}

/**
 * Replaces every mesh's material(s) by flat MeshBasicMaterials, one colour per mesh, keeping each
 * material slot's side and depth state. The draw order is kept exactly: three.js sorts opaque items
 * by (renderOrder, material.id, z, object.id), so the id materials are created in the order the
 * real render drew its items (material ids only grow), and renderOrder is left as it was. Depth
 * ties between coplanar objects therefore resolve the same way in both passes.
 */
function applyIdMaterials(meshes, drawn) {
  const perMesh = new Map(); // mesh -> Map(original material -> id material)
  const table = [];
  meshes.forEach((mesh, i) => {
    const color = idColor(i + 1);
    table.push({ id: i + 1, color, name: mesh.name, uuid: mesh.uuid });
    perMesh.set(mesh, { color, map: new Map() });
  });
  const idFor = (mesh, material) => {
    const entry = perMesh.get(mesh);
    let m = entry.map.get(material);
    if (m === undefined) {
      m = new THREE.MeshBasicMaterial({ color: entry.color });
      copyRasterState(material, m);
      entry.map.set(material, m);
    }
    return m;
  };
  for (const { mesh, material } of drawn) idFor(mesh, material); // creation order = draw order
  for (const mesh of meshes) {
    mesh.onBeforeRender = () => {};
    if (Array.isArray(mesh.material)) mesh.material = mesh.material.map((m) => idFor(mesh, m));
    else mesh.material = idFor(mesh, mesh.material);
  }
  return table;
}

const TRIANGLE_VERTEX = `
attribute float triId;
flat varying float vTri;
void main() {
  vTri = triId;
  gl_Position = projectionMatrix * (modelViewMatrix * vec4(position, 1.0));
}`;
const TRIANGLE_FRAGMENT = `
flat varying float vTri;
void main() {
  uint id = uint(vTri + 0.5);
  gl_FragColor = vec4(float((id >> 16u) & 255u), float((id >> 8u) & 255u), float(id & 255u), 255.0) / 255.0;
}`;

/**
 * Diagnosis pass: every triangle of every mesh in its own colour (a 24-bit running number, 0 is
 * the background), so the Node side can tell pixels next to a triangle edge (rasterization) from
 * pixels inside a triangle (shading). Geometries are expanded to non-indexed copies carrying a
 * per-vertex triangle number; materials are created in draw order, as for the id image.
 * Returns the replaced geometries, to dispose.
 */
function applyTriangleMaterials(meshes, drawn) {
  let next = 1;
  const extra = [];
  for (const mesh of meshes) {
    const src = mesh.geometry;
    const g = src.index ? src.toNonIndexed() : src.clone();
    const n = g.attributes.position.count;
    const tri = new Float32Array(n);
    for (let v = 0; v < n; v++) tri[v] = Math.min(next + Math.floor(v / 3), 0xffffff);
    next += Math.floor(n / 3);
    g.setAttribute('triId', new THREE.BufferAttribute(tri, 1));
    mesh.geometry = g;
    extra.push(g);
  }
  const perMesh = new Map(meshes.map((m) => [m, new Map()]));
  const matFor = (mesh, material) => {
    const map = perMesh.get(mesh);
    let m = map.get(material);
    if (m === undefined) {
      m = new THREE.ShaderMaterial({ vertexShader: TRIANGLE_VERTEX, fragmentShader: TRIANGLE_FRAGMENT });
      copyRasterState(material, m);
      map.set(material, m);
      extra.push(m);
    }
    return m;
  };
  for (const { mesh, material } of drawn) matFor(mesh, material);
  for (const mesh of meshes) {
    if (Array.isArray(mesh.material)) mesh.material = mesh.material.map((m) => matFor(mesh, m));
    else mesh.material = matFor(mesh, mesh.material);
  }
  return extra;
}

/** The id material that replaced `material` on `mesh` (same slot). */
function idMaterialFor(mesh, material, oldMaterials, idMaterials, meshes) {
  const i = meshes.indexOf(mesh);
  const old = oldMaterials[i];
  if (!Array.isArray(old)) return idMaterials[i];
  return idMaterials[i][old.indexOf(material)];
}

function render(jsonText, w, h) {
  const t0 = performance.now();
  const json = JSON.parse(jsonText);
  const scene = new THREE.ObjectLoader().parse(json);
  const camera = firstCamera(scene);
  if (camera === null) throw new Error('the scene has no camera');
  // ObjectLoader sets zoom (and view, filmOffset) after building the projection.
  camera.updateProjectionMatrix();
  renderer.setSize(w, h, false);
  renderer.setClearColor(0x000000, 1);

  const meshes = [];
  scene.traverse((o) => {
    if (o.isMesh) meshes.push(o);
  });
  const drawn = [];
  for (const mesh of meshes) {
    mesh.onBeforeRender = (_r, _s, _c, _g, material) => drawn.push({ mesh, material });
  }
  renderer.render(scene, camera);
  const image = readPixels(w, h);
  const t1 = performance.now();

  // Background as three.js will have cleared it: a Color background, else the clear colour.
  let background = null;
  if (scene.background && scene.background.isColor) background = scene.background.getHex();
  else if (scene.background === null) background = 0x000000;

  const oldMaterials = meshes.map((m) => m.material);
  const oldGeometries = meshes.map((m) => m.geometry);
  const table = applyIdMaterials(meshes, drawn);
  scene.background = null;
  scene.fog = null;
  renderer.render(scene, camera);
  const ids = readPixels(w, h);
  const t2 = performance.now();

  // The id materials as drawn, in the same order, stand in for the originals of the triangle pass.
  const idMaterials = meshes.map((m) => m.material);
  const idDrawn = drawn.map(({ mesh, material }) => ({ mesh, material: idMaterialFor(mesh, material, oldMaterials, idMaterials, meshes) }));
  const extra = applyTriangleMaterials(meshes, idDrawn);
  renderer.render(scene, camera);
  const triangles = readPixels(w, h);

  // Dispose the originals, the id materials and the triangle pass's copies.
  meshes.forEach((m, i) => {
    m.material = oldMaterials[i];
    m.geometry = oldGeometries[i];
  });
  disposeScene(scene);
  for (const ms of idMaterials) for (const m of [].concat(ms)) m.dispose();
  for (const x of extra) x.dispose();

  return {
    image: toBase64(image),
    ids: toBase64(ids),
    triangles: toBase64(triangles),
    idTable: table,
    background,
    camera: { type: camera.type, name: camera.name, uuid: camera.uuid, zoom: camera.zoom },
    draws: drawn.length,
    renderMs: t1 - t0,
    idMs: t2 - t1,
  };
}

function info() {
  const ext = gl.getExtension('WEBGL_debug_renderer_info');
  return {
    three: THREE.REVISION,
    webgl2: typeof WebGL2RenderingContext !== 'undefined' && gl instanceof WebGL2RenderingContext,
    version: gl.getParameter(gl.VERSION),
    renderer: gl.getParameter(gl.RENDERER),
    vendor: gl.getParameter(gl.VENDOR),
    unmaskedRenderer: ext ? gl.getParameter(ext.UNMASKED_RENDERER_WEBGL) : null,
    unmaskedVendor: ext ? gl.getParameter(ext.UNMASKED_VENDOR_WEBGL) : null,
    highp: gl.getShaderPrecisionFormat(gl.FRAGMENT_SHADER, gl.HIGH_FLOAT).precision,
  };
}

/**
 * Exactness check of the readback path: a background hex must come back byte for byte, and a
 * MeshBasicMaterial 0x808080 quad must read 128 (decode to linear 0.2158605, encode back).
 */
function selfCheck(w, h) {
  const BG = 0x1a2b3c;
  const scene = new THREE.Scene();
  scene.background = new THREE.Color(BG);
  const camera = new THREE.OrthographicCamera(-1, 1, 1, -1, 0.1, 10);
  camera.position.z = 1;
  scene.add(camera);
  const quad = new THREE.Mesh(new THREE.PlaneGeometry(1, 1), new THREE.MeshBasicMaterial({ color: 0x808080 }));
  scene.add(quad);
  renderer.setSize(w, h, false);
  renderer.render(scene, camera);
  const px = readPixels(w, h);
  disposeScene(scene);
  const at = (x, y) => Array.from(px.subarray((y * w + x) * 4, (y * w + x) * 4 + 4));
  const bg = [(BG >> 16) & 255, (BG >> 8) & 255, BG & 255, 255];
  let bgBad = 0;
  let quadBad = 0;
  for (let y = 0; y < h; y++) {
    for (let x = 0; x < w; x++) {
      const p = at(x, y);
      const inside = x >= w / 4 + 1 && x < (3 * w) / 4 - 1 && y >= h / 4 + 1 && y < (3 * h) / 4 - 1;
      const outside = x < w / 4 - 1 || x >= (3 * w) / 4 + 1 || y < h / 4 - 1 || y >= (3 * h) / 4 + 1;
      if (inside && (p[0] !== 128 || p[1] !== 128 || p[2] !== 128 || p[3] !== 255)) quadBad++;
      if (outside && p.some((v, i) => v !== bg[i])) bgBad++;
    }
  }
  return {
    ok: bgBad === 0 && quadBad === 0,
    background: { expected: bg, sample: at(0, 0), mismatches: bgBad },
    basic808080: { expected: [128, 128, 128, 255], sample: at(w >> 1, h >> 1), mismatches: quadBad },
  };
}

window.parity = { info, selfCheck, render };
window.parityReady = true;
