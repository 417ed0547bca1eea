#!/usr/bin/env node
// Builds the parity suite with three.js itself (the pinned 0.187.0 in node_modules) and writes
// each scene as `scene.toJSON()` to parity/scenes/NAME.json. Run it after adding or changing a
// scene here: `node generate-scenes.mjs` (or `npm run generate`) in parity/.
//
// Every scene: a Scene with a Color background, one camera as a child of the scene (aspect
// 640/480, projection updated), and `scene.updateMatrixWorld(true)` before toJSON, since toJSON
// writes each object's `matrix` as it stands and would otherwise export stale matrices.
// Output is deterministic: uuids come from a PRNG seeded by the scene's name, and random
// placements from a seeded PRNG, so regenerating gives the same bytes.
//
// Usage: node generate-scenes.mjs [--out DIR] [NAME...]   (no names: all scenes)

import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import * as THREE from 'three';
import { assignUuids, hashString, mulberry32 } from './lib/determinism.mjs';

const HERE = path.dirname(fileURLToPath(import.meta.url));
const W = 640;
const H = 480;
const DEG = Math.PI / 180;

// ---------------------------------------------------------------- helpers



function newScene(background) {
  const scene = new THREE.Scene();
  scene.background = new THREE.Color(background);
  return scene;
}

function perspective(parent, position, target = [0, 0, 0], { fov = 50, near = 0.1, far = 100, zoom = 1, name = 'camera' } = {}) {
  const camera = new THREE.PerspectiveCamera(fov, W / H, near, far);
  camera.name = name;
  camera.zoom = zoom;
  camera.position.set(...position);
  parent.add(camera);
  camera.updateMatrixWorld(true);
  camera.lookAt(...target);
  camera.updateProjectionMatrix();
  return camera;
}

function orthographic(parent, position, target, { halfHeight = 3, near = 0.1, far = 100, zoom = 1 } = {}) {
  const hw = (halfHeight * W) / H;
  const camera = new THREE.OrthographicCamera(-hw, hw, halfHeight, -halfHeight, near, far);
  camera.name = 'camera';
  camera.zoom = zoom;
  camera.position.set(...position);
  parent.add(camera);
  camera.lookAt(...target);
  camera.updateProjectionMatrix();
  return camera;
}

function mesh(parent, geometry, material, { position = [0, 0, 0], rotation = [0, 0, 0], scale = [1, 1, 1], name = '' } = {}) {
  const m = new THREE.Mesh(geometry, material);
  m.name = name;
  m.position.set(...position);
  m.rotation.set(rotation[0] * DEG, rotation[1] * DEG, rotation[2] * DEG);
  if (typeof scale === 'number') m.scale.setScalar(scale);
  else m.scale.set(...scale);
  parent.add(m);
  return m;
}

function group(parent, { position = [0, 0, 0], rotation = [0, 0, 0], scale = [1, 1, 1], name = '' } = {}) {
  const g = new THREE.Group();
  g.name = name;
  g.position.set(...position);
  g.rotation.set(rotation[0] * DEG, rotation[1] * DEG, rotation[2] * DEG);
  if (typeof scale === 'number') g.scale.setScalar(scale);
  else g.scale.set(...scale);
  parent.add(g);
  return g;
}

function directional(scene, color, intensity, position, target = null) {
  const l = new THREE.DirectionalLight(color, intensity);
  l.position.set(...position);
  scene.add(l);
  if (target) {
    l.target.position.set(...target);
    scene.add(l.target);
  }
  return l;
}

function point(scene, color, intensity, position, distance = 0, decay = 2) {
  const l = new THREE.PointLight(color, intensity, distance, decay);
  l.position.set(...position);
  scene.add(l);
  return l;
}

function spot(scene, color, intensity, position, target, { distance = 0, angle = 30, penumbra = 0, decay = 2 } = {}) {
  const l = new THREE.SpotLight(color, intensity, distance, angle * DEG, penumbra, decay);
  l.position.set(...position);
  scene.add(l);
  l.target.position.set(...target);
  scene.add(l.target);
  return l;
}

const lambert = (color, extra = {}) => new THREE.MeshLambertMaterial({ color, ...extra });
const phong = (color, extra = {}) => new THREE.MeshPhongMaterial({ color, ...extra });
const basic = (color, extra = {}) => new THREE.MeshBasicMaterial({ color, ...extra });

const sphere = (r = 1, ws = 32, hs = 16) => new THREE.SphereGeometry(r, ws, hs);
const box = (w = 1, h = 1, d = 1, ws = 1, hs = 1, ds = 1) => new THREE.BoxGeometry(w, h, d, ws, hs, ds);
const plane = (w = 1, h = 1, ws = 1, hs = 1) => new THREE.PlaneGeometry(w, h, ws, hs);
const knot = (...a) => new THREE.TorusKnotGeometry(...a);
const cylinder = (...a) => new THREE.CylinderGeometry(...a);
const ico = (r = 1, detail = 0) => new THREE.IcosahedronGeometry(r, detail);

function ground(scene, material, size = 20, y = -1, segments = 1) {
  return mesh(scene, plane(size, size, segments, segments), material, { position: [0, y, 0], rotation: [-90, 0, 0], name: 'ground' });
}

/** BufferGeometry from flat arrays; `normals`, `colors`, `index` optional. */
function buffer({ positions, normals, colors, index, groups }) {
  const g = new THREE.BufferGeometry();
  g.setAttribute('position', new THREE.Float32BufferAttribute(positions, 3));
  if (normals) g.setAttribute('normal', new THREE.Float32BufferAttribute(normals, 3));
  if (colors) g.setAttribute('color', new THREE.Float32BufferAttribute(colors, 3));
  if (index) g.setIndex(index);
  if (groups) for (const [start, count, mi] of groups) g.addGroup(start, count, mi);
  return g;
}

