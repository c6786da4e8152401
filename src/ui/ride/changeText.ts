/**
 * A change made mid-ride as the summary lists it and the chart marks it, in the field's words
 * (src/ui/settingText.ts): "drive_mode 0 → 1" reads "Drive mode: battery → regeneration".
 */
import type { RideMark } from '../../sim/run.ts';
import { settingLabel, valueText } from '../settingText.ts';
import type { UnitSystem } from '../unitSystem.ts';

/** "1.2 min: Drive mode: battery → regeneration", and the chart's shorter "Drive mode → regeneration". */
export function changeText(m: Pick<RideMark, 'time_s' | 'name' | 'from' | 'to'>, system: UnitSystem): { entry: string; mark: string } {
  const label = settingLabel(m.name);
  const to = valueText(m.name, m.to, system);
  return {
    entry: `${(m.time_s / 60).toFixed(1)} min: ${label}: ${valueText(m.name, m.from, system)} → ${to}`,
    mark: `${label} → ${to}`,
  };
}
