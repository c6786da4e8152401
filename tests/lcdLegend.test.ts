/** The LCD legend explains every piece of text the firmware's screens draw (native/firmware.c, draw()), so it cannot drift from them. */
import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { LCD_LEGEND_ENTRIES } from '../src/ui/board/lcdLegend.ts';

const source = readFileSync(new URL('../native/firmware.c', import.meta.url), 'utf8');
const draw = source.slice(source.indexOf('static void draw('), source.indexOf('void fw_step('));
const literals = [...draw.matchAll(/put_s\(&l[01], (?:[^;]*\? )?"([^"]+)"(?: : [^)]*)?\)/g)].map((m) => m[1].trim());
const modeNames = /names\[FW_NMODES\] = \{([^}]*)\}/.exec(source)![1].match(/"([^"]+)"/g)!.map((s) => s.slice(1, -1));

describe('the LCD legend', () => {
  it('finds the screens the firmware draws', () => {
    expect(literals).toEqual(expect.arrayContaining(['1Gear 2Pwr 3Reg', 'WAIT', 'G', 'y', 'Gear 1-9 *:back', 'Now G', 'set']));
    expect(modeNames).toEqual(['OFF', 'POWER', 'REGEN']);
  });
  it('has a term for every literal and mode name, and a meaning for each term', () => {
    const terms = LCD_LEGEND_ENTRIES.map(([t]) => t).join(' | ');
    for (const word of [...literals, ...modeNames]) expect(terms, word).toContain(word);
    for (const [term, meaning] of LCD_LEGEND_ENTRIES) expect(meaning.length, term).toBeGreaterThan(20);
  });
});
