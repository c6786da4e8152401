/**
 * What a report says about the model beside its charts: the model's id, label and caveat,
 * the SHA-256 of the plant's wasm as the page serves it (the exact binary that computed the
 * runs), and the app's version. Sweep specs are listed input by input.
 */
import { MODELS, isModelId } from '../../sim/models.ts';
import type { ReportModel } from '../../sim/report/reportHtml.ts';
import type { SweepSpec } from '../../sim/sweep/types.ts';
import pkg from '../../../package.json';

let wasmHash: Promise<string> | undefined;

export function wasmSha256(): Promise<string> {
  wasmHash ??= fetch(`${import.meta.env.BASE_URL}wasm/ebike.wasm`)
    .then((r) => (r.ok ? r.arrayBuffer() : Promise.reject(new Error(`HTTP ${r.status}`))))
    .then((b) => crypto.subtle.digest('SHA-256', b))
    .then((d) => [...new Uint8Array(d)].map((x) => x.toString(16).padStart(2, '0')).join(''))
    .catch((e: Error) => `unknown (the wasm could not be read: ${e.message})`);
  return wasmHash;
}

export async function reportModel(modelId: string): Promise<ReportModel> {
  const m = isModelId(modelId) ? MODELS[modelId] : undefined;
  return { id: modelId, label: m?.label ?? 'unknown model', caveat: m?.caveat ?? '', wasm_sha256: await wasmSha256(), app_version: pkg.version };
}

/** The spec as input rows: the base ride, then the sampling. */
export function specInputs(spec: SweepSpec): { section: string; rows: [string, string][] }[] {
  const b = spec.base;
  const base: [string, string][] = [];
  for (const k of ['scenario', 'route', 'model', 'preset', 'strategy'] as const) if (b[k] !== undefined) base.push([k, String(b[k])]);
  for (const [k, v] of Object.entries(b.settings ?? {})) base.push([k, String(v)]);
  const s = spec.sampling;
  const sampling: [string, string][] = [['kind', s.kind]];
  if (s.kind === 'grid') for (const a of s.axes) sampling.push([a.name, a.values.join(', ')]);
  else {
    sampling.push(['count', String(s.count)], ['seed', String(s.seed)]);
    for (const r of s.ranges) sampling.push([r.name, `uniform in [${r.lo}, ${r.hi}]`]);
    for (const a of s.fixed ?? []) sampling.push([a.name, a.values.join(', ')]);
  }
  if (spec.timeout_ms !== undefined) sampling.push(['timeout per run', `${spec.timeout_ms} ms`]);
  for (const [name, src] of Object.entries(spec.rules ?? {})) sampling.push([`rule ${name}`, src]);
  return [{ section: 'base ride', rows: base }, { section: 'sampling', rows: sampling }];
}
