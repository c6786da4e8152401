/**
 * Regeneration strategies in rides (src/sim/strategies, native/road_strategy.h). Independent
 * expectations: the ledger still balances; "off" sends nothing into the battery; what a subset
 * strategy regenerates is part of what "always" does; the C gate and the same strategy written
 * as a rule (evaluated by the rule language, sampled) agree; thesis-variant strategies are the
 * thesis's own modes bit for bit; the gate's switching is located, so stepping stays cheap.
 */
import { describe, expect, it } from 'vitest';
import { MODELS } from '../src/sim/models.ts';
import { loadLibraryRoute } from '../src/sim/node/routeFiles.ts';
import { presetSettings } from '../src/sim/presets.ts';
import { roadOfRoute } from '../src/sim/rideRoad.ts';
import { findScenario } from '../src/sim/scenarios.ts';
import { parseStrategy, runStrategyRide, StrategyError, strategyPlan, RULE_PERIOD_S } from '../src/sim/strategies/index.ts';
import { MPS_PER_MPH } from '../src/sim/units.ts';
import { core, relDiff } from './helpers.ts';

const road = roadOfRoute(loadLibraryRoute('reconstructed-test-drive-1'));
/** A regenerating controller, braking at the 20 stop signs and to 7 m/s on descents. */
const BIKE = { ...presetSettings('dd-500w-48v-regen'), rider_speed_limit_mps: 7 };
const ride = (strategy: string, settings = BIKE, rules: Record<string, string> = {}) =>
  runStrategyRide(core, MODELS.road, settings, road, strategyPlan(parseStrategy(strategy), MODELS.road, rules)).summary;
const regen = (s: ReturnType<typeof ride>) => s.energy_wh.regenerated!;

describe('strategy texts', () => {
  it('read parameters with their units into the rule library’s SI parameters', () => {
    const p = (t: string) => {
      const c = parseStrategy(t);
      return c.kind === 'builtin' ? c.instance.params : c.name;
    };
    expect(p('above-speed:12')).toEqual({ speed_mps: 12 * MPS_PER_MPH });
    expect(p('above-speed:18kmh')).toEqual({ speed_mps: 5 });
    expect(p('above-speed:4mps')).toEqual({ speed_mps: 4 });
    expect(p('descent:2')).toEqual({ grade: 0.02 });
    expect(p('descent:2.5%')).toEqual({ grade: 0.025 });
    expect(p('speed-limit:15/2')).toEqual({ limit_mps: 15 * MPS_PER_MPH, margin_mps: 2 * MPS_PER_MPH });
    expect(p('keypad:1/2.5/5km')).toEqual({ switch_at_m: [1609.344, 2.5 * 1609.344, 5000] });
    expect(p('rule:my file.rule')).toBe('my file.rule');
    expect(p('descent')).toEqual({ grade: 0.015 });
  });

  it('refuse what they cannot read, naming the strategy and the part', () => {
    const err = (t: string) => {
      try {
        parseStrategy(t);
      } catch (e) {
        expect(e).toBeInstanceOf(StrategyError);
        return (e as Error).message;
      }
      throw new Error(`read ${t}`);
    };
    expect(err('sometimes')).toMatch(/"sometimes" is not one of off, always, keypad, above-speed, descent, stops, speed-limit, rule:NAME/);
    expect(err('above-speed:fast')).toMatch(/strategy above-speed:fast: "fast" is not a speed/);
    expect(err('descent:2/3')).toMatch(/takes at most 1 parameter/);
    expect(err('stops:1')).toMatch(/takes no parameters/);
    expect(err('keypad:3/1')).toMatch(/switch_at_m\[1\].*not an increasing distance/);
    expect(err('keypad')).toMatch(/give the places/);
    expect(err('rule:')).toMatch(/give the rule/);
    expect(() => strategyPlan(parseStrategy('rule:x'), MODELS.road, { x: 'speed >' })).toThrow(/strategy rule:x: .* at 1:\d+/);
  });
});

