/**
 * A regeneration strategy as one short text, the same in a sweep spec, a CLI option and a
 * share link:
 *
 *   off | always | stops
 *   above-speed[:SPEED]            SPEED in mph unless it says kmh or mps   (default 6 mph)
 *   descent[:GRADE]                GRADE in per cent (2 or 2%)              (default 1.5 %)
 *   speed-limit[:SPEED[/MARGIN]]   the limit the rider brakes to downhill   (default 15 mph, margin 1 mph)
 *   keypad:D/D/...                 places the rider presses the mode key (mi unless km or m);
 *                                  the ride starts in battery mode, each press toggles
 *   rule:NAME                      a custom rule (docs/rules.md); its source is the spec's rules[NAME]
 *
 * Parameters are separated by "/" because "," separates a sweep axis's values.
 * The built-ins' parameters and ranges are the rule library's (src/sim/rules/builtins.ts).
 */
import { BUILTIN_STRATEGY_IDS, builtinStrategy, StrategyParamError, type BuiltinStrategyId, type StrategyInstance } from '../rules/index.ts';
import { M_PER_MILE, MPS_PER_MPH } from '../units.ts';

export type StrategyChoice =
  | { kind: 'builtin'; text: string; instance: StrategyInstance }
  | { kind: 'rule'; text: string; name: string };

/** A strategy text that cannot be read; the message names the strategy and the part at fault. */
export class StrategyError extends Error {
  override name = 'StrategyError';
}

const SPEED_UNITS: Record<string, number> = { '': MPS_PER_MPH, mph: MPS_PER_MPH, kmh: 1 / 3.6, mps: 1 };
const DISTANCE_UNITS: Record<string, number> = { '': M_PER_MILE, mi: M_PER_MILE, km: 1000, m: 1 };
const GRADE_UNITS: Record<string, number> = { '': 0.01, '%': 0.01 };

function quantity(text: string, strategy: string, what: string, units: Record<string, number>): number {
  const m = /^\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:e[-+]?\d+)?)\s*([a-z%]*)\s*$/i.exec(text);
  const factor = m ? units[m[2].toLowerCase()] : undefined;
  if (!m || factor === undefined) {
    const names = Object.keys(units).filter(Boolean).join(', ');
    throw new StrategyError(`strategy ${strategy}: "${text}" is not a ${what} (a number, optionally with ${names})`);
  }
  return Number(m[1]) * factor;
}

function instance(id: BuiltinStrategyId, text: string, params: Record<string, number | number[]>): StrategyChoice {
  try {
    return { kind: 'builtin', text, instance: builtinStrategy(id, params) };
  } catch (e) {
    if (e instanceof StrategyParamError) throw new StrategyError(`strategy ${text}: ${e.message}`);
    throw e;
  }
}

export function parseStrategy(text: string): StrategyChoice {
  if (typeof text !== 'string') throw new StrategyError(`strategy: ${JSON.stringify(text)} is not a strategy name`);
  const t = text.trim();
  const colon = t.indexOf(':');
  const id = colon < 0 ? t : t.slice(0, colon);
  const arg = colon < 0 ? undefined : t.slice(colon + 1);
  const parts = arg === undefined ? [] : arg.split('/');
  const none = (n: number) => {
    if (parts.length > n) throw new StrategyError(`strategy ${t}: ${id} takes ${n === 0 ? 'no parameters' : `at most ${n} parameter${n > 1 ? 's' : ''}`}`);
  };
  switch (id) {
    case 'rule':
      if (!arg) throw new StrategyError('strategy rule: give the rule, rule:NAME (a file in the CLI)');
      return { kind: 'rule', text: t, name: arg };
    case 'off':
    case 'always':
    case 'stops':
      none(0);
      return instance(id, t, {});
    case 'above-speed':
      none(1);
      return instance(id, t, parts.length ? { speed_mps: quantity(parts[0], t, 'speed', SPEED_UNITS) } : {});
    case 'descent':
      none(1);
      return instance(id, t, parts.length ? { grade: quantity(parts[0], t, 'grade', GRADE_UNITS) } : {});
    case 'speed-limit': {
      none(2);
      const p: Record<string, number> = {};
      if (parts.length > 0) p.limit_mps = quantity(parts[0], t, 'speed', SPEED_UNITS);
      if (parts.length > 1) p.margin_mps = quantity(parts[1], t, 'speed', SPEED_UNITS);
      return instance(id, t, p);
    }
    case 'keypad': {
      if (!arg) throw new StrategyError('strategy keypad: give the places of the key presses, e.g. keypad:1.2/2.5 (mi)');
      return instance(id, t, { switch_at_m: parts.map((p) => quantity(p, t, 'distance', DISTANCE_UNITS)) });
    }
    default:
      throw new StrategyError(`strategy: "${t}" is not one of ${BUILTIN_STRATEGY_IDS.join(', ')}, rule:NAME`);
  }
}
