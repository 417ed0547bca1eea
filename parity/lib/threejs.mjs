// Drives the three.js side: one headless Chromium (Debian's binary, through playwright-core), one
// page, reused for every scene. WebGL2 runs on ANGLE over SwiftShader, so no GPU is needed and
// the pixels are the same on every x86-64 machine with the same Chromium build.

import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { chromium } from 'playwright-core';
import { startServer } from './server.mjs';

const HERE = path.dirname(fileURLToPath(import.meta.url));
const PARITY = path.resolve(HERE, '..');

export const CHROMIUM_FLAGS = [
  '--use-gl=angle',
  '--use-angle=swiftshader',
  '--enable-unsafe-swiftshader',
  '--ignore-gpu-blocklist',
  '--no-sandbox',
  '--disable-gpu-sandbox',
  '--disable-background-networking',
  '--disable-component-update',
  '--disable-sync',
  '--disable-quic',
  '--no-first-run',
  '--force-color-profile=srgb',
];

// /usr/bin/chromium on Debian is a shell wrapper that execs this binary; playwright needs the
// binary itself. CHROMIUM may name another.
const CANDIDATES = ['/usr/lib/chromium/chromium', '/usr/lib/chromium-browser/chromium-browser'];

export function findChromium() {
  if (process.env.CHROMIUM) {
    if (!fs.existsSync(process.env.CHROMIUM)) throw new Error(`CHROMIUM=${process.env.CHROMIUM} does not exist`);
    return process.env.CHROMIUM;
  }
  for (const c of CANDIDATES) if (fs.existsSync(c)) return c;
  throw new Error(
    `no Chromium binary found (looked at ${CANDIDATES.join(', ')}); ` +
      'install it with `apt-get install chromium` or set CHROMIUM to the real binary (not a shell wrapper)',
  );
}

export class ThreeSide {
  static async start({ log = () => {} } = {}) {
    const self = new ThreeSide();
    self.server = await startServer({
      '/page/': path.join(PARITY, 'page'),
      '/three/': path.join(PARITY, 'node_modules', 'three'),
    });
    const executablePath = findChromium();
    self.browser = await chromium.launch({ executablePath, headless: true, args: CHROMIUM_FLAGS });
    self.page = await self.browser.newPage();
    self.consoleErrors = [];
    self.page.on('console', (msg) => {
      if (msg.type() === 'error' || msg.type() === 'warning') {
        self.consoleErrors.push(msg.text());
        log(`[chromium ${msg.type()}] ${msg.text()}`);
      }
    });
    self.page.on('pageerror', (err) => {
      self.consoleErrors.push(String(err));
      log(`[page error] ${err}`);
    });
    await self.page.goto(`${self.server.url}/page/index.html`);
    await self.page.waitForFunction(() => window.parityReady === true, null, { timeout: 60000 });
    self.executablePath = executablePath;
    self.browserVersion = self.browser.version();
    return self;
  }

  info() {
    return this.page.evaluate(() => window.parity.info());
  }

  selfCheck(w, h) {
    return this.page.evaluate(([w, h]) => window.parity.selfCheck(w, h), [w, h]);
  }

  /**
   * Renders one scene. Returns { image, ids, triangles (Buffers, RGBA), idTable, background,
   * camera, draws, renderMs, idMs, warnings } with rows top-first.
   */
  async render(jsonText, w, h) {
    this.consoleErrors = [];
    const r = await this.page.evaluate(([t, w, h]) => window.parity.render(t, w, h), [jsonText, w, h]);
    r.image = Buffer.from(r.image, 'base64');
    r.ids = Buffer.from(r.ids, 'base64');
    r.triangles = Buffer.from(r.triangles, 'base64');
    r.warnings = this.consoleErrors.slice();
    return r;
  }

  async close() {
    if (this.browser) await this.browser.close();
    if (this.server) await this.server.close();
  }
}
