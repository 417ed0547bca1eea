#!/usr/bin/env node
// Builds the benchmark scenes with three.js r187 (bench/node_modules/three, pinned in
// bench/package-lock.json) and writes, for every scene, the file each renderer gets:
//
//   scenes/NAME.json          three.js JSON (ObjectLoader 4.x): scene.updateMatrixWorld(true),
//                             then scene.toJSON(). shadekit and three.js read it (not written
//                             for the gouraud variants: three.js has no Gouraud Phong).
//   scenes/NAME.native.json   shadekit's native scene (shared/DESIGN.md §4), only for the
//                             gouraud variants ("shading": "gouraud" exists only there).
//   scenes/NAME.mesh.json     the llvmpipe peer's header: cameras (view and projection matrices),
//                             lights, materials, draw ranges, and where the arrays lie in
//   scenes/KEY.mesh.bin       little-endian float32 world-space positions and normals, then uint32
//                             indices (KEY: variants of one mesh share one file).
//   scenes/manifest.json      per scene: triangles, vertices, vertex-data bytes, the files above,
//                             and the hash of this generator (bench/run regenerates when it moves).
//
// Every file comes from the same three.js objects, so all renderers draw the same triangles with
// the same cameras and lights. Each scene holds two cameras, "camera-1x1" (first, for 512x512)
// and "camera-16x9" (for 1920x1080 and 3840x2160): same position, target and vertical fov.
// Output is deterministic: uuids and placements come from seeded PRNGs.
//
// Usage: node lib/generate-scenes.mjs [--out DIR] [--list]

import fs from 'node:fs';
import path from 'node:path';
import crypto from 'node:crypto';
import { fileURLToPath } from 'node:url';
import * as THREE from 'three';
import { assignUuids, hashString, mulberry32 } from '../../parity/lib/determinism.mjs';
import bunny from 'bunny';

const HERE = path.dirname(fileURLToPath(import.meta.url));
const BENCH = path.resolve(HERE, '..');
const DEG = Math.PI / 180;

export const CAMERAS = { 'camera-1x1': 1, 'camera-16x9': 16 / 9 };

// ---------------------------------------------------------------- helpers



/**
 * The two cameras, framing a bounding sphere (centre c, radius r) from direction `dir`, plus the
 * light rig every scene shares: one AmbientLight, one DirectionalLight (with its target in the
 * scene), one PointLight whose intensity gives about `pointAtCentre` at the centre (decay 2).
 * Returns the target for the native writer.
 */
function rig(scene, c, r, { dir = [0.35, 0.3, 1], fov = 35, fill = 1.0, near = null, far = null } = {}) {
  const d = new THREE.Vector3(...dir).normalize();
  const dist = (fill * r) / Math.sin((fov / 2) * DEG);
  const eye = c.clone().addScaledVector(d, dist);
  for (const [name, aspect] of Object.entries(CAMERAS)) {
    const camera = new THREE.PerspectiveCamera(fov, aspect, near ?? Math.max(dist - 2 * r, dist * 0.01), far ?? dist + 2 * r);
    camera.name = name;
    camera.position.copy(eye);
    scene.add(camera);
    camera.updateMatrixWorld(true);
    camera.lookAt(c);
    camera.updateProjectionMatrix();
  }
  scene.add(new THREE.AmbientLight(0xffffff, 0.5));
  const sun = new THREE.DirectionalLight(0xffffff, 1.8);
  sun.position.copy(c).add(new THREE.Vector3(0.5, 1.0, 0.7).multiplyScalar(3 * r));
  sun.target.position.copy(c);
  scene.add(sun);
  scene.add(sun.target);
  const lamp = new THREE.PointLight(0xffc890, 1, 0, 2);
  lamp.position.copy(c).add(new THREE.Vector3(-1.1, 0.5, 0.9).multiplyScalar(1.3 * r));
  lamp.intensity = 1.5 * lamp.position.distanceToSquared(c);
  scene.add(lamp);
  return { target: c.clone() };
}

