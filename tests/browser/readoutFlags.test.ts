/**
 * A flagged readout keeps its ⚠ on screen at a phone's width (Chromium, offline): the bar's
 * columns are 68 px at 390 px, and the ellipsis that shortens a long value ate the flag
 * ("111.85 mph ⚠" read "111.85 …"), leaving a number no bicycle shows unflagged. The values
 * are drawn by the page's own showReadouts (src/ui/readouts.ts) with its plausibility bounds.
 */
import { describe, expect, it } from 'vitest';
import { browserTestsEnabled, useBrowserHarness } from './harness.ts';

describe.runIf(browserTestsEnabled)('flagged and annotated readouts at a phone’s width', () => {
  const harness = useBrowserHarness({ dev: true });

  it('show the whole value and its ⚠', async () => {
    const context = await harness.browser.newContext({ viewport: { width: 390, height: 844 } });
    const { page, errors } = await harness.openPage({ context });
    // A string, not a function: vitest would rewrite a function's import() for Node.
    const shown: { id: string; text: string; flagged: boolean; fits: boolean; width: number }[] = await page.evaluate(`(async () => {
      const { showReadouts } = await import('/src/ui/readouts.ts');
      const { outputId } = await import('/src/sim/plant.ts');
      const { UNITS } = await import('/src/ui/unitSystem.ts');
      const o = new Float64Array(1024);
      // 50 m/s (111.85 mph), 210 rpm, a 101.2 V pack, a 151.3 °C winding: each past its bound (docs/plausibility.md).
      const set = (name, v) => (o[outputId(name)] = v);
      set('time_s', 600);
      set('speed_mps', 50);
      set('pedal_rpm', 210);
      set('voltage_v', 101.2);
      set('motor_temp_c', 151.3);
      set('soc', 0.5);
      showReadouts(document, o, UNITS.imperial, true);
      return ['speed', 'rpm', 'voltage', 'motor-temp'].map((id) => {
        const el = document.getElementById('readout-' + id);
        return { id, text: el.textContent, flagged: el.dataset.flag === 'true', fits: el.scrollWidth <= el.clientWidth, width: el.clientWidth };
      });
    })()`);
    for (const r of shown) {
      expect(r.flagged, r.id).toBe(true);
      expect(r.text, r.id).toMatch(/ ⚠$/);
      expect(r.width, r.id).toBeLessThan(100); // a phone's column: the case that clipped
      expect(r.fits, `${r.id} "${r.text}" fits its column`).toBe(true);
    }
    expect(shown[0].text).toBe('111.85 mph ⚠');
    // The freewheel's note (road model: 0 rpm while the bike rolls on, riding) is whole too, with its reason.
    const coasting: { text: string; title: string | null; fits: boolean } = await page.evaluate(`(async () => {
      const { showReadouts } = await import('/src/ui/readouts.ts');
      const { outputId } = await import('/src/sim/plant.ts');
      const { UNITS } = await import('/src/ui/unitSystem.ts');
      const o = new Float64Array(1024);
      o[outputId('time_s')] = 600;
      o[outputId('speed_mps')] = 9;
      o[outputId('voltage_v')] = 50;
      o[outputId('soc')] = 0.5;
      showReadouts(document, o, UNITS.imperial, true);
      const el = document.getElementById('readout-rpm');
      return { text: el.textContent, title: el.getAttribute('title'), fits: el.scrollWidth <= el.clientWidth };
    })()`);
    expect(coasting.text).toBe('0 rpm (not pedalling)');
    expect(coasting.title).toMatch(/^Not pedalling: the cranks stand on the freewheel/);
    expect(coasting.fits).toBe(true);
    expect(errors).toEqual([]);
    await context.close();
  });
});
