// Pixel comparison of three.js's render (expected) with shadekit's (actual). Pure functions on
// RGBA byte buffers (rows top-first), so they are unit-tested without a browser.
//
// Figures per scene:
//   within2      share of ALL pixels whose three channels are each within 2/255
//   psnrOff      PSNR (dB, RGB, peak 255) over the pixels OFF silhouettes; Infinity when equal
//   maxDelta     max |Δ| per channel (R, G, B) over all pixels
//   silDiffer    silhouette-band pixels off by more than 2/255 in some channel (reported apart)
//   offDiffer    off-silhouette pixels off by more than 2/255
//   innerDiffer  of those, the ones not next to any triangle edge either (from the triangle-id
//                image): differences inside a triangle, i.e. shading, not coverage. Diagnosis only.
// The silhouette band: every pixel whose 3×3 neighbourhood in the id image holds more than one
// id, i.e. a 1-pixel band on both sides of every boundary between two objects or between an
// object and the background. Those pixels may legitimately differ: shadekit snaps vertices to
// 1/256 pixel, SwiftShader to 1/16, so a pixel centre near an edge can fall on either side.

export const TOLERANCE = 2;

/** Triangle-id image -> 24-bit numbers (0 = background). */
export function decodeTriangles(rgba, w, h) {
  const t = new Int32Array(w * h);
  for (let i = 0; i < w * h; i++) t[i] = (rgba[i * 4] << 16) | (rgba[i * 4 + 1] << 8) | rgba[i * 4 + 2];
  return t;
}

/** Decodes id-image colours to id numbers through the page's table; unknown colours -> -1. */
export function decodeIds(idsRgba, idTable, w, h) {
  const byColor = new Map(idTable.map((e) => [e.color, e.id]));
  const ids = new Int32Array(w * h);
  let unknown = 0;
  for (let i = 0; i < w * h; i++) {
    const c = (idsRgba[i * 4] << 16) | (idsRgba[i * 4 + 1] << 8) | idsRgba[i * 4 + 2];
    const id = c === 0 ? 0 : byColor.get(c);
    if (id === undefined) {
      ids[i] = -1;
      unknown++;
    } else ids[i] = id;
  }
  return { ids, unknown };
}

/** 1 where the pixel is in the silhouette band (its 3×3 neighbourhood holds two ids). */
export function silhouetteMask(ids, w, h) {
  const mask = new Uint8Array(w * h);
  for (let y = 0; y < h; y++) {
    for (let x = 0; x < w; x++) {
      const c = ids[y * w + x];
      let edge = false;
      for (let dy = -1; dy <= 1 && !edge; dy++) {
        const yy = y + dy;
        if (yy < 0 || yy >= h) continue;
        for (let dx = -1; dx <= 1; dx++) {
          const xx = x + dx;
          if (xx < 0 || xx >= w) continue;
          if (ids[yy * w + xx] !== c) {
            edge = true;
            break;
          }
        }
      }
      if (edge) mask[y * w + x] = 1;
    }
  }
  return mask;
}

/**
 * Compares two RGBA images of w×h under a silhouette mask. Returns the figures above plus
 * counts, the worst off-silhouette pixels, and an amplified diff image (RGBA).
 */
export function compareImages(expected, actual, mask, w, h, { amplify = 16, worst = 8, triangleMask = null } = {}) {
  const n = w * h;
  let within = 0;
  let offCount = 0;
  let offSq = 0;
  let offDiffer = 0;
  let innerDiffer = 0;
  let silCount = 0;
  let silDiffer = 0;
  const maxDelta = [0, 0, 0];
  const maxDeltaOff = [0, 0, 0];
  const diff = Buffer.alloc(n * 4);
  const top = []; // worst off-silhouette pixels: {x, y, d, expected, actual}
  for (let i = 0; i < n; i++) {
    const o = i * 4;
    const d0 = Math.abs(expected[o] - actual[o]);
    const d1 = Math.abs(expected[o + 1] - actual[o + 1]);
    const d2 = Math.abs(expected[o + 2] - actual[o + 2]);
    const dm = Math.max(d0, d1, d2);
    if (d0 > maxDelta[0]) maxDelta[0] = d0;
    if (d1 > maxDelta[1]) maxDelta[1] = d1;
    if (d2 > maxDelta[2]) maxDelta[2] = d2;
    if (dm <= TOLERANCE) within++;
    if (mask[i]) {
      silCount++;
      if (dm > TOLERANCE) silDiffer++;
    } else {
      offCount++;
      offSq += d0 * d0 + d1 * d1 + d2 * d2;
      if (dm > TOLERANCE) {
        offDiffer++;
        if (triangleMask && !triangleMask[i]) innerDiffer++;
      }
      if (d0 > maxDeltaOff[0]) maxDeltaOff[0] = d0;
      if (d1 > maxDeltaOff[1]) maxDeltaOff[1] = d1;
      if (d2 > maxDeltaOff[2]) maxDeltaOff[2] = d2;
      if (dm > 0 && (top.length < worst || dm > top[top.length - 1].d)) {
        top.push({
          x: i % w,
          y: Math.floor(i / w),
          d: dm,
          expected: [expected[o], expected[o + 1], expected[o + 2]],
          actual: [actual[o], actual[o + 1], actual[o + 2]],
        });
        top.sort((a, b) => b.d - a.d);
        if (top.length > worst) top.pop();
      }
    }
    diff[o] = Math.min(255, d0 * amplify);
    diff[o + 1] = Math.min(255, d1 * amplify);
    diff[o + 2] = Math.min(255, d2 * amplify);
    // The silhouette band shows dark blue where it agrees, so the excluded pixels are visible.
    if (mask[i] && dm === 0) diff[o + 2] = 48;
    diff[o + 3] = 255;
  }
  const mse = offCount ? offSq / (offCount * 3) : 0;
  return {
    within2: within / n,
    psnrOff: mse === 0 ? Infinity : 10 * Math.log10((255 * 255) / mse),
    mseOff: mse,
    maxDelta,
    maxDeltaOff,
    pixels: n,
    offPixels: offCount,
    offDiffer,
    innerDiffer: triangleMask ? innerDiffer : null,
    silPixels: silCount,
    silDiffer,
    worstOff: top,
    diff,
  };
}

/** Background check: pixels with id 0 (nothing drawn) must equal the background hex exactly. */
export function backgroundMismatches(image, ids, background, w, h) {
  if (background === null || background === undefined) return 0;
  const r = (background >> 16) & 255;
  const g = (background >> 8) & 255;
  const b = background & 255;
  let bad = 0;
  for (let i = 0; i < w * h; i++) {
    if (ids[i] !== 0) continue;
    const o = i * 4;
    if (image[o] !== r || image[o + 1] !== g || image[o + 2] !== b) bad++;
  }
  return bad;
}

/** PSNR for tables: 'inf' when the images are equal. */
export function formatPsnr(p) {
  return p === Infinity ? 'inf' : p.toFixed(2);
}