const phong = (color, extra = {}) => new THREE.MeshPhongMaterial({ color, specular: 0x555555, shininess: 50, ...extra });

// ---------------------------------------------------------------- the bunny

/** Angle-weighted vertex normals of an indexed triangle mesh (flat arrays). */
function angleWeightedNormals(pos, idx) {
  const n = new Float64Array(pos.length);
  const a = new THREE.Vector3();
  const b = new THREE.Vector3();
  const c = new THREE.Vector3();
  const e1 = new THREE.Vector3();
  const e2 = new THREE.Vector3();
  const fn = new THREE.Vector3();
  for (let t = 0; t < idx.length; t += 3) {
    const v = [idx[t], idx[t + 1], idx[t + 2]];
    a.fromArray(pos, v[0] * 3);
    b.fromArray(pos, v[1] * 3);
    c.fromArray(pos, v[2] * 3);
    fn.crossVectors(e1.subVectors(b, a), e2.subVectors(c, a)).normalize();
    const corners = [
      [a, b, c],
      [b, c, a],
      [c, a, b],
    ];
    for (let k = 0; k < 3; k++) {
      const [p, q, s] = corners[k];
      const angle = e1.subVectors(q, p).angleTo(e2.subVectors(s, p));
      n[v[k] * 3] += fn.x * angle;
      n[v[k] * 3 + 1] += fn.y * angle;
      n[v[k] * 3 + 2] += fn.z * angle;
    }
  }
  for (let i = 0; i < n.length; i += 3) {
    const l = Math.hypot(n[i], n[i + 1], n[i + 2]) || 1;
    n[i] /= l;
    n[i + 1] /= l;
    n[i + 2] /= l;
  }
  return n;
}

/**
 * One level of midpoint subdivision: every triangle into four through its edge midpoints, shared
 * per edge so the mesh stays connected and watertight. A midpoint's normal is the normalised sum
 * of its edge's end normals, so the smooth normals of the original mesh carry through (the
 * midpoints lie on the flat original faces: normals recomputed from the subdivided triangles
 * would shade every original face flat).
 */
function subdivide({ positions, normals, indices }) {
  const nv = positions.length / 3;
  const pos = Array.from(positions);
  const nor = Array.from(normals);
  const mid = new Map();
  const midpoint = (i, j) => {
    const key = i < j ? i * nv + j : j * nv + i;
    let m = mid.get(key);
    if (m === undefined) {
      m = pos.length / 3;
      for (let k = 0; k < 3; k++) pos.push((positions[i * 3 + k] + positions[j * 3 + k]) / 2);
      const nx = normals[i * 3] + normals[j * 3];
      const ny = normals[i * 3 + 1] + normals[j * 3 + 1];
      const nz = normals[i * 3 + 2] + normals[j * 3 + 2];
      const l = Math.hypot(nx, ny, nz) || 1;
      nor.push(nx / l, ny / l, nz / l);
      mid.set(key, m);
    }
    return m;
  };
  const out = new Uint32Array(indices.length * 4);
  let o = 0;
  for (let t = 0; t < indices.length; t += 3) {
    const a = indices[t];
    const b = indices[t + 1];
    const c = indices[t + 2];
    const ab = midpoint(a, b);
    const bc = midpoint(b, c);
    const ca = midpoint(c, a);
    out.set([a, ab, ca, ab, b, bc, ca, bc, c, ab, bc, ca], o);
    o += 12;
  }
  return { positions: Float64Array.from(pos), normals: Float64Array.from(nor), indices: out };
}

function bunnyGeometry(levels) {
  const positions = Float64Array.from(bunny.positions.flat());
  const indices = Uint32Array.from(bunny.cells.flat());
  let mesh = { positions, normals: angleWeightedNormals(positions, indices), indices };
  for (let i = 0; i < levels; i++) mesh = subdivide(mesh);
  const g = new THREE.BufferGeometry();
  g.setAttribute('position', new THREE.Float32BufferAttribute(mesh.positions, 3));
  g.setAttribute('normal', new THREE.Float32BufferAttribute(mesh.normals, 3));
  g.setIndex(new THREE.Uint32BufferAttribute(mesh.indices, 1));
  return g;
}

