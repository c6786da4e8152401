/**
 * What the board's LCD abbreviations mean, from the screens native/firmware.c draws (draw()): a newcomer
 * reads "OFF   G3 y 100" as three facts, not a code.
 */
import { h } from './dom.ts';

export const LCD_LEGEND_ENTRIES: [string, string][] = [
  ['1Gear 2Pwr 3Reg', 'main screen, the keys: 1 opens the gear screen, 2 POWER, 3 REGEN'],
  ['OFF · POWER · REGEN', 'the mode the relays are in: OFF every relay open (the bike coasts); POWER the battery drives the motor (RB2–RB4); REGEN the motor charges the battery through the rectifier and boost converter (RB5–RB7)'],
  ['WAIT', 'the dead time between opening one relay group and closing the other, so the two never conduct together'],
  ['G3', 'the gear the CVT is set to, 1–9'],
  ['y 100', "the CVT actuator's potentiometer reading y in ADC counts (0–255 with the 8-bit ADC, 0–1023 with 10 bits), which the PID drives to the gear's set point"],
  ['Gear 1-9 *:back', 'gear screen: press 1–9 to choose a gear, * to go back'],
  ['Now G3 set 512', 'the gear in force and its set point (ADC counts) for the potentiometer'],
];

export function lcdLegend(): HTMLElement {
  const list = h('dl', { class: 'lcd-legend-list' });
  for (const [term, meaning] of LCD_LEGEND_ENTRIES) list.append(h('dt', { text: term }), h('dd', { text: meaning }));
  return h('details', { class: 'lcd-legend', 'data-testid': 'lcd-legend' }, h('summary', { text: 'What the LCD says' }), list);
}
