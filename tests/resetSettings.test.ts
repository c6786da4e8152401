/** Which settings act only at a ride's reset: the list read from the settings table's words, checked against the plant. */
import { describe, expect, it } from 'vitest';
import { MODEL_IDS, MODELS } from '../src/sim/models.ts';
import type { SettingName } from '../src/sim/plant.ts';
import { actsAtReset, liveInputs, pendingAtReset } from '../src/ui/bike/resetSettings.ts';
import { core } from './helpers.ts';

/** A value of each reset-time setting that gives another start than the default. */
const OTHER: Record<string, number> = { start_voltage_v: 46, start_speed_mps: 5, motor_start_temp_c: 70, start_soc: 0.5 };

/** Sixty seconds of a ride, as its outputs; `mid` is set after the reset, `atReset` before it. */
function ride(model: (typeof MODEL_IDS)[number], atReset: Record<string, number>, mid: Record<string, number>): Float64Array {
  const p = MODELS[model].create(core, atReset);
  try {
    for (const [n, v] of Object.entries(mid)) p.set(n as SettingName, v);
    p.advanceFixed(0.1, 600);
    return p.outputs.slice();
  } finally {
    p.destroy();
  }
}

describe('settings that act at reset', () => {
  it('are the four the table describes "at reset": start voltage, start speed, winding start temperature, start charge', () => {
    const names = new Set(MODEL_IDS.flatMap((id) => MODELS[id].settings.filter(actsAtReset).map((r) => r.name)));
    expect([...names].sort()).toEqual(['motor_start_temp_c', 'start_soc', 'start_speed_mps', 'start_voltage_v']);
  });

  it.each(MODEL_IDS)('%s: each one set after the reset leaves the ride as it was; set before the reset it changes it', (model) => {
    const rows = MODELS[model].settings.filter(actsAtReset);
    expect(rows.length).toBeGreaterThan(0);
    const plain = ride(model, {}, {});
    for (const row of rows) {
      const v = { [row.name]: OTHER[row.name] };
      expect(ride(model, {}, v), `${row.name} mid-ride`).toEqual(plain);
      expect(ride(model, v, {}), `${row.name} at reset`).not.toEqual(plain);
    }
    // A setting the plant reads all along changes the ride when set after the reset (so the check above can fail).
    const live: Record<string, number> = model === 'road' ? { cargo_mass_kg: 40 } : { rider_weight_n: 900 };
    expect(ride(model, {}, live)).not.toEqual(plain);
  });

  it('a change made after the start is pending until the next reset; the ride is sent only the others', () => {
    const rows = MODELS.road.settings;
    const started = { start_soc: 1, motor_start_temp_c: 20, cargo_mass_kg: 0 };
    expect(pendingAtReset(rows, started, { start_soc: 0.5, motor_start_temp_c: 20, cargo_mass_kg: 10 })).toEqual({ start_soc: 0.5 });
    expect(pendingAtReset(rows, started, started)).toEqual({});
    expect(liveInputs(rows, { start_soc: 0.5, start_speed_mps: 9, cargo_mass_kg: 10 })).toEqual({ cargo_mass_kg: 10 });
  });
});