/** A zig-zag strip of non-indexed triangles in 3D (no normals): a folded "fan" surface. */
function foldedStrip(n = 8, width = 3, height = 1.6) {
  const p = [];
  for (let i = 0; i < n; i++) {
    const x0 = -width / 2 + (i * width) / n;
    const x1 = -width / 2 + ((i + 1) * width) / n;
    const z0 = i % 2 === 0 ? 0 : 0.5;
    const z1 = i % 2 === 0 ? 0.5 : 0;
    p.push(x0, -height / 2, z0, x1, -height / 2, z1, x0, height / 2, z0);
    p.push(x1, -height / 2, z1, x1, height / 2, z1 * 0.5, x0, height / 2, z0);
  }
  return p;
}

// ---------------------------------------------------------------- the suite
// Each entry: name -> function(scene) that fills the scene (background set by `bg`).

const SCENES = {};
function def(name, bg, build) {
  SCENES[name] = { bg, build };
}

// --- unlit and ambient

def('basic-colors', 0x202020, (s) => {
  perspective(s, [0, 1.5, 7]);
  mesh(s, sphere(1), basic(0x808080), { position: [-2.2, 0, 0], name: 'grey-128' });
  mesh(s, box(1.4, 1.4, 1.4), basic(0xff0000), { position: [0, 0, 0], rotation: [20, 35, 0] });
  mesh(s, knot(0.6, 0.2, 96, 12), basic(0x00ff88), { position: [2.2, 0, 0] });
  mesh(s, plane(12, 6), basic(0x123456), { position: [0, 0, -3] });
  mesh(s, ico(0.5, 1), basic(0xfedcba), { position: [0, 1.8, -0.5] });
});

def('ambient-lambert', 0x000000, (s) => {
  perspective(s, [0, 2, 7]);
  s.add(new THREE.AmbientLight(0xffffff, 2));
  mesh(s, sphere(1), lambert(0xff8040), { position: [-2.2, 0, 0] });
  mesh(s, box(1.4, 1.4, 1.4), lambert(0x4080ff), { rotation: [20, 35, 0] });
  mesh(s, knot(0.6, 0.2, 96, 12), lambert(0xffffff), { position: [2.2, 0, 0] });
  ground(s, lambert(0x808080), 12, -1.2);
});

def('ambient-phong', 0x101018, (s) => {
  perspective(s, [0, 2, 7]);
  s.add(new THREE.AmbientLight(0xffeecc, 1.5));
  s.add(new THREE.AmbientLight(0x3344ff, 0.5));
  mesh(s, sphere(1), phong(0xff8040, { specular: 0xffffff, shininess: 80 }), { position: [-2.2, 0, 0] });
  mesh(s, box(1.4, 1.4, 1.4), phong(0x4080ff), { rotation: [20, 35, 0] });
  mesh(s, knot(0.6, 0.2, 96, 12), phong(0xcccccc, { shininess: 5 }), { position: [2.2, 0, 0] });
});

// --- hemisphere

def('hemisphere-lambert', 0x1a1a2e, (s) => {
  perspective(s, [0, 1.5, 7]);
  const h = new THREE.HemisphereLight(0x87ceeb, 0x553311, 2.5);
  h.position.set(0.3, 1, 0.2);
  s.add(h);
  mesh(s, sphere(1, 48, 24), lambert(0xffffff), { position: [-2.2, 0, 0] });
  mesh(s, knot(0.6, 0.22, 128, 16), lambert(0xffcc88), { position: [0, 0, 0] });
  mesh(s, box(1.3, 1.3, 1.3), lambert(0x88ff88), { position: [2.2, 0, 0], rotation: [30, 45, 10] });
});

def('hemisphere-phong', 0x000000, (s) => {
  perspective(s, [0, 3, 6]);
  s.add(new THREE.HemisphereLight(0xaaccff, 0x332211, 3));
  mesh(s, sphere(1, 48, 24), phong(0xffffff, { specular: 0xffffff, shininess: 100 }), { position: [-1.6, 0, 0] });
  mesh(s, ico(1, 3), phong(0xff6666), { position: [1.6, 0, 0] });
  ground(s, phong(0x999999), 10, -1);
});

// --- directional

def('directional-lambert', 0x000000, (s) => {
  perspective(s, [0, 2.5, 7]);
  directional(s, 0xffffff, 2.5, [3, 4, 5]);
  mesh(s, sphere(1, 48, 24), lambert(0xffffff), { position: [-2.2, 0, 0] });
  mesh(s, box(1.3, 1.3, 1.3), lambert(0xff4444), { rotation: [25, 40, 0] });
  mesh(s, knot(0.6, 0.22, 128, 16), lambert(0x44aaff), { position: [2.2, 0, 0] });
  ground(s, lambert(0x808080), 14, -1.2);
});

def('directional-phong', 0x080808, (s) => {
  perspective(s, [0, 2, 7]);
  directional(s, 0xffffff, 2, [-2, 3, 4]);
  directional(s, 0xff8844, 1, [4, 1, -1]);
  mesh(s, sphere(1, 64, 32), phong(0xff2020, { specular: 0xffffff, shininess: 60 }), { position: [-2.2, 0, 0] });
  mesh(s, sphere(1, 64, 32), phong(0x2040ff, { specular: 0x444444, shininess: 10 }), { position: [0, 0, 0] });
  mesh(s, knot(0.6, 0.22, 128, 16), phong(0x20ff40, { specular: 0x222222, shininess: 200 }), { position: [2.2, 0, 0] });
});

def('directional-target', 0x000000, (s) => {
  perspective(s, [0, 3, 8]);
  // Target in the scene at a point off the origin; a second light's target left out of the scene
  // (the loader makes it a new object at the origin).
  directional(s, 0xffeedd, 2, [1, 3, 2], [3, -1, -2]);
  directional(s, 0x4466ff, 1, [-3, 1, 0]);
  for (let i = 0; i < 4; i++) mesh(s, sphere(0.7, 32, 16), lambert(0xffffff), { position: [-3 + 2 * i, 0, 0] });
  ground(s, lambert(0xaaaaaa), 16, -0.7);
});

// --- point lights: decay 0, 1, 2; distance 0 and > 0

def('point-decay2', 0x000000, (s) => {
  perspective(s, [0, 3, 7]);
  point(s, 0xffffff, 15, [0, 2, 1.5]);
  mesh(s, sphere(0.8, 48, 24), lambert(0xffffff), { position: [-1.8, 0, 0] });
  mesh(s, sphere(0.8, 48, 24), phong(0xffffff, { specular: 0xffffff, shininess: 50 }), { position: [1.8, 0, 0] });
  ground(s, lambert(0xcccccc), 14, -0.8, 8);
});

