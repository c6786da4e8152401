/**
 * The explorer's share link: the sweep's spec and the view (chart, metric, axes, slice) in
 * the URL's query (`?explore=` base64url JSON), so opening it re-runs the same sweep (a
 * sweep is deterministic) and draws the same chart. What comes back from a URL is checked
 * like a file: a bad link gives a message naming the problem, and the page keeps its own.
 */
import { isObject, checkBase, checkRules, ScenarioSetError } from '../scenarioSets/schema.ts';
import { METRICS } from '../scenarioSets/diffTable.ts';
import { isSweepInputName, sweepSize, SweepSpecError } from '../sweep/plan.ts';
import type { SweepSpec, SweepValue } from '../sweep/types.ts';
import { CHART_KINDS, type ExploreView } from './figures.ts';

export const SHARE_PARAM = 'explore';
export const SHARE_VERSION = 1;
/** A link re-runs its sweep when opened: bigger sweeps are shared as JSON files instead. */
export const MAX_SHARED_POINTS = 20_000;
/** Browsers and servers cut URLs somewhere past this; a longer state is refused at encoding. */
export const MAX_SHARE_CHARS = 8000;

export interface ExploreShare {
  v: typeof SHARE_VERSION;
  spec: SweepSpec;
  view: ExploreView;
}

export class ShareLinkError extends Error {
  override name = 'ShareLinkError';
}

const toBase64Url = (text: string): string => {
  const bytes = new TextEncoder().encode(text);
  let bin = '';
  for (const b of bytes) bin += String.fromCharCode(b);
  return btoa(bin).replace(/\+/g, '-').replace(/\//g, '_').replace(/=+$/, '');
};
const fromBase64Url = (b64: string): string =>
  new TextDecoder('utf-8', { fatal: true }).decode(Uint8Array.from(atob(b64.replace(/-/g, '+').replace(/_/g, '/')), (c) => c.charCodeAt(0)));

export function encodeShareState(state: ExploreShare): string {
  const text = toBase64Url(JSON.stringify(state));
  if (text.length > MAX_SHARE_CHARS) throw new ShareLinkError(`this view needs a ${text.length}-character link (at most ${MAX_SHARE_CHARS}); export the sweep as JSON instead`);
  return text;
}

const inputName = (path: string, v: unknown) => {
  if (typeof v !== 'string' || !(isSweepInputName(v) || v === 'index')) throw new ShareLinkError(`${path}: ${JSON.stringify(v)} is not an input of a sweep`);
  return v;
};

function checkView(v: unknown): ExploreView {
  if (!isObject(v)) throw new ShareLinkError('view: missing');
  if (!CHART_KINDS.includes(v.chart as never)) throw new ShareLinkError(`view.chart: ${JSON.stringify(v.chart)} is not one of ${CHART_KINDS.join(', ')}`);
  if (!METRICS.some((m) => m.key === v.metric)) throw new ShareLinkError(`view.metric: ${JSON.stringify(v.metric)} is not one of ${METRICS.map((m) => m.key).join(', ')}`);
  const view: ExploreView = { chart: v.chart as ExploreView['chart'], metric: v.metric as ExploreView['metric'], x: inputName('view.x', v.x) };
  if (v.y !== undefined) view.y = inputName('view.y', v.y);
  if (v.fixed !== undefined) {
    if (!isObject(v.fixed)) throw new ShareLinkError('view.fixed: must be an object of input values');
    const fixed: Record<string, SweepValue> = {};
    for (const [k, x] of Object.entries(v.fixed)) {
      inputName(`view.fixed.${k}`, k);
      if (!(typeof x === 'string' || (typeof x === 'number' && Number.isFinite(x)))) throw new ShareLinkError(`view.fixed.${k}: ${JSON.stringify(x)} is neither a number nor a name`);
      fixed[k] = x;
    }
    view.fixed = fixed;
  }
  return view;
}

/** A spec that came from outside: the sweep engine's own checks, the base's, and the link's size limit. */
export function checkSharedSpec(v: unknown): SweepSpec {
  if (!isObject(v)) throw new ShareLinkError('spec: missing');
  if (!isObject(v.base)) throw new ShareLinkError('spec.base: must be an object');
  try {
    checkBase('spec.base', v.base, false);
    if (v.rules !== undefined) checkRules('spec.rules', v.rules);
  } catch (e) {
    throw new ShareLinkError((e as ScenarioSetError).message);
  }
  const spec = v as unknown as SweepSpec;
  if (spec.version !== 1) throw new ShareLinkError(`spec.version: ${JSON.stringify(spec.version)} is not a sweep spec version this page reads (1)`);
  if (!isObject(spec.sampling) || !['grid', 'random', 'lhs'].includes(spec.sampling.kind as string)) throw new ShareLinkError('spec.sampling.kind: not grid, random or lhs');
  let n: number;
  try {
    n = sweepSize(spec);
    if (spec.sampling.kind !== 'grid') {
      const s = spec.sampling;
      if (!Array.isArray(s.ranges) || s.ranges.some((r) => !isObject(r) || !isSweepInputName(r.name as string) || !(Number.isFinite(r.lo) && Number.isFinite(r.hi) && r.lo <= r.hi))) {
        throw new ShareLinkError('spec.sampling.ranges: each needs an input name and finite lo ≤ hi');
      }
      if (!Number.isInteger(s.count) || s.count < 1 || !Number.isInteger(s.seed)) throw new ShareLinkError('spec.sampling: count and seed must be whole numbers, count ≥ 1');
    }
  } catch (e) {
    if (e instanceof SweepSpecError) throw new ShareLinkError(`spec.${e.message}`);
    throw e;
  }
  if (!(n >= 1)) throw new ShareLinkError('spec: the sweep has no points');
  if (n > MAX_SHARED_POINTS) throw new ShareLinkError(`spec: ${n} points; a share link re-runs at most ${MAX_SHARED_POINTS}`);
  if (spec.timeout_ms !== undefined && !(Number.isFinite(spec.timeout_ms) && spec.timeout_ms > 0)) throw new ShareLinkError('spec.timeout_ms: not a positive number');
  return structuredClone(spec);
}

/** The state of a link's parameter, or a ShareLinkError saying why it cannot be used. */
export function decodeShareState(param: string): ExploreShare {
  if (!/^[A-Za-z0-9_-]+$/.test(param)) throw new ShareLinkError('the link\'s explorer state is not base64url text (was it cut or edited?)');
  let raw: unknown;
  try {
    raw = JSON.parse(fromBase64Url(param));
  } catch {
    throw new ShareLinkError('the link\'s explorer state could not be read (was it cut or edited?)');
  }
  if (!isObject(raw)) throw new ShareLinkError('the link\'s explorer state is not an object');
  if (raw.v !== SHARE_VERSION) {
    throw new ShareLinkError(typeof raw.v === 'number' && raw.v > SHARE_VERSION ? `the link is from a newer version (${raw.v}) of the explorer; this page reads version ${SHARE_VERSION}` : `v: ${JSON.stringify(raw.v)} is not a share-link version`);
  }
  return { v: SHARE_VERSION, spec: checkSharedSpec(raw.spec), view: checkView(raw.view) };
}
