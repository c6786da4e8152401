/**
 * The unit of an element's parameter, from the energy domains of its bonds. Graph files carry
 * numbers only, so the unit is known where the domain of each bond is known: for the plant's
 * graphs (PLANT_BOND_DOMAIN); elsewhere it is undefined and the view says so.
 *
 * Two honesty rules (issue 12): a dimensionless parameter (a gear ratio, a TF between two bonds of
 * one domain) has the unit '' — not "1", which reads as a unit — and undefined stays "not known".
 * And the thesis plant's I7 holds the bike-and-rider *weight* in N where the bond graph needs a
 * mass (Appendix B.2 writes M = 1094.92 N into bt = 1 + M·r²/Jr + Jf/Jr; docs/model.md,
 * model-notes): shown as kg it would claim a 1095 kg bike, so for the thesis plant it is shown as
 * what it is, a weight in N, with the mass it stands for.
 */
import { DOMAIN_UNITS, type Domain } from './plantBonds.ts';
import type { BondElement, BondGraph } from './types.ts';

const INERTANCE: Record<Domain, string> = { rotation: 'kg·m²', translation: 'kg', electrical: 'H' };
const CAPACITANCE: Record<Domain, string> = { rotation: 'rad/(N·m)', translation: 'm/N', electrical: 'F' };
const RESISTANCE: Record<Domain, string> = { rotation: 'N·m·s/rad', translation: 'N·s/m', electrical: 'Ω' };

/** The unit of a dimensionless quantity: none (distinct from undefined, "unknown"). */
export const DIMENSIONLESS = '';

/** Standard gravity, m/s², the factor between the thesis's weight and the mass it stands for. */
const G_MPS2 = 9.81;

/** Thesis-plant parameters that hold a weight in N where the bond graph's law needs a mass. */
const THESIS_WEIGHT_AS_MASS: ReadonlySet<string> = new Set(['I7']);

/** TF modulus n = f_out/f_in, keyed "in→out". */
const TF_MODULUS: Record<string, string> = {
  'rotation→translation': 'm',
  'translation→rotation': '1/m',
  'rotation→rotation': DIMENSIONLESS,
  'translation→translation': DIMENSIONLESS,
  'electrical→electrical': DIMENSIONLESS,
};
/** GY modulus r = e_out/f_in. */
const GY_MODULUS: Record<string, string> = {
  'electrical→rotation': 'N·m/A',
  'rotation→electrical': 'V·s/rad',
  'electrical→translation': 'N/A',
  'translation→electrical': 'V·s/m',
};

export interface UnitOptions {
  /** The graph is the thesis plant's (figure 4.15/4.16 live on a thesis ride), whose I7 is a weight. */
  thesisPlant?: boolean;
}

export function parameterUnit(graph: BondGraph, el: BondElement, domainOf: (bond: number) => Domain | undefined, opt: UnitOptions = {}): string | undefined {
  if (opt.thesisPlant && THESIS_WEIGHT_AS_MASS.has(el.id)) return 'N';
  const list = graph.bonds.filter((b) => b.from === el.id || b.to === el.id);
  const one = list.length === 1 ? domainOf(list[0].number) : undefined;
  switch (el.type) {
    case 'I':
      return one && INERTANCE[one];
    case 'C':
      return one && CAPACITANCE[one];
    case 'R':
      return one && RESISTANCE[one];
    case 'Se':
    case 'MSe':
      return one && DOMAIN_UNITS[one].effort;
    case 'Sf':
      return one && DOMAIN_UNITS[one].flow;
    case 'TF':
    case 'MTF':
    case 'GY': {
      const a = list.find((b) => b.to === el.id);
      const o = list.find((b) => b.from === el.id);
      const da = a && domainOf(a.number);
      const dout = o && domainOf(o.number);
      if (!da || !dout) return undefined;
      return (el.type === 'GY' ? GY_MODULUS : TF_MODULUS)[`${da}→${dout}`];
    }
    default:
      return undefined;
  }
}

/** Why a parameter's unit is not the one its law implies, for the inspector; undefined when it is. */
export function parameterUnitNote(el: BondElement, opt: UnitOptions = {}): string | undefined {
  if (!opt.thesisPlant || !THESIS_WEIGHT_AS_MASS.has(el.id) || el.type !== 'I') return undefined;
  const w = el.parameters.inertance;
  return (
    `A weight, not a mass: the thesis (Appendix B.2) puts the bike and rider's weight ${w} N where the inertance needs a mass ` +
    `(which would be ${(w / G_MPS2).toFixed(2)} kg), and the thesis plant keeps it so, to reproduce the thesis (docs/model.md).`
  );
}