function bunnyScene(scene, levels, shading) {
  const geometry = bunnyGeometry(levels);
  const m = new THREE.Mesh(geometry, phong(0xd8c8b4, { flatShading: shading === 'flat' }));
  m.name = 'bunny';
  scene.add(m);
  geometry.computeBoundingSphere();
  return rig(scene, geometry.boundingSphere.center.clone(), geometry.boundingSphere.radius, { fill: 1.0 });
}

// ---------------------------------------------------------------- spheres, knots, overdraw

function sphereScene(scene, ws, hs, shading) {
  const m = new THREE.Mesh(new THREE.SphereGeometry(1, ws, hs), phong(0x5f9fd8, { flatShading: shading === 'flat' }));
  m.name = 'sphere';
  scene.add(m);
  return rig(scene, new THREE.Vector3(), 1, { fill: 1.15 });
}

/** 2000 TorusKnotGeometry(0.3, 0.1, 64, 8) instances (1024 triangles each) in a 50 x 40 grid. */
function knotsScene(scene) {
  const geometry = new THREE.TorusKnotGeometry(0.3, 0.1, 64, 8);
  const colors = [0xe06050, 0x60c070, 0x5080e0, 0xe0c050];
  const materials = colors.map((c) => phong(c, { shininess: 80 }));
  const rnd = mulberry32(2000);
  const cols = 50;
  const rows = 40;
  const step = 1.2;
  for (let j = 0; j < rows; j++) {
    for (let i = 0; i < cols; i++) {
      const k = j * cols + i;
      const m = new THREE.Mesh(geometry, materials[k % materials.length]);
      m.name = `knot-${k}`;
      m.position.set((i - (cols - 1) / 2) * step, (j - (rows - 1) / 2) * step, 0);
      m.rotation.set(rnd() * 360 * DEG, rnd() * 360 * DEG, rnd() * 360 * DEG);
      scene.add(m);
    }
  }
  const r = Math.hypot((cols * step) / 2, (rows * step) / 2);
  return rig(scene, new THREE.Vector3(), r, { dir: [0.15, -0.25, 1], fov: 40, fill: 0.9 });
}

/**
 * 40 overlapping planes, each covering the whole 16:9 (and so the 1:1) view, drawn back to front:
 * renderOrder rises towards the camera (three.js sorts opaque objects by renderOrder before
 * material and depth, and shadekit follows its order), so every plane is drawn over the last.
 */
function overdrawScene(scene) {
  const fov = 50;
  const eye = new THREE.Vector3(0, 0, 0);
  for (const [name, aspect] of Object.entries(CAMERAS)) {
    const camera = new THREE.PerspectiveCamera(fov, aspect, 0.5, 30);
    camera.name = name;
    camera.position.copy(eye);
    scene.add(camera);
    camera.updateMatrixWorld(true);
    camera.lookAt(0, 0, -1);
    camera.updateProjectionMatrix();
  }
  const n = 40;
  const plane = new THREE.PlaneGeometry(1, 1);
  for (let i = 0; i < n; i++) {
    const depth = 20 - i * 0.4; // farthest first
    const halfH = depth * Math.tan((fov / 2) * DEG);
    const color = new THREE.Color().setHSL(i / n, 0.55, 0.5);
    const m = new THREE.Mesh(plane, phong(color.getHex(), { shininess: 30 }));
    m.name = `plane-${i}`;
    m.position.set(0, 0, -depth);
    m.scale.set(halfH * 2 * (16 / 9) * 1.2, halfH * 2 * 1.2, 1);
    m.renderOrder = i;
    scene.add(m);
  }
  // Lights: the shared rig, centred on the front plane.
  scene.add(new THREE.AmbientLight(0xffffff, 0.5));
  const sun = new THREE.DirectionalLight(0xffffff, 1.8);
  sun.position.set(2, 3, 4);
  sun.target.position.set(0, 0, -4.4);
  scene.add(sun);
  scene.add(sun.target);
  const lamp = new THREE.PointLight(0xffc890, 6, 0, 2);
  lamp.position.set(-0.8, 0.5, -2.6);
  scene.add(lamp);
  return { target: new THREE.Vector3(0, 0, -1) };
}

