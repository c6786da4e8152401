/**
 * The causality log cut into walkthrough steps, one per bond assignment: a step is the log
 * entry that put a bond's causal stroke, with the entries that follow from it without assigning
 * another bond (a storage forced into derivative causality, a conflict found there) attached.
 * Showing the first k steps shows exactly the strokes assigned so far.
 */
import type { Causality, CausalStep } from './causality.ts';

export interface WalkStep {
  /** The bond assigned in this step; undefined for a conflict logged before any assignment. */
  bond?: number;
  /** The element that receives the bond's effort (where the stroke is drawn). */
  strokeAt?: string;
  entries: CausalStep[];
  /** Storages this step forces into derivative causality. */
  derivative: string[];
}

const FOLLOW_UPS = new Set<CausalStep['step']>(['storage-derivative', 'conflict']);

export function walkthroughSteps(causality: Causality): WalkStep[] {
  const strokeAt = new Map(causality.bonds.map((b) => [b.number, b.strokeAt]));
  const steps: WalkStep[] = [];
  for (const entry of causality.log) {
    const last = steps[steps.length - 1];
    if (FOLLOW_UPS.has(entry.step) && last) {
      last.entries.push(entry);
      if (entry.step === 'storage-derivative') last.derivative.push(entry.element);
      continue;
    }
    if (entry.step === 'conflict') {
      steps.push({ entries: [entry], derivative: [] });
      continue;
    }
    steps.push({ bond: entry.bond, strokeAt: strokeAt.get(entry.bond), entries: [entry], derivative: [] });
  }
  return steps;
}

/** What the first `count` steps have shown: the stroked bonds and the derivative storages. */
export function shownAfter(steps: WalkStep[], count: number): { bonds: Set<number>; derivative: Set<string> } {
  const bonds = new Set<number>();
  const derivative = new Set<string>();
  for (const s of steps.slice(0, count)) {
    if (s.bond !== undefined) bonds.add(s.bond);
    for (const d of s.derivative) derivative.add(d);
  }
  return { bonds, derivative };
}
