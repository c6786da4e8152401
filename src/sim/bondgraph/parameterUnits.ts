/**
 * The unit of an element's parameter, from the energy domains of its bonds. Graph files carry
 * numbers only, so the unit is known where the domain of each bond is known: for the plant's
 * graphs (PLANT_BOND_DOMAIN); elsewhere it is undefined and the view says so.
 */
import { DOMAIN_UNITS, type Domain } from './plantBonds.ts';
import type { BondElement, BondGraph } from './types.ts';

const INERTANCE: Record<Domain, string> = { rotation: 'kg·m²', translation: 'kg', electrical: 'H' };
const CAPACITANCE: Record<Domain, string> = { rotation: 'rad/(N·m)', translation: 'm/N', electrical: 'F' };
const RESISTANCE: Record<Domain, string> = { rotation: 'N·m·s/rad', translation: 'N·s/m', electrical: 'Ω' };

/** TF modulus n = f_out/f_in, keyed "in→out". */
const TF_MODULUS: Record<string, string> = {
  'rotation→translation': 'm',
  'translation→rotation': '1/m',
  'rotation→rotation': '1',
  'translation→translation': '1',
  'electrical→electrical': '1',
};
/** GY modulus r = e_out/f_in. */
const GY_MODULUS: Record<string, string> = {
  'electrical→rotation': 'N·m/A',
  'rotation→electrical': 'V·s/rad',
  'electrical→translation': 'N/A',
  'translation→electrical': 'V·s/m',
};

export function parameterUnit(graph: BondGraph, el: BondElement, domainOf: (bond: number) => Domain | undefined): string | undefined {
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
