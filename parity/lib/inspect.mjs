#!/usr/bin/env node
// Looks at one scene's results for diagnosis:
//   node lib/inspect.mjs results/SCENE                 worst off-silhouette pixels, histogram of |Δ|
//   node lib/inspect.mjs results/SCENE X Y [R]         expected / actual / id around pixel (X, Y)
// Coordinates are image pixels, row 0 at the top (as in the PNGs).

import fs from 'node:fs';
import path from 'node:path';
import { PNG } from 'pngjs';
import { silhouetteMask } from './compare.mjs';

const [dir, xs, ys, rs] = process.argv.slice(2);
if (!dir) {
  console.error('usage: node lib/inspect.mjs results/SCENE [X Y [R]]');
  process.exit(2);
}
const read = (f) => PNG.sync.read(fs.readFileSync(path.join(dir, f)));
const ex = read('expected.png');
const act = read('actual.png');
const idp = read('ids.png');
const { width: w, height: h } = ex;
const ids = new Int32Array(w * h);
for (let i = 0; i < w * h; i++) ids[i] = (idp.data[i * 4] << 16) | (idp.data[i * 4 + 1] << 8) | idp.data[i * 4 + 2];
const mask = silhouetteMask(ids, w, h);
const px = (img, i) => [img.data[i * 4], img.data[i * 4 + 1], img.data[i * 4 + 2]];

if (xs !== undefined) {
  const X = +xs;
  const Y = +ys;
  const R = rs === undefined ? 0 : +rs;
  for (let y = Math.max(0, Y - R); y <= Math.min(h - 1, Y + R); y++) {
    for (let x = Math.max(0, X - R); x <= Math.min(w - 1, X + R); x++) {
      const i = y * w + x;
      const e = px(ex, i);
      const a = px(act, i);
      console.log(
        `(${x},${y}) expected ${e.join(',')} actual ${a.join(',')} Δ ${a.map((v, k) => v - e[k]).join(',')} ` +
          `id #${ids[i].toString(16).padStart(6, '0')}${mask[i] ? ' silhouette' : ''}`,
      );
    }
  }
} else {
  const hist = new Map();
  const byId = new Map();
  const worst = [];
  for (let i = 0; i < w * h; i++) {
    if (mask[i]) continue;
    const e = px(ex, i);
    const a = px(act, i);
    const d = Math.max(...a.map((v, k) => Math.abs(v - e[k])));
    hist.set(d, (hist.get(d) || 0) + 1);
    if (d > 2) {
      const k = ids[i].toString(16).padStart(6, '0');
      byId.set(k, (byId.get(k) || 0) + 1);
    }
    worst.push([d, i]);
  }
  worst.sort((a, b) => b[0] - a[0]);
  console.log('off-silhouette max|Δ| histogram:', [...hist.entries()].sort((a, b) => a[0] - b[0]).map(([d, n]) => `${d}:${n}`).join(' '));
  console.log('off-silhouette pixels off by > 2, per id colour:', [...byId.entries()].map(([k, n]) => `#${k}:${n}`).join(' ') || 'none');
  for (const [d, i] of worst.slice(0, 12)) {
    if (d === 0) break;
    console.log(`(${i % w},${Math.floor(i / w)}) Δ ${d} expected ${px(ex, i).join(',')} actual ${px(act, i).join(',')} id #${ids[i].toString(16).padStart(6, '0')}`);
  }
}
