/** A number the summary shows that is not physically possible is flagged beside it (the road model has no thermal derating). */
import { describe, expect, it } from 'vitest';
import { MAX_WINDING_C, SUMMARY_LINES } from '../src/ui/summaryView.ts';
import { SETTINGS } from '../src/sim/plantLayout.generated.ts';

describe('summary flags', () => {
  const winding = SUMMARY_LINES.find((l) => l.label === 'hottest motor winding')!;
  it('the winding ceiling is the settings table\'s own for a start temperature', () => {
    expect(MAX_WINDING_C).toBe(SETTINGS.find((s) => s.name === 'motor_start_temp_c')!.max);
  });
  it('flags a winding above it, with the reason, and nothing at or below it', () => {
    expect(winding.flag?.(MAX_WINDING_C)).toBeUndefined();
    expect(winding.flag?.(95)).toBeUndefined();
    expect(winding.flag?.(220)).toMatch(/above 150 °C.*no thermal derating/);
  });
});
