// Unit tests of the comparison maths (no browser needed): `node --test test/` in parity/.
import test from 'node:test';
import assert from 'node:assert/strict';
import { backgroundMismatches, compareImages, decodeIds, silhouetteMask } from '../lib/compare.mjs';

function image(w, h, f) {
  const b = Buffer.alloc(w * h * 4);
  for (let y = 0; y < h; y++)
    for (let x = 0; x < w; x++) {
      const [r, g, bl] = f(x, y);
      b.set([r, g, bl, 255], (y * w + x) * 4);
    }
  return b;
}

test('silhouette band is one pixel on both sides of a boundary', () => {
  const w = 8;
  const h = 3;
  const ids = Int32Array.from({ length: w * h }, (_, i) => (i % w < 4 ? 0 : 1));
  const mask = silhouetteMask(ids, w, h);
  for (let y = 0; y < h; y++) {
    const rowMask = Array.from(mask.subarray(y * w, (y + 1) * w));
    assert.deepEqual(rowMask, [0, 0, 0, 1, 1, 0, 0, 0]);
  }
});

test('diagonal neighbours count as boundaries too', () => {
  const ids = Int32Array.from([0, 0, 0, 0, 2, 0, 0, 0, 0]);
  assert.deepEqual(Array.from(silhouetteMask(ids, 3, 3)), [1, 1, 1, 1, 1, 1, 1, 1, 1]);
});

test('identical images: infinite PSNR, all within tolerance', () => {
  const a = image(4, 4, (x, y) => [x * 10, y * 10, 7]);
  const m = compareImages(a, Buffer.from(a), new Uint8Array(16), 4, 4);
  assert.equal(m.psnrOff, Infinity);
  assert.equal(m.within2, 1);
  assert.deepEqual(m.maxDelta, [0, 0, 0]);
});

test('PSNR over off-silhouette pixels only; masked pixels reported apart', () => {
  const w = 10;
  const h = 10;
  const a = image(w, h, () => [100, 100, 100]);
  // Every pixel off by 1 in red; pixel 0 off by 100 in all channels but masked out.
  const b = image(w, h, (x, y) => (x === 0 && y === 0 ? [200, 200, 200] : [101, 100, 100]));
  const mask = new Uint8Array(w * h);
  mask[0] = 1;
  const m = compareImages(a, b, mask, w, h);
  // MSE over 99 pixels × 3 channels = 99 / 297 = 1/3.
  assert.ok(Math.abs(m.psnrOff - 10 * Math.log10((255 * 255) / (1 / 3))) < 1e-9);
  assert.equal(m.silPixels, 1);
  assert.equal(m.silDiffer, 1);
  assert.equal(m.offDiffer, 0);
  assert.equal(m.within2, 0.99);
  assert.deepEqual(m.maxDelta, [100, 100, 100]);
  assert.deepEqual(m.maxDeltaOff, [1, 0, 0]);
});

test('within-2 counts a pixel only if all three channels are within 2', () => {
  const a = image(2, 1, () => [10, 10, 10]);
  const b = image(2, 1, (x) => (x === 0 ? [12, 8, 12] : [10, 10, 13]));
  const m = compareImages(a, b, new Uint8Array(2), 2, 1);
  assert.equal(m.within2, 0.5);
  assert.equal(m.offDiffer, 1);
});

test('id colours decode through the table; unknown colours are counted', () => {
  const rgba = Buffer.from([0, 0, 0, 255, 0x12, 0x34, 0x56, 255, 1, 2, 3, 255]);
  const { ids, unknown } = decodeIds(rgba, [{ id: 5, color: 0x123456 }], 3, 1);
  assert.deepEqual(Array.from(ids), [0, 5, -1]);
  assert.equal(unknown, 1);
});

test('background check looks at id-0 pixels only', () => {
  const img = Buffer.from([0x11, 0x22, 0x33, 255, 0, 0, 0, 255, 0x11, 0x22, 0x34, 255]);
  assert.equal(backgroundMismatches(img, Int32Array.from([0, 1, 0]), 0x112233, 3, 1), 1);
});
