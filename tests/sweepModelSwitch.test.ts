/**
 * A sweep's parameter rows on a model change (src/sim/sweep/modelSwitch.ts): a setting the new
 * model reads is kept as typed; rider_weight_n becomes rider_mass_kg on the road model with every
 * value divided by g (so the swept riders weigh what they did); a setting with no counterpart is
 * flagged. Every switched row's values pass the sweep's own value check on the new model.
 */
import { describe, expect, it } from 'vitest';
import { MODELS } from '../src/sim/models.ts';
import { settingInfo } from '../src/sim/plant.ts';
import { modelTakesInput, rowForModel, scaleValuesText } from '../src/sim/sweep/modelSwitch.ts';
import { sweepValuesProblem } from '../src/sim/sweep/valueCheck.ts';
import { parseAxisValues } from '../src/ui/explore/axisText.ts';

const g = settingInfo('gravity_mps2').default;
const ctx = (id: keyof typeof MODELS) => ({ models: [MODELS[id]], routeIds: [], ruleNames: [] });

describe('sweep rows on a model change', () => {
  it('keeps what the new model reads, including the special inputs and rider_mass_kg on the thesis variants', () => {
    expect(rowForModel(MODELS.road, 'gear_ratio', '1.2:2:0.2')).toEqual({ kind: 'kept', name: 'gear_ratio', values: '1.2:2:0.2' });
    expect(rowForModel(MODELS.road, 'drive_mode', 'battery, regen').kind).toBe('kept');
    expect(rowForModel(MODELS.thesis, 'rider_mass_kg', '60, 80').kind).toBe('kept');
    expect(modelTakesInput(MODELS.road, 'ctrl_regen_on')).toBe(true);
    expect(modelTakesInput(MODELS.thesis, 'ctrl_regen_on')).toBe(false);
    expect(modelTakesInput(MODELS.road, 'model_variant')).toBe(false);
  });

  it('switches rider_weight_n to rider_mass_kg on the road model, each value divided by g', () => {
    const r = rowForModel(MODELS.road, 'rider_weight_n', '500, 600, 700, 800, 900, 1000');
    expect(r.kind).toBe('switched');
    expect(r.name).toBe('rider_mass_kg');
    const kg = parseAxisValues(r.values) as number[];
    [500, 600, 700, 800, 900, 1000].forEach((n, k) => expect(Math.abs(kg[k] * g - n) / n).toBeLessThan(1e-5));
    expect(sweepValuesProblem('rider_mass_kg', kg, ctx('road'))).toBeUndefined();
    expect((r as { note: string }).note).toMatch(/rider_weight_n is not read by the road model: switched to rider_mass_kg/);
    // A range keeps its shape: from, to and step all scaled, so the same riders are swept.
    const range = rowForModel(MODELS.road, 'rider_weight_n', `${50 * g}:${100 * g}:${10 * g}`);
    expect(parseAxisValues(range.values)).toEqual([50, 60, 70, 80, 90, 100]);
  });

  it('maps the rolling coefficient and the motor constant both ways, unchanged', () => {
    expect(rowForModel(MODELS.road, 'rolling_coeff', '0.004, 0.006')).toMatchObject({ kind: 'switched', name: 'crr', values: '0.004, 0.006' });
    expect(rowForModel(MODELS.corrected, 'crr', '0.004')).toMatchObject({ kind: 'switched', name: 'rolling_coeff' });
    expect(rowForModel(MODELS.road, 'alpha_nm_per_a', '1.2, 1.3')).toMatchObject({ kind: 'switched', name: 'motor_ke_vs_per_rad' });
    expect(rowForModel(MODELS.road, 'start_voltage_v', '48, 50')).toMatchObject({ kind: 'switched', name: 'start_rest_voltage_v' });
  });

  it('flags a setting with no counterpart', () => {
    const r = rowForModel(MODELS.road, 'pedal_torque_nm', '0, 5');
    expect(r).toEqual({ kind: 'unread', name: 'pedal_torque_nm', values: '0, 5', problem: 'pedal_torque_nm is not read by the road model: choose one of its settings' });
    expect(rowForModel(MODELS.thesis, 'ctrl_regen_on', '0, 1').kind).toBe('unread');
  });

  it('scales only the numbers of a typed list', () => {
    expect(scaleValuesText('100:200:50', 0.5)).toBe('50:100:25');
    expect(scaleValuesText('1e3, 2.5', 2)).toBe('2000, 5');
    expect(scaleValuesText('7, 8', 1)).toBe('7, 8');
  });
});