// ---------------------------------------------------------------- the scene list

const SCENES = {};
function def(name, { mesh, shading = 'phong', build }) {
  SCENES[name] = { mesh, shading, build: (s) => build(s, shading) };
}
def('bunny', { mesh: 'bunny', build: (s, sh) => bunnyScene(s, 0, sh) });
def('bunny-gouraud', { mesh: 'bunny', shading: 'gouraud', build: (s, sh) => bunnyScene(s, 0, sh) });
def('bunny-flat', { mesh: 'bunny', shading: 'flat', build: (s, sh) => bunnyScene(s, 0, sh) });
def('bunny-940k', { mesh: 'bunny-940k', build: (s, sh) => bunnyScene(s, 4, sh) });
def('sphere-250k', { mesh: 'sphere-250k', build: (s, sh) => sphereScene(s, 500, 250, sh) });
def('sphere-1m', { mesh: 'sphere-1m', build: (s, sh) => sphereScene(s, 1000, 500, sh) });
def('sphere-1m-gouraud', { mesh: 'sphere-1m', shading: 'gouraud', build: (s, sh) => sphereScene(s, 1000, 500, sh) });
def('sphere-1m-flat', { mesh: 'sphere-1m', shading: 'flat', build: (s, sh) => sphereScene(s, 1000, 500, sh) });
def('knots-2m', { mesh: 'knots-2m', build: (s) => knotsScene(s) });
def('overdraw', { mesh: 'overdraw', build: (s) => overdrawScene(s) });
export const SCENE_NAMES = Object.keys(SCENES);

// ---------------------------------------------------------------- building


function build(name) {
  const d = SCENES[name];
  const scene = new THREE.Scene();
  scene.name = name;
  scene.background = new THREE.Color(0x1c2430);
  const extra = d.build(scene);
  assignUuids(scene, hashString(name));
  scene.updateMatrixWorld(true);
  return { scene, extra, def: d };
}

/** The shortest decimal (6 to 9 significant digits) that reads back as the same float32. */
function f32(v) {
  for (let p = 6; p < 9; p++) {
    const s = +v.toPrecision(p);
    if (Math.fround(s) === v) return s;
  }
  return +v.toPrecision(9);
}

/** scene.toJSON() with float32 attribute arrays written at their shortest exact length. */
function threeJson(scene) {
  const json = scene.toJSON();
  for (const g of json.geometries || []) {
    const attrs = g.data && g.data.attributes;
    if (!attrs) continue;
    for (const a of Object.values(attrs)) if (a.type === 'Float32Array') a.array = a.array.map(f32);
  }
  return json;
}

const lin = (c) => [c.r, c.g, c.b];
const hex = (c) => '#' + c.getHexString();

function meshesOf(scene) {
  const out = [];
  scene.traverse((o) => {
    if (o.isMesh) out.push(o);
  });
  return out;
}

/**
 * Meshes in three.js's opaque draw order: (renderOrder, material id, clip-space z of the
 * bounding-sphere centre, object id). Material ids follow first use in a depth-first walk, the
 * order ObjectLoader creates them in from toJSON's output; z is the same for both cameras.
 */
