/**
 * Screenshots of each view at a desktop (1400 × 900) and a phone (390 × 844) size, into
 * docs/screenshots/, linked from the README. Run by hand (`npm run screenshots`), not in
 * `npm test`: it starts the Vite dev server and Debian's Chromium (tests/browser/harness.ts),
 * offline, so the map shows no tiles. The Ride view is shot a minute into a ride at 100×.
 */
import { mkdirSync } from 'node:fs';
import { join } from 'node:path';
import { root, startBrowserHarness } from '../tests/browser/harness.ts';

const SIZES = [
  { name: 'desktop', width: 1400, height: 900 },
  { name: 'phone', width: 390, height: 844 },
] as const;
const VIEWS = ['ride', 'explore', 'board', 'bondgraph'] as const;

const out = join(root, 'docs/screenshots');
mkdirSync(out, { recursive: true });
const harness = await startBrowserHarness();
try {
  for (const size of SIZES) {
    const context = await harness.browser.newContext({ viewport: { width: size.width, height: size.height } });
    const { page } = await harness.openPage({ context });
    await page.getByTestId('run').click();
    await page.waitForFunction(() => Number.parseFloat(document.querySelector('[data-testid=readout-time]')?.textContent ?? '') >= 1, undefined, { timeout: 60_000 });
    await page.getByTestId('pause').click();
    for (const view of VIEWS) {
      await page.getByTestId(`nav-${view}`).click();
      // Charts redraw after the resize the shell sends; the bond graph loads its files.
      await page.waitForTimeout(view === 'bondgraph' ? 2500 : 1200);
      const file = join(out, `${view}-${size.name}.png`);
      await page.screenshot({ path: file });
      console.log(file);
    }
    await context.close();
  }
} finally {
  await harness.close();
}
