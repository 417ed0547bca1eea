// The committed suite must be exactly what generate-scenes.mjs writes (it is deterministic), and
// every scene must follow the suite's rules: a camera child of the Scene, a Color background.
import test from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { execFileSync } from 'node:child_process';
import { fileURLToPath } from 'node:url';

const PARITY = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..');
const SCENES = path.join(PARITY, 'scenes');

test('parity/scenes/ is up to date with generate-scenes.mjs', () => {
  const tmp = fs.mkdtempSync(path.join(os.tmpdir(), 'parity-scenes-'));
  try {
    execFileSync(process.execPath, [path.join(PARITY, 'generate-scenes.mjs'), '--out', tmp], { stdio: 'pipe' });
    const made = fs.readdirSync(tmp).sort();
    const committed = fs.readdirSync(SCENES).filter((f) => f.endsWith('.json')).sort();
    assert.deepEqual(committed, made, 'scene files differ from the generator: run `node generate-scenes.mjs`');
    for (const f of made) {
      assert.ok(fs.readFileSync(path.join(tmp, f)).equals(fs.readFileSync(path.join(SCENES, f))), `${f} is stale: run node generate-scenes.mjs`);
    }
  } finally {
    fs.rmSync(tmp, { recursive: true, force: true });
  }
});

test('the suite has at least 30 scenes, each with a camera and a background colour', () => {
  const files = fs.readdirSync(SCENES).filter((f) => f.endsWith('.json'));
  assert.ok(files.length >= 30, `only ${files.length} scenes`);
  for (const f of files) {
    const j = JSON.parse(fs.readFileSync(path.join(SCENES, f), 'utf8'));
    assert.equal(j.object.type, 'Scene', f);
    assert.equal(typeof j.object.background, 'number', `${f}: background`);
    let camera = false;
    const walk = (o) => {
      if (/Camera$/.test(o.type)) camera = true;
      (o.children || []).forEach(walk);
    };
    walk(j.object);
    assert.ok(camera, `${f}: no camera`);
  }
});

test('exceptions.json names only existing scenes and records reason and figures', () => {
  const file = path.join(PARITY, 'exceptions.json');
  if (!fs.existsSync(file)) return;
  const { scenes } = JSON.parse(fs.readFileSync(file, 'utf8'));
  for (const [name, e] of Object.entries(scenes)) {
    assert.ok(fs.existsSync(path.join(SCENES, `${name}.json`)), `exception for unknown scene ${name}`);
    assert.equal(typeof e.reason, 'string', name);
    assert.equal(typeof e.within2, 'number', name);
    assert.equal(typeof e.psnrOff, 'number', name);
  }
});