function drawOrder(scene, camera) {
  const meshes = meshesOf(scene);
  const matIndex = new Map();
  for (const m of meshes) if (!matIndex.has(m.material)) matIndex.set(m.material, matIndex.size);
  const proj = new THREE.Matrix4().multiplyMatrices(camera.projectionMatrix, camera.matrixWorldInverse);
  const items = meshes.map((m, i) => {
    if (!m.geometry.boundingSphere) m.geometry.computeBoundingSphere();
    const v = new THREE.Vector4(...m.geometry.boundingSphere.center.toArray(), 1).applyMatrix4(m.matrixWorld).applyMatrix4(proj);
    return { mesh: m, key: [m.renderOrder, matIndex.get(m.material), v.z, i] };
  });
  items.sort((a, b) => {
    for (let k = 0; k < 4; k++) if (a.key[k] !== b.key[k]) return a.key[k] - b.key[k];
    return 0;
  });
  return { order: items.map((x) => x.mesh), materials: [...matIndex.keys()] };
}

function lights(scene) {
  const ambient = [0, 0, 0];
  const directional = [];
  const point = [];
  scene.traverse((o) => {
    if (o.isAmbientLight) for (let k = 0; k < 3; k++) ambient[k] += lin(o.color)[k] * o.intensity;
    if (o.isDirectionalLight) {
      const p = new THREE.Vector3().setFromMatrixPosition(o.matrixWorld);
      const t = new THREE.Vector3().setFromMatrixPosition(o.target.matrixWorld);
      directional.push({ direction: p.sub(t).normalize().toArray(), color: lin(o.color).map((x) => x * o.intensity) });
    }
    if (o.isPointLight) {
      point.push({
        position: new THREE.Vector3().setFromMatrixPosition(o.matrixWorld).toArray(),
        color: lin(o.color).map((x) => x * o.intensity),
        distance: o.distance,
        decay: o.decay,
      });
    }
  });
  return { ambient, directional, point };
}

/** The llvmpipe peer's header and world-space arrays (positions, normals, indices). */
function meshDump(name, { scene, def: d }) {
  const cam0 = scene.getObjectByName('camera-1x1');
  const { order, materials } = drawOrder(scene, cam0);
  let nv = 0;
  let ni = 0;
  for (const m of order) {
    nv += m.geometry.attributes.position.count;
    ni += m.geometry.index ? m.geometry.index.count : m.geometry.attributes.position.count;
  }
  const positions = new Float32Array(nv * 3);
  const normals = new Float32Array(nv * 3);
  const indices = new Uint32Array(ni);
  const draws = [];
  const p = new THREE.Vector3();
  const n = new THREE.Vector3();
  const nm = new THREE.Matrix3();
  let vbase = 0;
  let ibase = 0;
  for (const m of order) {
    const g = m.geometry;
    const P = g.attributes.position;
    const N = g.attributes.normal;
    nm.getNormalMatrix(m.matrixWorld);
    for (let v = 0; v < P.count; v++) {
      p.fromBufferAttribute(P, v).applyMatrix4(m.matrixWorld);
      positions.set([p.x, p.y, p.z], (vbase + v) * 3);
      if (N) {
        n.fromBufferAttribute(N, v).applyMatrix3(nm).normalize();
        normals.set([n.x, n.y, n.z], (vbase + v) * 3);
      }
    }
    const count = g.index ? g.index.count : P.count;
    for (let k = 0; k < count; k++) indices[ibase + k] = vbase + (g.index ? g.index.getX(k) : k);
    const mat = materials.indexOf(m.material);
    const last = draws[draws.length - 1];
    if (last && last.material === mat) last.count += count;
    else draws.push({ first: ibase, count, material: mat });
    vbase += P.count;
    ibase += count;
  }
  const cameras = {};
  for (const cname of Object.keys(CAMERAS)) {
    const c = scene.getObjectByName(cname);
    cameras[cname] = {
      aspect: c.aspect,
      fov: c.fov,
      near: c.near,
      far: c.far,
      position: c.position.toArray(),
      view: c.matrixWorldInverse.toArray(),
      projection: c.projectionMatrix.toArray(),
    };
  }
  const header = {
    format: 'shadekit-bench-mesh/1',
    scene: name,
    shading: d.shading,
    bin: `${d.mesh}.mesh.bin`,
    vertices: nv,
    indices: ni,
    triangles: ni / 3,
    arrays: {
      positions: { offset: 0, dtype: '<f4', shape: [nv, 3] },
      normals: { offset: nv * 12, dtype: '<f4', shape: [nv, 3] },
      indices: { offset: nv * 24, dtype: '<u4', shape: [ni] },
    },
    background: [16, 8, 0].map((s) => (scene.background.getHex() >> s) & 255),
    cameras,
    lights: lights(scene),
    materials: materials.map((mt) => ({
      name: mt.name,
      diffuse: lin(mt.color),
      specular: lin(mt.specular),
      emissive: lin(mt.emissive).map((x) => x * mt.emissiveIntensity),
      shininess: Math.max(mt.shininess, 1e-4),
      side: ['front', 'back', 'double'][mt.side],
    })),
    draws,
  };
  return { header, arrays: [positions, normals, indices] };
}