def('point-decay2-distance', 0x000000, (s) => {
  perspective(s, [0, 5, 7]);
  point(s, 0xffddaa, 25, [0, 1.5, 0], 5, 2);
  mesh(s, knot(0.5, 0.18, 128, 16), phong(0xffffff, { shininess: 40 }), { position: [0, 0.5, 0] });
  mesh(s, box(0.8, 0.8, 0.8), phong(0x88aaff), { position: [2.5, -0.4, 1] });
  ground(s, phong(0xffffff), 16, -0.8, 4);
});

def('point-decay1', 0x000000, (s) => {
  perspective(s, [0, 3, 7]);
  point(s, 0xffffff, 3, [-1, 2, 2], 0, 1);
  point(s, 0x88ff88, 2, [2, 0.5, 1], 6, 1);
  mesh(s, sphere(0.8, 48, 24), lambert(0xffffff), { position: [-1.5, 0, 0] });
  mesh(s, sphere(0.8, 48, 24), phong(0xffaaaa, { shininess: 30 }), { position: [1.5, 0, 0] });
  ground(s, phong(0xaaaaaa, { shininess: 10 }), 14, -0.8, 6);
});

def('point-decay0', 0x000000, (s) => {
  perspective(s, [0, 4, 7]);
  // decay 0 with a range window: constant light inside, the window's (1-(d/r)^4)^2 at the rim.
  point(s, 0xffffff, 1.5, [-1.5, 1, 0], 4, 0);
  // decay 0, distance 0: no falloff at all.
  point(s, 0x6688ff, 0.6, [2, 2, 1], 0, 0);
  mesh(s, sphere(0.8, 48, 24), phong(0xffffff), { position: [-1.5, 0, 0] });
  mesh(s, box(1, 1, 1), lambert(0xffffff), { position: [1.5, -0.3, 0], rotation: [0, 30, 0] });
  ground(s, lambert(0xcccccc), 16, -0.8, 4);
});

def('point-close', 0x000000, (s) => {
  perspective(s, [0, 2.5, 3.5]);
  // d < 0.1 from the light: attenuation floored at 1/0.01 (gain 100).
  point(s, 0xffffff, 0.02, [0, -0.95, 0], 0, 2);
  point(s, 0xff8800, 0.05, [1.2, -0.9, 0.3], 0, 2);
  ground(s, lambert(0xffffff), 8, -1, 16);
  mesh(s, sphere(0.3, 32, 16), phong(0xffffff), { position: [-1, -0.7, 0] });
});

// --- spot lights

def('spot-penumbra0', 0x000000, (s) => {
  perspective(s, [0, 5, 6]);
  spot(s, 0xffffff, 40, [0, 5, 1], [0, -1, 0], { angle: 22, penumbra: 0 });
  mesh(s, sphere(0.7, 48, 24), lambert(0xffffff), { position: [0, -0.3, 0] });
  ground(s, lambert(0xcccccc), 14, -1, 4);
});

def('spot-penumbra05', 0x000000, (s) => {
  perspective(s, [0, 5, 6]);
  spot(s, 0xffffff, 40, [1, 5, 1], [0, -1, 0], { angle: 30, penumbra: 0.5 });
  spot(s, 0xff4422, 25, [-3, 3, 2], [-1, -1, 0], { angle: 20, penumbra: 0.5, distance: 0 });
  mesh(s, sphere(0.7, 48, 24), phong(0xffffff, { shininess: 60 }), { position: [0, -0.3, 0] });
  mesh(s, box(0.8, 0.8, 0.8), phong(0x88ccff), { position: [-1.5, -0.6, 0.5], rotation: [0, 20, 0] });
  ground(s, phong(0xcccccc), 14, -1, 8);
});

def('spot-decay1-distance', 0x050505, (s) => {
  perspective(s, [0, 6, 7]);
  spot(s, 0xffffff, 6, [-2, 4, 0], [1, -1, -1], { angle: 36, penumbra: 0.3, distance: 8, decay: 1 });
  spot(s, 0x44ff88, 4, [3, 3, 2], [2, -1, 0], { angle: 25, penumbra: 1, distance: 6, decay: 1 });
  mesh(s, knot(0.5, 0.18, 128, 16), lambert(0xffffff), { position: [0.5, 0, -0.5] });
  ground(s, lambert(0xdddddd), 16, -1, 4);
});

def('spot-decay0', 0x000000, (s) => {
  perspective(s, [0, 6, 7]);
  spot(s, 0xffffff, 1.2, [-1.5, 4, 1], [-1.5, -1, 0], { angle: 25, penumbra: 0.2, distance: 0, decay: 0 });
  spot(s, 0xffaa66, 1.5, [2, 4, 0], [2, -1, 0], { angle: 30, penumbra: 0.4, distance: 6, decay: 0 });
  mesh(s, sphere(0.6, 48, 24), phong(0xffffff), { position: [-1.5, -0.4, 0] });
  mesh(s, sphere(0.6, 48, 24), lambert(0xffffff), { position: [2, -0.4, 0] });
  ground(s, phong(0xbbbbbb, { shininess: 20 }), 16, -1, 4);
});

def('all-lights', 0x0a0a14, (s) => {
  perspective(s, [0, 3, 8]);
  s.add(new THREE.AmbientLight(0x404040, 0.8));
  const h = new THREE.HemisphereLight(0x5588ff, 0x442200, 0.6);
  s.add(h);
  directional(s, 0xffffff, 1.2, [2, 4, 3]);
  point(s, 0xff8844, 6, [-2.5, 1.5, 1.5]);
  spot(s, 0x88ff88, 20, [2.5, 4, 2], [2, -1, 0], { angle: 25, penumbra: 0.4 });
  mesh(s, sphere(0.9, 48, 24), lambert(0xffffff), { position: [-2.2, 0, 0] });
  mesh(s, sphere(0.9, 48, 24), phong(0xffffff, { shininess: 40, specular: 0x888888 }), { position: [0, 0, 0] });
  mesh(s, knot(0.55, 0.2, 128, 16), phong(0xffcc99, { shininess: 80 }), { position: [2.2, 0, 0] });
  ground(s, lambert(0x999999), 16, -1, 4);
});