describe('strategies on the road model', () => {
  const always = ride('always');
  it('the ledger balances under every strategy, and "off" puts nothing into the battery', () => {
    expect(regen(always)).toBeGreaterThan(1);
    for (const s of ['off', 'always', 'stops', 'descent', 'above-speed:15', 'speed-limit:15', 'keypad:2/6', 'rule:r']) {
      const r = ride(s, BIKE, { r: 'speed > 10 mph -> regen 5 A' });
      expect(r.energy_balance_rel_error, s).toBeLessThan(1e-9);
      expect(r.stop_reason, s).toBe('distance');
    }
    const off = ride('off');
    expect(regen(off)).toBe(0);
    expect(off.energy_wh.battery_in).toBe(0);
    // Friction takes what regeneration took: the braking energy is the same either way, to the voltage's small effect on the drive.
    const braking = (s: typeof off) => s.energy_wh.brakes! + s.energy_wh.regenerated!;
    expect(braking(off)).toBeGreaterThan(braking(always) * 0.95);
  });

  it('stop-sign braking and speed-limit braking are the parts of "always": their regeneration adds up to it', () => {
    const stops = regen(ride('stops'));
    const limit = regen(ride('speed-limit:' + 7 / MPS_PER_MPH));
    expect(stops).toBeGreaterThan(0.1);
    expect(limit).toBeGreaterThan(0.1);
    expect(stops).toBeLessThan(regen(always));
    expect(limit).toBeLessThan(regen(always));
    // Not exactly: the battery's voltage, and so the drive, follows what went in.
    expect(relDiff(stops + limit, regen(always))).toBeLessThan(0.02);
  });

  it('above a speed and on descents: threshold 0 is "always", an unreachable one is "off"', () => {
    expect(relDiff(regen(ride('above-speed:0')), regen(always))).toBeLessThan(1e-6);
    expect(regen(ride('above-speed:60'))).toBe(0);
    expect(regen(ride('descent:90'))).toBe(0);
    const d = regen(ride('descent:1'));
    expect(d).toBeGreaterThan(0);
    expect(d).toBeLessThan(regen(always));
    expect(regen(ride('descent:3'))).toBeLessThan(d);
  });

  it('the plant’s gate and the same strategy as a rule agree (C against the rule language, sampled every 0.5 s)', () => {
    expect(RULE_PERIOD_S).toBe(0.5);
    const rules = { a: 'regen', v: 'speed > 10 mph -> regen', d: 'grade < -1.5% -> regen\nelse -> no regen' };
    expect(relDiff(regen(ride('rule:a', BIKE, rules)), regen(always))).toBeLessThan(1e-6);
    // Braking crosses 10 mph downward; the sampled rule holds its "regen" to the end of the slice, so it takes a little more.
    const sampled = regen(ride('rule:v', BIKE, rules));
    const located = regen(ride('above-speed:10'));
    expect(sampled).toBeGreaterThan(located);
    expect(relDiff(sampled, located)).toBeLessThan(0.1);
    expect(relDiff(regen(ride('rule:d', BIKE, rules)), regen(ride('descent:1.5')))).toBeLessThan(0.02);
  });

  it('a rule’s current caps regeneration; "regen 0 A" is none', () => {
    const rules = { cap: 'regen 2 A', zero: 'regen 0 A' };
    const capped = regen(ride('rule:cap', BIKE, rules));
    expect(capped).toBeGreaterThan(0);
    expect(capped).toBeLessThan(regen(always) * 0.9);
    expect(regen(ride('rule:zero', BIKE, rules))).toBe(0);
  });

  it('keypad presses: none reached is "off"; one at the start is "always" (to the sampling)', () => {
    expect(regen(ride('keypad:50'))).toBe(0);
    expect(relDiff(regen(ride('keypad:0')), regen(always))).toBeLessThan(1e-6);
    const half = regen(ride('keypad:0/6'));
    expect(half).toBeGreaterThan(0);
    expect(half).toBeLessThan(regen(always));
  });

  it('the gate switching is located, not stepped over: a gated ride takes about the steps of an ungated one', () => {
    for (const s of ['descent:1', 'above-speed:15', 'stops']) {
      const r = ride(s);
      expect(r.steps, s).toBeLessThan(always.steps * 1.15);
    }
  });

  it('the default strategy setting rides exactly as before strategies existed (regen_when 0 is the old brake split)', () => {
    const plain = runStrategyRide(core, MODELS.road, { ...BIKE, drive_mode: 1 }, road, undefined).summary;
    const withDefault = runStrategyRide(core, MODELS.road, { ...BIKE, drive_mode: 1, regen_when: 0, regen_gate_on: 1, regen_motor_current_max_a: 0 }, road, undefined).summary;
    expect(withDefault).toEqual(plain);
    expect({ ...always, settings: undefined }).toEqual({ ...plain, settings: undefined });
  });
});

describe('strategies on the thesis variants', () => {
  const scenarioRide = (id: string, strategy?: string) => {
    const sc = findScenario(id)!;
    const plan = strategy ? strategyPlan(parseStrategy(strategy), MODELS.thesis) : undefined;
    return runStrategyRide(core, MODELS.thesis, { ...sc.settings, model_variant: 0 }, roadOfRoute(loadLibraryRoute(sc.routeId)), plan).summary;
  };
  it('off and always are the thesis’s battery and regeneration modes, bit for bit', () => {
    expect(scenarioRide('thesis-s3-regen', 'off')).toEqual(scenarioRide('thesis-s3-battery'));
    expect(scenarioRide('thesis-s3-battery', 'always')).toEqual(scenarioRide('thesis-s3-regen'));
  });
  it('the keypad switches the mode at its places (regeneration from 1 mi on lies between the two modes)', () => {
    const battery = scenarioRide('thesis-s3-battery');
    const regenMode = scenarioRide('thesis-s3-regen');
    const keyed = scenarioRide('thesis-s3-battery', 'keypad:1');
    const lo = Math.min(battery.distance_mi, regenMode.distance_mi);
    const hi = Math.max(battery.distance_mi, regenMode.distance_mi);
    expect(keyed.distance_mi).toBeGreaterThan(lo);
    expect(keyed.distance_mi).toBeLessThan(hi);
    expect(keyed.energy_balance_rel_error).toBeLessThan(1e-9);
  });
});