/** shadekit's native scene (DESIGN.md §4) for the same objects: used for the gouraud variants. */
function nativeScene({ scene, extra, def: d }) {
  const cam = scene.getObjectByName('camera-1x1');
  const out = {
    model: 'threejs',
    background: hex(scene.background),
    camera: {
      type: 'PerspectiveCamera',
      fov: cam.fov,
      near: cam.near,
      far: cam.far,
      position: cam.position.toArray(),
      lookAt: extra.target.toArray(),
    },
    lights: [],
    materials: {},
    objects: [],
  };
  scene.traverse((o) => {
    if (o.isAmbientLight) out.lights.push({ type: 'AmbientLight', color: hex(o.color), intensity: o.intensity });
    if (o.isDirectionalLight) {
      out.lights.push({
        type: 'DirectionalLight',
        color: hex(o.color),
        intensity: o.intensity,
        position: o.position.toArray(),
        target: o.target.position.toArray(),
      });
    }
    if (o.isPointLight) {
      out.lights.push({ type: 'PointLight', color: hex(o.color), intensity: o.intensity, position: o.position.toArray(), distance: o.distance, decay: o.decay });
    }
  });
  const names = new Map();
  for (const m of meshesOf(scene)) {
    const mt = m.material;
    if (!names.has(mt)) {
      const key = `m${names.size}`;
      names.set(mt, key);
      out.materials[key] = {
        type: 'MeshPhongMaterial',
        color: hex(mt.color),
        specular: hex(mt.specular),
        shininess: mt.shininess,
        emissive: hex(mt.emissive),
        shading: d.shading,
      };
    }
    const g = m.geometry;
    let geometry;
    if (g.type === 'SphereGeometry' || g.type === 'TorusKnotGeometry' || g.type === 'PlaneGeometry') {
      geometry = { type: g.type, ...g.parameters };
      for (const k of ['phiStart', 'phiLength', 'thetaStart', 'thetaLength']) if (k in geometry) geometry[k] /= DEG;
    } else {
      geometry = {
        type: 'BufferGeometry',
        positions: Array.from(g.attributes.position.array, f32),
        normals: Array.from(g.attributes.normal.array, f32),
        indices: Array.from(g.index.array),
      };
    }
    const pos = new THREE.Vector3();
    const q = new THREE.Quaternion();
    const sc = new THREE.Vector3();
    m.matrixWorld.decompose(pos, q, sc);
    const e = new THREE.Euler().setFromQuaternion(q, 'XYZ');
    out.objects.push({
      name: m.name,
      geometry,
      material: names.get(mt),
      position: pos.toArray(),
      rotation: [e.x / DEG, e.y / DEG, e.z / DEG],
      scale: sc.toArray(),
    });
  }
  return out;
}