// --- shading frequency and normals

def('flat-phong', 0x000000, (s) => {
  perspective(s, [0, 2, 7]);
  directional(s, 0xffffff, 1.8, [2, 3, 4]);
  point(s, 0xff9966, 8, [-3, 1, 2]);
  mesh(s, sphere(1, 16, 8), phong(0xdddddd, { flatShading: true, shininess: 40 }), { position: [-2.2, 0.6, 0] });
  mesh(s, sphere(1, 16, 8), phong(0xdddddd, { flatShading: false, shininess: 40 }), { position: [-2.2, -1.6, 0], scale: 0.8 });
  mesh(s, ico(1, 1), phong(0x88bbff, { flatShading: true }), { position: [0, 0.6, 0] });
  mesh(s, ico(1, 1), phong(0x88bbff), { position: [0, -1.6, 0], scale: 0.8 });
  mesh(s, knot(0.6, 0.22, 64, 8), phong(0xffcc66, { flatShading: true, shininess: 100 }), { position: [2.2, 0.6, 0] });
  mesh(s, knot(0.6, 0.22, 64, 8), phong(0xffcc66, { shininess: 100 }), { position: [2.2, -1.6, 0], scale: 0.8 });
});

def('flat-lambert', 0x202020, (s) => {
  perspective(s, [0, 2, 7]);
  directional(s, 0xffffff, 2.5, [-2, 3, 4]);
  s.add(new THREE.AmbientLight(0xffffff, 0.4));
  mesh(s, sphere(1, 12, 6), lambert(0xffffff, { flatShading: true }), { position: [-2.2, 0, 0] });
  mesh(s, cylinder(0.8, 0.8, 2, 10), lambert(0xff8888, { flatShading: true }), { position: [0, 0, 0], rotation: [30, 0, 20] });
  mesh(s, box(1.3, 1.3, 1.3, 2, 2, 2), lambert(0x88ff88, { flatShading: true }), { position: [2.2, 0, 0], rotation: [30, 45, 0] });
});

def('icosahedron', 0x000000, (s) => {
  perspective(s, [0, 1, 6]);
  directional(s, 0xffffff, 2, [1, 2, 3]);
  s.add(new THREE.AmbientLight(0x222244, 1));
  mesh(s, ico(1, 0), phong(0xffaa44), { position: [-2.2, 0, 0], rotation: [10, 20, 0] });
  mesh(s, ico(1, 1), lambert(0x44aaff), { position: [0, 0, 0] });
  mesh(s, ico(1, 3), phong(0xffffff, { shininess: 80 }), { position: [2.2, 0, 0] });
});

def('no-normals', 0x101010, (s) => {
  perspective(s, [0, 1.5, 6]);
  directional(s, 0xffffff, 2, [1, 2, 3]);
  point(s, 0xff8844, 5, [-2, 0, 2]);
  const strip = foldedStrip(8, 3, 1.6);
  // Non-indexed, no normal attribute: three.js turns flat shading on by itself.
  mesh(s, buffer({ positions: strip }), lambert(0xffffff), { position: [-1.8, 0.9, 0], rotation: [0, 20, 0] });
  mesh(s, buffer({ positions: strip }), phong(0x88ccff, { shininess: 60 }), { position: [1.8, 0.9, 0], rotation: [0, -20, 0] });
  // Indexed, no normals: a pyramid.
  const pyr = [0, 1, 0, -0.8, -0.6, 0.8, 0.8, -0.6, 0.8, 0.8, -0.6, -0.8, -0.8, -0.6, -0.8];
  mesh(s, buffer({ positions: pyr, index: [0, 1, 2, 0, 2, 3, 0, 3, 4, 0, 4, 1, 1, 4, 3, 1, 3, 2] }), phong(0xffcc88), {
    position: [0, -1.1, 0],
    rotation: [0, 30, 0],
  });
});

// --- sides

def('sides-outside', 0x000000, (s) => {
  perspective(s, [0, 3, 7]);
  directional(s, 0xffffff, 1.5, [1, 3, 2]);
  point(s, 0xffcc88, 6, [0, 0.5, 1.5]);
  const tube = cylinder(0.8, 0.8, 1.6, 32, 1, true);
  mesh(s, tube, phong(0xff6666, { side: THREE.FrontSide }), { position: [-2.2, 0.8, 0], rotation: [40, 0, 0] });
  mesh(s, tube, phong(0x66ff66, { side: THREE.BackSide }), { position: [0, 0.8, 0], rotation: [40, 0, 0] });
  mesh(s, tube, phong(0x6666ff, { side: THREE.DoubleSide }), { position: [2.2, 0.8, 0], rotation: [40, 0, 0] });
  // Planes seen from behind: front side culled, back and double visible.
  const sheet = plane(1.5, 1.5);
  mesh(s, sheet, lambert(0xffffff, { side: THREE.FrontSide }), { position: [-2.2, -1.2, 0], rotation: [0, 160, 0] });
  mesh(s, sheet, lambert(0xffffff, { side: THREE.BackSide }), { position: [0, -1.2, 0], rotation: [0, 160, 0] });
  mesh(s, sheet, lambert(0xffffff, { side: THREE.DoubleSide }), { position: [2.2, -1.2, 0], rotation: [0, 160, 0] });
});

def('sides-double-flat', 0x000000, (s) => {
  perspective(s, [0, 2.5, 6]);
  directional(s, 0xffffff, 2, [-1, 2, 3]);
  const tube = cylinder(0.7, 1, 1.6, 12, 1, true);
  mesh(s, tube, phong(0xffaa66, { side: THREE.DoubleSide, flatShading: true }), { position: [-1.6, 0, 0], rotation: [50, 0, 10] });
  mesh(s, tube, lambert(0x66aaff, { side: THREE.BackSide, flatShading: true }), { position: [1.6, 0, 0], rotation: [50, 0, -10] });
  mesh(s, sphere(0.6, 16, 8), phong(0xffffff, { side: THREE.BackSide }), { position: [0, 1.3, 0] });
});

