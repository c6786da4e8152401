/**
 * Short names for drawing and typesetting a graph: the glyph an element is drawn with ("I:Jr",
 * "TF:r", "1") and the symbol its parameter is written with in equations ("Jr", "α", or "R₁₅").
 * The thesis names its parameters in the figure labels ("I:Jr", "GY α: …"), so the symbol is taken
 * from the start of the label when it looks like one; otherwise, or when two elements would share a
 * symbol, it falls back to the type letter with the bond number or element id as subscript. Labels
 * are free text from a file: the result is only ever used as text, never as markup.
 */
import type { BondElement, BondGraph } from './types.ts';

export interface MathSymbol {
  base: string;
  sub?: string;
}

/** "I:Jr …", "R:Re …", "TF r: …", "GY α: …", "MTF g: …": a type, then a short identifier. */
const LABEL_SYMBOL = /^(?:I|C|R|TF|MTF|GY)(?:\s*:\s*|\s+)([A-Za-zα-ωΑ-Ω][A-Za-z0-9α-ωΑ-Ω]{0,3})(?=$|[\s:,;(])/u;

/** Looser, for the drawn glyph only: "TF 1/r: …" → "1/r", "SE2: −Tfr …" → "−Tfr". */
const LABEL_GLYPH = /^(?:SE\d*|Se|Sf|MSe|I|C|R|TF|MTF|GY)(?:\s*:\s*|\s+)([^\s:,;()]{1,4})(?=$|[\s:,;(])/u;

const PARAMETRIC = new Set(['I', 'C', 'R', 'TF', 'MTF', 'GY']);

function labelSymbol(e: BondElement): string | undefined {
  if (!PARAMETRIC.has(e.type) || !e.label) return undefined;
  const m = LABEL_SYMBOL.exec(e.label);
  return m ? m[1] : undefined;
}

/** The lowest bond number at each element, for one-port subscripts (I on bond 3 → I₃); one pass. */
function firstBonds(graph: BondGraph): Map<string, number> {
  const out = new Map<string, number>();
  for (const b of graph.bonds) {
    for (const end of [b.from, b.to]) {
      const k = out.get(end);
      if (k === undefined || b.number < k) out.set(end, b.number);
    }
  }
  return out;
}

/** Parameter symbol of every element that has a parameter (I, C, R, TF, MTF, GY). */
export function parameterSymbols(graph: BondGraph): Map<string, MathSymbol> {
  const fromLabels = new Map<string, string>();
  const count = new Map<string, number>();
  for (const e of graph.elements) {
    const s = labelSymbol(e);
    if (s === undefined) continue;
    fromLabels.set(e.id, s);
    count.set(s, (count.get(s) ?? 0) + 1);
  }
  const out = new Map<string, MathSymbol>();
  const first = firstBonds(graph);
  for (const e of graph.elements) {
    if (!PARAMETRIC.has(e.type)) continue;
    const s = fromLabels.get(e.id);
    if (s !== undefined && count.get(s) === 1) {
      out.set(e.id, { base: s });
      continue;
    }
    if (e.type === 'TF' || e.type === 'MTF') out.set(e.id, { base: 'n', sub: e.id });
    else if (e.type === 'GY') out.set(e.id, { base: 'r', sub: e.id });
    else {
      const k = first.get(e.id);
      out.set(e.id, { base: e.type, sub: k === undefined ? e.id : String(k) });
    }
  }
  return out;
}

/** The text an element is drawn with: "1", "0", "Se", "I:Jr", "GY:α" (the thesis's figure style). */
export function elementGlyph(e: BondElement): string {
  if (e.type === '0' || e.type === '1') return e.type;
  const m = e.label ? LABEL_GLYPH.exec(e.label) : null;
  return m ? `${e.type}:${m[1]}` : e.type;
}

/** What an element type is called, for the inspector. */
export const TYPE_NAMES: Record<BondElement['type'], string> = {
  Se: 'effort source',
  Sf: 'flow source',
  MSe: 'modulated effort source',
  I: 'inertia (stores kinetic energy)',
  C: 'capacitance (stores potential energy)',
  R: 'resistor (dissipates)',
  TF: 'transformer',
  MTF: 'modulated transformer',
  GY: 'gyrator',
  '0': '0-junction (common effort)',
  '1': '1-junction (common flow)',
};