/** Vertex-data size as the issue defines it: vertices x (12 + 12) bytes + indices x 4, per drawn mesh. */
function sizes(scene) {
  let vertices = 0;
  let indices = 0;
  let uniqueBytes = 0;
  const seen = new Set();
  for (const m of meshesOf(scene)) {
    const g = m.geometry;
    const v = g.attributes.position.count;
    const i = g.index ? g.index.count : v;
    vertices += v;
    indices += i;
    if (!seen.has(g)) {
      seen.add(g);
      uniqueBytes += v * 24 + i * 4;
    }
  }
  return { vertices, indices, triangles: indices / 3, vertex_bytes: vertices * 24 + indices * 4, unique_vertex_bytes: uniqueBytes, meshes: meshesOf(scene).length };
}

export function generatorHash() {
  const h = crypto.createHash('sha256');
  h.update(fs.readFileSync(fileURLToPath(import.meta.url)));
  h.update(THREE.REVISION);
  h.update(JSON.parse(fs.readFileSync(path.join(BENCH, 'node_modules', 'bunny', 'package.json'), 'utf8')).version);
  return h.digest('hex').slice(0, 16);
}

function writeBin(file, arrays) {
  const fd = fs.openSync(file, 'w');
  try {
    for (const a of arrays) {
      if (new Uint8Array(new Uint16Array([1]).buffer)[0] !== 1) throw new Error('big-endian host: the dump must be little-endian');
      fs.writeSync(fd, new Uint8Array(a.buffer, a.byteOffset, a.byteLength));
    }
  } finally {
    fs.closeSync(fd);
  }
}

function main() {
  const args = process.argv.slice(2);
  let out = path.join(BENCH, 'scenes');
  for (let i = 0; i < args.length; i++) {
    if (args[i] === '--out') out = path.resolve(args[++i]);
    else if (args[i] === '--list') {
      console.log(SCENE_NAMES.join('\n'));
      return;
    } else if (args[i] === '--hash') {
      console.log(generatorHash());
      return;
    } else {
      console.log('usage: node lib/generate-scenes.mjs [--out DIR] [--list] [--hash]');
      process.exit(args[i] === '-h' || args[i] === '--help' ? 0 : 2);
    }
  }
  if (THREE.REVISION !== '187') throw new Error(`three.js r${THREE.REVISION}: the bench pins r187 (run npm ci in bench/)`);
  fs.mkdirSync(out, { recursive: true });
  const manifest = { generator: generatorHash(), three: THREE.REVISION, cameras: CAMERAS, scenes: {} };
  const binsDone = new Set();
  for (const name of SCENE_NAMES) {
    const t0 = performance.now();
    const built = build(name);
    const { def: d, scene } = built;
    const files = { threejs: null, shadekit: null, llvmpipe: `${name}.mesh.json`, bin: `${d.mesh}.mesh.bin` };
    if (d.shading === 'gouraud') {
      files.shadekit = `${name}.native.json`;
      fs.writeFileSync(path.join(out, files.shadekit), JSON.stringify(nativeScene(built)) + '\n');
    } else {
      files.threejs = `${name}.json`;
      files.shadekit = files.threejs;
      fs.writeFileSync(path.join(out, files.threejs), JSON.stringify(threeJson(scene)) + '\n');
    }
    const dump = meshDump(name, built);
    fs.writeFileSync(path.join(out, files.llvmpipe), JSON.stringify(dump.header, null, 1) + '\n');
    if (!binsDone.has(d.mesh)) {
      writeBin(path.join(out, files.bin), dump.arrays);
      binsDone.add(d.mesh);
    }
    manifest.scenes[name] = { shading: d.shading, ...sizes(scene), files };
    console.log(`${name}: ${manifest.scenes[name].triangles} triangles, ${((performance.now() - t0) / 1000).toFixed(1)} s`);
  }
  fs.writeFileSync(path.join(out, 'manifest.json'), JSON.stringify(manifest, null, 1) + '\n');
  console.log(`wrote ${SCENE_NAMES.length} scenes to ${path.relative(process.cwd(), out) || '.'}`);
}

if (process.argv[1] && path.resolve(process.argv[1]) === fileURLToPath(import.meta.url)) main();
