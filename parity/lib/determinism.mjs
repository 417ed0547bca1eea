// Deterministic randomness for the scene generators (parity/generate-scenes.mjs and
// bench/lib/generate-scenes.mjs): a seeded PRNG, a string hash to seed it by scene name, and
// uuid-shaped strings for every object, geometry and material, so regenerating a scene gives
// the same bytes.

/** mulberry32: a small seeded PRNG returning floats in [0, 1). */
export function mulberry32(seed) {
  let a = seed >>> 0;
  return () => {
    a = (a + 0x6d2b79f5) >>> 0;
    let t = a;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
}

/** FNV-1a of a string, as an unsigned 32-bit seed. */
export function hashString(s) {
  let h = 2166136261;
  for (let i = 0; i < s.length; i++) h = Math.imul(h ^ s.charCodeAt(i), 16777619);
  return h >>> 0;
}

/** Deterministic uuid-shaped strings for every object, geometry and material of a scene. */
export function assignUuids(scene, seed) {
  const rnd = mulberry32(seed);
  const hex = (n) => Array.from({ length: n }, () => Math.floor(rnd() * 16).toString(16)).join('');
  const uuid = () => `${hex(8)}-${hex(4)}-4${hex(3)}-${'89ab'[Math.floor(rnd() * 4)]}${hex(3)}-${hex(12)}`.toUpperCase();
  const seen = new Set();
  const give = (o) => {
    if (o && !seen.has(o)) {
      seen.add(o);
      o.uuid = uuid();
    }
  };
  scene.traverse((o) => {
    give(o);
    if (o.target) give(o.target);
    if (o.shadow && o.shadow.camera) give(o.shadow.camera);
    if (o.geometry) give(o.geometry);
    for (const m of [].concat(o.material || [])) give(m);
  });
}