def('sides-inside-sphere', 0x000000, (s) => {
  // The camera inside a BackSide sphere, lit by a point light inside it.
  perspective(s, [0, 0, 3], [0, 0, 0], { fov: 70 });
  point(s, 0xffffff, 12, [1, 1.5, 1], 0, 2);
  s.add(new THREE.AmbientLight(0x202030, 1));
  mesh(s, sphere(6, 48, 24), phong(0xccbbaa, { side: THREE.BackSide, shininess: 20 }), { name: 'room' });
  mesh(s, sphere(6.5, 24, 12), lambert(0xff0000, { side: THREE.FrontSide }), { name: 'culled-shell' });
  mesh(s, knot(0.6, 0.2, 128, 16), phong(0x66ccff), { position: [0, 0, 0] });
  mesh(s, box(1, 1, 1), lambert(0xffcc66, { side: THREE.DoubleSide }), { position: [-2, -1, -1], rotation: [20, 30, 0] });
});

def('camera-inside-box', 0x000000, (s) => {
  perspective(s, [0.5, 0.3, 1.5], [0, 0, -1], { fov: 75 });
  point(s, 0xffffff, 6, [0, 1.5, 0], 0, 2);
  mesh(s, box(8, 4, 8, 4, 2, 4), lambert(0xeeeeee, { side: THREE.DoubleSide }), { name: 'room-double' });
  mesh(s, box(8.5, 4.5, 8.5), phong(0xff0000, { side: THREE.FrontSide }), { name: 'culled-outer' });
  mesh(s, box(1, 1, 1), phong(0x3388ff), { position: [-1, -1.5, -2], rotation: [0, 35, 0] });
  mesh(s, sphere(0.5, 32, 16), phong(0xffaa33, { shininess: 90 }), { position: [1.2, -1.5, -1.5] });
});

def('light-inside-object', 0x000000, (s) => {
  perspective(s, [0, 3, 7]);
  s.add(new THREE.AmbientLight(0xffffff, 0.3));
  // Inside a closed front-side sphere: its outside faces away from the light (N·L < 0).
  point(s, 0xffffff, 10, [-2, 0, 0]);
  mesh(s, sphere(0.8, 48, 24), phong(0xffffff), { position: [-2, 0, 0], name: 'shell' });
  // Inside an open double-sided tube: lights its inner wall, seen through the opening.
  point(s, 0xff8844, 4, [2, 0, 0]);
  mesh(s, cylinder(0.9, 0.9, 1.6, 32, 1, true), lambert(0xffffff, { side: THREE.DoubleSide }), {
    position: [2, 0, 0],
    rotation: [50, 0, 0],
    name: 'tube',
  });
  ground(s, lambert(0xcccccc), 14, -1, 4);
});

// --- emissive, vertex colours, multi-material

def('emissive', 0x000000, (s) => {
  perspective(s, [0, 2, 7]);
  directional(s, 0xffffff, 0.8, [2, 3, 4]);
  const e = (c, i) => ({ emissive: c, emissiveIntensity: i });
  mesh(s, sphere(0.8, 32, 16), lambert(0x222222, e(0xff0000, 0.5)), { position: [-2.4, 0.9, 0] });
  mesh(s, sphere(0.8, 32, 16), lambert(0x222222, e(0xff0000, 1)), { position: [0, 0.9, 0] });
  mesh(s, sphere(0.8, 32, 16), lambert(0x222222, e(0xff0000, 2.5)), { position: [2.4, 0.9, 0] });
  mesh(s, sphere(0.8, 32, 16), phong(0x444444, e(0x2266ff, 0.3)), { position: [-2.4, -1.0, 0] });
  mesh(s, sphere(0.8, 32, 16), phong(0x444444, e(0x2266ff, 1)), { position: [0, -1.0, 0] });
  mesh(s, sphere(0.8, 32, 16), phong(0x444444, { emissive: 0x808080, emissiveIntensity: 1, flatShading: true }), { position: [2.4, -1.0, 0] });
});

def('vertex-colors', 0x000000, (s) => {
  perspective(s, [0, 1, 6]);
  directional(s, 0xffffff, 2.5, [1, 2, 3]);
  s.add(new THREE.AmbientLight(0xffffff, 0.5));
  const n = 6;
  const positions = [];
  const normals = [];
  const colors = [];
  const index = [];
  for (let j = 0; j <= n; j++) {
    for (let i = 0; i <= n; i++) {
      const u = i / n;
      const v = j / n;
      const x = u * 2 - 1;
      const y = v * 2 - 1;
      const z = 0.3 * Math.sin(3 * x) * Math.cos(2 * y);
      positions.push(x, y, z);
      const nx = -0.9 * Math.cos(3 * x) * Math.cos(2 * y);
      const ny = 0.6 * Math.sin(3 * x) * Math.sin(2 * y);
      const len = Math.hypot(nx, ny, 1);
      normals.push(nx / len, ny / len, 1 / len);
      colors.push(u, v, 1 - u * v);
    }
  }
  for (let j = 0; j < n; j++) {
    for (let i = 0; i < n; i++) {
      const a = j * (n + 1) + i;
      index.push(a, a + 1, a + n + 1, a + 1, a + n + 2, a + n + 1);
    }
  }
  const g = buffer({ positions, normals, colors, index });
  mesh(s, g, basic(0xffffff, { vertexColors: true }), { position: [-2.3, 0.6, 0], scale: 0.9 });
  mesh(s, g, lambert(0xffffff, { vertexColors: true }), { position: [0, 0.6, 0], scale: 0.9 });
  mesh(s, g, phong(0xffff80, { vertexColors: true, shininess: 50 }), { position: [2.3, 0.6, 0], scale: 0.9 });
  mesh(s, g, lambert(0xffffff, { vertexColors: false }), { position: [0, -1.5, 0], scale: 0.9 });
});

def('multi-material-box', 0x101010, (s) => {
  perspective(s, [0, 2, 5]);
  directional(s, 0xffffff, 2, [1, 3, 2]);
  point(s, 0x88aaff, 4, [-2, 1, 2]);
  const mats = [
    basic(0xff0000),
    lambert(0x00ff00),
    phong(0x0000ff, { shininess: 50 }),
    phong(0xffff00, { flatShading: true }),
    lambert(0x222222, { emissive: 0xff00ff, emissiveIntensity: 0.6 }),
    basic(0x00ffff),
  ];
  mesh(s, box(1.4, 1.4, 1.4, 2, 2, 2), mats, { position: [-1.2, 0, 0], rotation: [30, 40, 0] });
  mesh(s, box(1.4, 1.4, 1.4), mats, { position: [1.2, 0, 0], rotation: [-25, 220, 10] });
});

def('buffer-groups', 0x000000, (s) => {
  perspective(s, [0, 1.5, 5]);
  directional(s, 0xffffff, 2, [1, 2, 3]);
  // Indexed BufferGeometry with normals and three groups; slot 1 unused by any group.
  const positions = [];
  const normals = [];
  const index = [];
  for (let k = 0; k < 4; k++) {
    const x0 = -2 + k;
    const ang = (k - 1.5) * 0.35;
    const nx = Math.sin(ang);
    const nz = Math.cos(ang);
    const b = positions.length / 3;
    positions.push(x0, -1, 0, x0 + 0.95, -1, 0, x0 + 0.95, 1, 0, x0, 1, 0);
    for (let i = 0; i < 4; i++) normals.push(nx, 0, nz);
    index.push(b, b + 1, b + 2, b, b + 2, b + 3);
  }
  const g = buffer({ positions, normals, index, groups: [[0, 6, 0], [6, 6, 2], [12, 12, 3]] });
  mesh(s, g, [lambert(0xff8844), basic(0xff00ff), phong(0x44ff88, { shininess: 10 }), phong(0x8888ff, { side: THREE.DoubleSide })], {
    rotation: [0, 15, 0],
  });
});

// --- specular

def('shininess-extremes', 0x000000, (s) => {
  perspective(s, [0, 1, 7]);
  directional(s, 0xffffff, 2, [0, 2, 5]);
  point(s, 0xffffff, 8, [2, 2, 3]);
  const vals = [0, 1, 5, 30, 200, 1000];
  vals.forEach((sh, i) => {
    mesh(s, sphere(0.6, 64, 32), phong(0x4060a0, { specular: 0xffffff, shininess: sh }), {
      position: [-3 + (6 * i) / (vals.length - 1), 0, 0],
      name: `shininess-${sh}`,
    });
  });
});

def('phong-specular', 0x000000, (s) => {
  perspective(s, [0, 1.5, 6]);
  directional(s, 0xffffff, 3, [-3, 1, -2]); // grazing, from behind: Fresnel towards white
  directional(s, 0xffffff, 1, [1, 2, 3]);
  mesh(s, sphere(0.9, 64, 32), phong(0x202020, { specular: 0xff0000, shininess: 20 }), { position: [-2, 0, 0] });
  mesh(s, sphere(0.9, 64, 32), phong(0x202020, { specular: 0x00ff00, shininess: 60 }), { position: [0, 0, 0] });
  mesh(s, knot(0.5, 0.2, 128, 16), phong(0x202020, { specular: 0x8080ff, shininess: 300 }), { position: [2, 0, 0] });
});

def('saturation', 0x000000, (s) => {
  perspective(s, [0, 2, 6]);
  directional(s, 0xffffff, 8, [1, 2, 3]);
  point(s, 0xff2200, 30, [-2, 1, 1.5]);
  mesh(s, sphere(0.9, 48, 24), lambert(0xff8040), { position: [-1.6, 0, 0] });
  mesh(s, sphere(0.9, 48, 24), phong(0x4080ff, { shininess: 20, specular: 0xffffff }), { position: [1.6, 0, 0] });
  ground(s, lambert(0x606060), 12, -0.9, 4);
});

// --- cameras

def('ortho-zoom', 0x111111, (s) => {
  orthographic(s, [4, 4, 6], [0, 0, 0], { halfHeight: 3, zoom: 1.6, near: 0.1, far: 40 });
  directional(s, 0xffffff, 2, [1, 3, 2]);
  point(s, 0xff8844, 5, [-1, 1.5, 2]);
  mesh(s, sphere(0.8, 48, 24), phong(0xffffff, { shininess: 80 }), { position: [-1, 0, 0] });
  mesh(s, box(1, 1, 1), phong(0x44aaff), { position: [1, 0, 0] });
  mesh(s, knot(0.4, 0.14, 96, 12), phong(0xffcc66, { shininess: 30 }), { position: [0, 0, 1.5] });
  ground(s, lambert(0x777777), 10, -0.8);
});

def('perspective-zoom', 0x000000, (s) => {
  perspective(s, [0, 2, 8], [0, 0, 0], { fov: 40, zoom: 2.2 });
  directional(s, 0xffffff, 2, [2, 3, 4]);
  mesh(s, sphere(0.8, 48, 24), phong(0xff8866, { shininess: 50 }), { position: [-0.9, 0, 0] });
  mesh(s, box(0.9, 0.9, 0.9), lambert(0x66aaff), { position: [0.9, 0, 0], rotation: [20, 30, 0] });
  ground(s, lambert(0x888888), 10, -0.8);
});

def('first-camera', 0x000000, (s) => {
  // The camera used is the first in a depth-first walk: the one inside the rig group comes
  // before the scene's later direct child.
  const rig = group(s, { position: [0, 1, 0], rotation: [0, 30, 0], name: 'rig' });
  perspective(rig, [0, 1, 6], [0, -1, 0], { name: 'rig-camera' });
  perspective(s, [0, 10, 0.01], [0, 0, 0], { name: 'top-camera' });
  directional(s, 0xffffff, 2, [1, 2, 3]);
  mesh(s, box(1.2, 1.2, 1.2), lambert(0xff8844), { position: [-1, 0, 0] });
  mesh(s, sphere(0.7, 32, 16), phong(0x44ccff), { position: [1.2, 0, 0.5] });
  ground(s, lambert(0x666666), 12, -0.6);
});

def('near-plane', 0x203040, (s) => {
  // near = 1: the ground, a long box and a big triangle cross the near plane (some vertices
  // behind the camera); far = 30 cuts the far end of the ground.
  perspective(s, [0, 0.6, 3], [0, 0, 0], { near: 1, far: 30, fov: 60 });
  directional(s, 0xffffff, 2, [1, 3, 2]);
  mesh(s, plane(80, 80, 10, 10), lambert(0xaaaaaa), { position: [0, -0.5, 0], rotation: [-90, 0, 0] });
  mesh(s, box(0.6, 0.6, 8), phong(0xff6644), { position: [-0.8, 0, 1], rotation: [0, 10, 0] });
  const tri = buffer({ positions: [0.3, -0.4, 6, 1.5, -0.4, -3, 0.6, 1.2, -1], normals: [-1, 0, 0.2, -1, 0, 0.2, -1, 0, 0.2] });
  mesh(s, tri, phong(0x66ff99, { side: THREE.DoubleSide }), { name: 'crossing-triangle' });
  mesh(s, sphere(0.4, 32, 16), phong(0xffffff), { position: [0.3, 0.2, 1.8] });
});

// --- transforms

def('nested-groups', 0x000000, (s) => {
  perspective(s, [0, 2, 8]);
  directional(s, 0xffffff, 2, [1, 2, 3]);
  point(s, 0xff8844, 6, [-3, 1, 2]);
  const g1 = group(s, { position: [0, 0, 0], rotation: [0, 25, 0], scale: [1.2, 0.8, 1], name: 'g1' });
  const g2 = group(g1, { position: [1.5, 0.5, 0], rotation: [30, 0, 15], scale: [0.6, 1.5, 1], name: 'g2' });
  const g3 = group(g2, { position: [0, 1, 0], rotation: [0, 0, 45], scale: [2, 0.5, 0.7], name: 'g3' });
  mesh(g1, sphere(0.8, 48, 24), phong(0xffffff, { shininess: 60 }), { position: [-2, 0, 0], scale: [1, 1.8, 0.6] });
  mesh(g2, sphere(0.6, 48, 24), phong(0x66aaff, { shininess: 60 }), { rotation: [0, 0, 30] });
  mesh(g3, knot(0.5, 0.15, 96, 12), lambert(0xffcc66), { scale: [1, 1, 3] });
  mesh(g3, box(0.5, 0.5, 0.5), phong(0xff6666, { flatShading: true }), { position: [1, -1, 0], rotation: [10, 20, 30] });
});

def('mirror-scale', 0x000000, (s) => {
  perspective(s, [0, 1.5, 7]);
  directional(s, 0xffffff, 2, [1, 2, 3]);
  s.add(new THREE.AmbientLight(0x404040, 1));
  const k = knot(0.5, 0.18, 96, 12);
  mesh(s, k, phong(0xff8866), { position: [-2.2, 0, 0] });
  mesh(s, k, phong(0xff8866), { position: [0, 0, 0], scale: [-1, 1, 1], name: 'mirror-x' });
  mesh(s, k, phong(0xff8866), { position: [2.2, 0, 0], scale: [-1, -1, -1], name: 'mirror-xyz' });
  const c = cylinder(0.5, 0.5, 1, 24, 1, true);
  mesh(s, c, lambert(0x66ccff, { side: THREE.BackSide }), { position: [-1.1, -1.6, 0], scale: [1, -1, 1], rotation: [30, 0, 0] });
  mesh(s, c, lambert(0x66ccff, { side: THREE.FrontSide }), { position: [1.1, -1.6, 0], scale: [1, 1, -1.5], rotation: [30, 0, 0] });
});

// --- depth

def('overlap-many', 0x000000, (s) => {
  perspective(s, [0, 3, 9]);
  directional(s, 0xffffff, 1.8, [1, 2, 3]);
  s.add(new THREE.AmbientLight(0xffffff, 0.3));
  const rnd = mulberry32(12345);
  const shared = phong(0xdddddd, { shininess: 50 });
  for (let i = 0; i < 70; i++) {
    const kind = Math.floor(rnd() * 3);
    const col = Math.floor(rnd() * 0xffffff);
    const matKind = Math.floor(rnd() * 4);
    const mat = matKind === 0 ? shared : matKind === 1 ? lambert(col) : matKind === 2 ? phong(col) : basic(col);
    const geo = kind === 0 ? box(0.8, 0.8, 0.8) : kind === 1 ? sphere(0.5, 24, 12) : cylinder(0.3, 0.4, 1, 16);
    mesh(s, geo, mat, {
      position: [(rnd() - 0.5) * 7, (rnd() - 0.5) * 4, (rnd() - 0.5) * 4],
      rotation: [rnd() * 360, rnd() * 360, rnd() * 360],
      scale: 0.6 + rnd(),
    });
  }
});

def('coplanar-identical', 0x000000, (s) => {
  // Equal depths with identical vertices: depth values are bit-identical, so with LessEqual
  // the later draw wins, and three.js's draw order (material id, then z, then object id) decides.
  perspective(s, [0, 2, 5]);
  directional(s, 0xffffff, 2, [1, 2, 3]);
  const p = plane(1.6, 1.6);
  mesh(s, p, lambert(0xff0000), { position: [-1, 0, 0], rotation: [-30, 0, 0], name: 'first-material' });
  mesh(s, p, lambert(0x00ff00), { position: [-1, 0, 0], rotation: [-30, 0, 0], name: 'second-material' });
  const shared = basic(0x4488ff);
  mesh(s, p, shared, { position: [1, 0, 0], rotation: [-30, 0, 0], name: 'shared-a' });
  mesh(s, p, basic(0xffff00), { position: [1, 0, 0], rotation: [-30, 0, 0], name: 'yellow' });
  mesh(s, p, shared, { position: [1, 0, 0], rotation: [-30, 0, 0], name: 'shared-b' });
});

def('coplanar-zfight', 0x000000, (s) => {
  // Coplanar surfaces with different tessellations: the interpolated depths differ in the last
  // bits, so which one wins per pixel is not defined by three.js (z-fighting).
  perspective(s, [0, 2, 5]);
  directional(s, 0xffffff, 2, [1, 2, 3]);
  mesh(s, plane(3, 2, 1, 1), lambert(0xff4444), { rotation: [-30, 0, 0] });
  mesh(s, plane(3, 2, 7, 5), lambert(0x44ff44), { rotation: [-30, 0, 0] });
});

// --- geometry coverage

def('cylinder', 0x000000, (s) => {
  perspective(s, [0, 3, 7]);
  directional(s, 0xffffff, 2, [1, 3, 2]);
  s.add(new THREE.AmbientLight(0xffffff, 0.2));
  mesh(s, cylinder(0.8, 0.8, 1.6, 32), phong(0xff8866), { position: [-2.2, 0, 0] });
  mesh(s, cylinder(0.3, 1, 1.6, 24, 3), lambert(0x66aaff), { position: [0, 0, 0] });
  mesh(s, cylinder(1, 0.6, 1.4, 32, 1, false, 0, 270 * DEG), phong(0xffdd66, { side: THREE.DoubleSide }), {
    position: [2.2, 0, 0],
    rotation: [0, 30, 0],
  });
});

def('cone', 0x000000, (s) => {
  perspective(s, [0, 2, 6]);
  directional(s, 0xffffff, 2, [1, 3, 2]);
  mesh(s, new THREE.ConeGeometry(0.8, 1.8, 32), phong(0xff8866), { position: [-1.5, 0, 0] });
  mesh(s, new THREE.ConeGeometry(0.8, 1.5, 8, 2), lambert(0x66aaff, { flatShading: true }), { position: [1.5, 0, 0], rotation: [20, 0, 0] });
});

def('torus-knots', 0x000000, (s) => {
  perspective(s, [0, 0, 7]);
  directional(s, 0xffffff, 2, [1, 2, 3]);
  point(s, 0x66aaff, 8, [-2, -1, 2]);
  mesh(s, knot(0.9, 0.3, 200, 24), phong(0xffffff, { shininess: 120 }), { position: [-2, 0, 0] });
  mesh(s, knot(0.8, 0.25, 160, 12, 3, 5), phong(0xffaa55, { shininess: 30 }), { position: [1.5, 0.8, 0] });
  mesh(s, knot(0.6, 0.2, 64, 8, 1, 4), lambert(0x88ff88), { position: [1.5, -1.3, 0] });
});

def('plane-segments', 0x000000, (s) => {
  perspective(s, [0, 1.2, 5], [0, -0.5, 0]);
  point(s, 0xffffff, 3, [0, -0.6, 0.5]);
  spot(s, 0xffdd99, 15, [2, 2, -2], [0, -1, 0], { angle: 30, penumbra: 0.8 });
  mesh(s, plane(10, 10, 20, 20), phong(0xffffff, { shininess: 50 }), { position: [0, -1, 0], rotation: [-90, 0, 0] });
  mesh(s, plane(3, 2, 1, 1), lambert(0xff8866), { position: [0, 0, -2] });
});

def('tiny-triangles', 0x000000, (s) => {
  perspective(s, [0, 0, 12]);
  directional(s, 0xffffff, 2, [1, 2, 3]);
  s.add(new THREE.AmbientLight(0xffffff, 0.3));
  mesh(s, sphere(1.2, 256, 128), phong(0xffffff), { position: [-3, 0, 0] });
  mesh(s, ico(1.2, 6), lambert(0xffaa66), { position: [0, 0, 0] });
  const rnd = mulberry32(777);
  for (let i = 0; i < 40; i++) {
    mesh(s, sphere(0.05 + rnd() * 0.1, 8, 6), phong(Math.floor(rnd() * 0xffffff)), {
      position: [2 + rnd() * 3, (rnd() - 0.5) * 4, (rnd() - 0.5) * 2],
    });
  }
});

def('empty', 0x336699, (s) => {
  perspective(s, [0, 0, 5]);
  s.add(new THREE.AmbientLight(0xffffff, 1));
});

// ---------------------------------------------------------------- output


/** JSON with objects indented and arrays of numbers on one line. */
function stringify(value, indent = '') {
  if (Array.isArray(value)) {
    if (value.every((v) => typeof v !== 'object' || v === null)) return '[' + value.map((v) => JSON.stringify(v)).join(',') + ']';
    const inner = indent + '  ';
    return '[\n' + value.map((v) => inner + stringify(v, inner)).join(',\n') + '\n' + indent + ']';
  }
  if (value && typeof value === 'object') {
    const keys = Object.keys(value).filter((k) => value[k] !== undefined);
    if (keys.length === 0) return '{}';
    const inner = indent + '  ';
    return '{\n' + keys.map((k) => inner + JSON.stringify(k) + ': ' + stringify(value[k], inner)).join(',\n') + '\n' + indent + '}';
  }
  return JSON.stringify(value);
}

export function buildScene(name) {
  const def = SCENES[name];
  if (!def) throw new Error(`unknown scene ${name}`);
  const scene = newScene(def.bg);
  scene.name = name;
  def.build(scene);
  assignUuids(scene, hashString(name));
  scene.updateMatrixWorld(true);
  return scene.toJSON();
}

export const SCENE_NAMES = Object.keys(SCENES);

function main() {
  const args = process.argv.slice(2);
  let out = path.join(HERE, 'scenes');
  const names = [];
  for (let i = 0; i < args.length; i++) {
    if (args[i] === '--out') out = args[++i];
    else if (args[i] === '-h' || args[i] === '--help') {
      console.log('usage: node generate-scenes.mjs [--out DIR] [NAME...]\nscenes: ' + SCENE_NAMES.join(' '));
      return;
    } else names.push(args[i]);
  }
  fs.mkdirSync(out, { recursive: true });
  for (const name of names.length ? names : SCENE_NAMES) {
    const file = path.join(out, `${name}.json`);
    fs.writeFileSync(file, stringify(buildScene(name)) + '\n');
  }
  console.log(`wrote ${(names.length ? names : SCENE_NAMES).length} scenes to ${path.relative(process.cwd(), out) || '.'}`);
}

if (process.argv[1] && path.resolve(process.argv[1]) === fileURLToPath(import.meta.url)) main();
