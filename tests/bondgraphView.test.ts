/**
 * The pure helpers behind the bond-graph view, against independent expectations: the graph
 * files, the causality log, the C plant's own bond outputs (its junction equations must hold in
 * each graph's sign convention after the mapping), and the plant's energy balance.
 */
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { describe, expect, it } from 'vitest';
import {
  addBond,
  addElement,
  docFromGraph,
  docToJson,
  EditError,
  removeBond,
  removeElement,
  reverseBond,
  setParameter,
  toEditable,
} from '../src/sim/bondgraph/editableGraph.ts';
import { equationText, type Equation, type Expr } from '../src/sim/bondgraph/equationTerms.ts';
import { assignCausality, deriveStateSpace, parseBondGraph, type BondGraph } from '../src/sim/bondgraph/index.ts';
import { causalEquations, elementLaw } from '../src/sim/bondgraph/laws.ts';
import { bondGeometry, causalStroke, elementBox, exitPoint, parallelOffsets } from '../src/sim/bondgraph/layout.ts';
import { LEDGER_BY_PLANT_BOND, ledgerBars } from '../src/sim/bondgraph/ledger.ts';
import { DIMENSIONLESS, parameterUnit, parameterUnitNote } from '../src/sim/bondgraph/parameterUnits.ts';
import { bondValues, mapToPlant, PLANT_BOND_DOMAIN, PLANT_BONDS } from '../src/sim/bondgraph/plantBonds.ts';
import { stateEquationRows } from '../src/sim/bondgraph/stateRows.ts';
import { elementGlyph, parameterSymbols } from '../src/sim/bondgraph/symbols.ts';
import { analyseForView } from '../src/sim/bondgraph/viewAnalysis.ts';
import { shownAfter, walkthroughSteps } from '../src/sim/bondgraph/walkthrough.ts';
import { hasRideState } from '../src/ui/bondgraph/liveOverlay.ts';
import { loadLibraryRoute } from '../src/sim/node/routeFiles.ts';
import { outputId, Plant, settingInfo, type OutputName, type SettingName } from '../src/sim/plant.ts';
import { OUTPUTS } from '../src/sim/plantLayout.generated.ts';
import { core } from './helpers.ts';

const root = fileURLToPath(new URL('..', import.meta.url));
const text = (id: string) => readFileSync(`${root}public/bondgraphs/${id}.json`, 'utf8');
const raw = (id: string) => JSON.parse(text(id)) as { bonds: { number: number; from: string; to: string }[]; elements: { id: string; label?: string }[] };
const load = (id: string): BondGraph => parseBondGraph(text(id), `${id}.json`);
const fig415 = load('fig4-15');
const SHIPPED = ['fig4-15', 'fig4-16', 'fig4-11', 'fig4-3'];

/** The plant mid-descent on scenario 3's road, in the given drive mode: its output vector. */
function plantOutputs(mode: number, t_s: number): Float64Array {
  const plant = new Plant(core, { rider_weight_n: 700, gear_ratio: 1.4, drive_mode: mode });
  const road = loadLibraryRoute('thesis-s3').grade;
  plant.setGradeTable(road.distance_m, road.angle_rad);
  plant.reset();
  plant.advanceAdaptive(t_s);
  const out = Float64Array.from(OUTPUTS, (name) => plant.read(name));
  plant.destroy();
  return out;
}
const read = (o: Float64Array, name: string) => o[outputId(name as OutputName)];

/** Evaluates an expression; undefined if it names anything env lacks (derivatives, states). */
function evaluate(x: Expr, env: Map<string, number>): number | undefined {
  switch (x.kind) {
    case 'id':
      return x.dot ? undefined : env.get(`${x.base}${x.sub ?? ''}`);
    case 'num':
      return x.value;
    case 'sum': {
      const v = x.terms.map((t) => evaluate(t.expr, env));
      return v.some((a) => a === undefined) ? undefined : v.reduce((s: number, a, i) => s + x.terms[i].sign * a!, 0);
    }
    case 'prod': {
      const v = x.factors.map((f) => evaluate(f, env));
      return v.some((a) => a === undefined) ? undefined : v.reduce((s: number, a) => s * a!, 1);
    }
    case 'frac': {
      const a = evaluate(x.num, env);
      const b = evaluate(x.den, env);
      return a === undefined || b === undefined ? undefined : a / b;
    }
    case 'sumOver':
      return undefined;
  }
}

/** Every side of the equation evaluated; checks they agree to `tol` relative to the largest term. */
function expectHolds(e: Equation, env: Map<string, number>, scale: number): boolean {
  const sides = [e.lhs, e.rhs, ...(e.more ?? [])].map((x) => evaluate(x, env));
  if (sides.some((v) => v === undefined)) return false;
  for (const v of sides.slice(1)) expect(Math.abs(v! - sides[0]!), equationText(e)).toBeLessThanOrEqual(1e-9 * scale);
  return true;
}

describe('walkthrough steps', () => {
  for (const id of SHIPPED) {
    it(`${id}: one step per bond assignment, derivative storages attached, ending in the full causality`, () => {
      const g = load(id);
      const c = assignCausality(g);
      const steps = walkthroughSteps(c);
      const assignments = c.log.filter((s) => s.step !== 'storage-derivative' && s.step !== 'conflict');
      expect(steps.length).toBe(assignments.length);
      expect(steps.map((s) => s.bond)).toEqual(assignments.map((s) => s.bond));
      expect(new Set(steps.map((s) => s.bond)).size).toBe(g.bonds.length);
      for (let k = 0; k <= steps.length; k++) expect(shownAfter(steps, k).bonds.size).toBe(k);
      const end = shownAfter(steps, steps.length);
      expect([...end.derivative].sort()).toEqual([...c.derivativeCausality].sort());
      for (const s of steps) expect(s.strokeAt).toBe(c.bonds.find((b) => b.number === s.bond)!.strokeAt);
    });
  }

  it('figure 4.15: I7 and I11 are marked derivative at the steps that reach them (§4.4)', () => {
    const steps = walkthroughSteps(assignCausality(fig415));
    const marking = steps.filter((s) => s.derivative.length).map((s) => [s.bond, s.derivative]);
    expect(marking).toEqual([[7, ['I7']], [11, ['I11']]]);
  });
});

describe('before the ride has state', () => {
  it('the plant at rest burns V²/Re in R:Re at time 0, a state no ride has; one step later the ride has state', () => {
    const plant = new Plant(core, { rider_weight_n: 700, gear_ratio: 1.4, drive_mode: 0 });
    plant.reset();
    const rest = Float64Array.from(OUTPUTS, (name) => plant.read(name));
    // The 124.5 W issue 12 saw: e15·f15 = Re·i² with i = V/Re at standstill.
    const p15 = read(rest, 'e15') * read(rest, 'f15');
    expect(p15).toBeCloseTo(read(rest, 'voltage_v') ** 2 / fig415.elements.find((e) => e.id === 'R15')!.parameters.resistance, 6);
    expect(p15).toBeGreaterThan(100);
    expect(read(rest, 'time_s')).toBe(0);
    expect(hasRideState(rest)).toBe(false);
    plant.advanceAdaptive(0.1);
    const moved = Float64Array.from(OUTPUTS, (name) => plant.read(name));
    plant.destroy();
    expect(hasRideState(moved)).toBe(true);
  });
});

describe('drawing geometry', () => {
  it('bonds run between glyph borders, half-arrow at the "to" end, causal stroke across the right end', () => {
    for (const id of SHIPPED) {
      const g = load(id);
      const c = assignCausality(g);
      const box = new Map(g.elements.map((e) => [e.id, elementBox(e, elementGlyph(e))]));
      for (const b of g.bonds) {
        const from = box.get(b.from)!;
        const to = box.get(b.to)!;
        const geo = bondGeometry(from, to);
        const dist = (p: { x: number; y: number }, q: { x: number; y: number }) => Math.hypot(p.x - q.x, p.y - q.y);
        expect(dist(geo.end, to.center)).toBeLessThan(dist(geo.start, to.center));
        expect(dist(geo.harpoon[0], geo.end)).toBe(0);
        // The barb points back along the bond, to one side.
        const back = { x: geo.harpoon[1].x - geo.end.x, y: geo.harpoon[1].y - geo.end.y };
        expect(back.x * geo.dir.x + back.y * geo.dir.y).toBeLessThan(0);
        expect(Math.abs(back.x * geo.normal.x + back.y * geo.normal.y)).toBeGreaterThan(0);
        const at = c.bonds.find((x) => x.number === b.number)!.strokeAt;
        const [p, q] = causalStroke(geo, at === b.to);
        const mid = { x: (p.x + q.x) / 2, y: (p.y + q.y) / 2 };
        expect(dist(mid, at === b.to ? geo.end : geo.start)).toBeLessThan(1e-9);
        expect(Math.abs((q.x - p.x) * geo.dir.x + (q.y - p.y) * geo.dir.y)).toBeLessThan(1e-9);
        // The stroke's end is outside both glyphs: nothing of the bond is hidden under a box.
        for (const end of [geo.start, geo.end]) {
          for (const bx of [from, to]) {
            expect(Math.abs(end.x - bx.center.x) > bx.halfWidth_px || Math.abs(end.y - bx.center.y) > bx.halfHeight_px).toBe(true);
          }
        }
      }
    }
  });

  it('exit points lie on the box border; parallel bonds are spread apart', () => {
    const box = { center: { x: 0, y: 0 }, halfWidth_px: 20, halfHeight_px: 10 };
    expect(exitPoint(box, { x: 100, y: 0 })).toEqual({ x: 20, y: 0 });
    expect(exitPoint(box, { x: 0, y: -100 })).toEqual({ x: 0, y: -10 });
    const p = exitPoint(box, { x: 100, y: 100 });
    expect(p.y).toBeCloseTo(10, 12);
    const offsets = parallelOffsets([{ number: 1, from: 'A', to: 'B' }, { number: 2, from: 'A', to: 'B' }, { number: 3, from: 'B', to: 'C' }]);
    expect(offsets.get(3)).toBe(0);
    expect(offsets.get(1)).toBe(-(offsets.get(2) ?? 0));
    expect(offsets.get(1)).not.toBe(0);
  });
});

describe('mapping graph bonds to the plant', () => {
  it('the plant outputs e_k, f_k for every bond of figure 4.15', () => {
    expect([...PLANT_BONDS].sort((a, b) => a - b)).toEqual(fig415.bonds.map((b) => b.number).sort((a, b) => a - b));
  });

  it('figure 4.15 is the plant; 4.16 is too, with power reversed exactly where its half-arrows are', () => {
    const m15 = mapToPlant(fig415, fig415);
    expect(m15.live).toBe(true);
    if (!m15.live) return;
    expect(m15.reversed).toEqual([]);
    for (const s of m15.signs.values()) expect(s).toEqual({ effort: 1, flow: 1 });
    const m16 = mapToPlant(load('fig4-16'), fig415);
    expect(m16.live).toBe(true);
    if (!m16.live) return;
    const dir15 = new Map(raw('fig4-15').bonds.map((b) => [b.number, b.from]));
    const flipped = raw('fig4-16').bonds.filter((b) => dir15.get(b.number) !== b.from).map((b) => b.number);
    expect(m16.reversed).toEqual(flipped.sort((a, b) => a - b));
    for (const [k, s] of m16.signs) expect(s.effort * s.flow, `bond ${k}`).toBe(flipped.includes(k) ? -1 : 1);
    // fig4-16's notes: the battery voltage e16 = q16/Cb is the same, f16 becomes the charging current.
    expect(m16.signs.get(16)).toEqual({ effort: 1, flow: -1 });
  });

  it('graphs that are not the plant are not live, with the reason', () => {
    for (const id of ['fig4-11', 'fig4-3']) {
      const m = mapToPlant(load(id), fig415);
      expect(m.live).toBe(false);
      if (!m.live) expect(m.reason).toMatch(/element|bond/);
    }
    const doc = docFromGraph(fig415);
    const noBond = analyseForView(removeBond(doc, 15), 'x', fig415);
    expect(noBond.mapping).toBeUndefined();
    expect(noBond.problem?.subject).toBe('R15');
    // A reversed transformer is a different transformer (its modulus inverts): not the plant.
    const tf = mapToPlant(parseBondGraph(reverseBond(reverseBond(doc, 5), 6), 'x'), fig415);
    expect(tf.live).toBe(false);
    // A changed value keeps the structure: still live (the plant's own settings give the numbers).
    expect(mapToPlant(parseBondGraph(setParameter(doc, 'R15', 'resistance', 5), 'x'), fig415).live).toBe(true);
  });

  // 300 s into scenario 3 the road is still flat; at 1500 s the bike is on its 2 % descent (2–5 mi).
  for (const [mode, t_s, label] of [[0, 300, 'battery mode on the flat'], [1, 1500, 'regeneration downhill']] as const) {
    it(`with the C plant's outputs (${label}), every junction and two-port law holds in each graph's own convention`, () => {
      const out = plantOutputs(mode, t_s);
      expect(Math.sign(read(out, 'grade_rad'))).toBe(mode === 1 ? -1 : 0);
      // A clamped current (battery mode, motor faster than the battery can drive) is the controller
      // acting, which the graph does not contain; these states have none.
      expect(read(out, 'current_clamped')).toBe(0);
      for (const id of ['fig4-15', 'fig4-16']) {
        const g = load(id);
        const m = mapToPlant(g, fig415);
        if (!m.live) throw new Error(m.reason);
        const env = new Map<string, number>();
        const values = bondValues(out, m.signs);
        for (const v of values) {
          env.set(`e${v.bond}`, v.effort);
          env.set(`f${v.bond}`, v.flow);
          env.set(`u${v.bond}`, v.effort);
          expect(v.power_w).toBeCloseTo(v.effort * v.flow, 12);
        }
        const scale = Math.max(...values.map((v) => Math.abs(v.effort) + Math.abs(v.flow)));
        const symbols = parameterSymbols(g);
        let checked = 0;
        for (const el of g.elements) {
          if (el.type === 'I' || el.type === 'C') continue; // their laws need states and derivatives
          for (const e of elementLaw(g, el, symbols, true)) if (expectHolds(e, env, scale)) checked++;
        }
        expect(checked).toBeGreaterThanOrEqual(14);
        // Battery bond: power V·i from the plant's own voltage and current, sign per the half-arrow.
        const vi = read(out, 'voltage_v') * read(out, 'current_a');
        const p16 = values.find((v) => v.bond === 16)!.power_w;
        expect(p16).toBeCloseTo((id === 'fig4-15' ? 1 : -1) * vi, 9);
        expect(Math.sign(p16)).toBe((mode === 1 ? -1 : 1) * (id === 'fig4-15' ? 1 : -1));
      }
    });
  }
});

describe('laws and equations', () => {
  it('the causal equations hold with the plant’s bond values and the graph’s parameter values', () => {
    const out = plantOutputs(1, 1500);
    const m = mapToPlant(fig415, fig415);
    if (!m.live) throw new Error(m.reason);
    const symbols = parameterSymbols(fig415);
    const env = new Map<string, number>();
    for (const v of bondValues(out, m.signs)) {
      env.set(`e${v.bond}`, v.effort);
      env.set(`f${v.bond}`, v.flow);
      env.set(`u${v.bond}`, v.effort);
    }
    for (const el of fig415.elements) {
      const s = symbols.get(el.id);
      const value = el.parameters.inertance ?? el.parameters.capacitance ?? el.parameters.resistance ?? el.parameters.modulus;
      if (s && value !== undefined) env.set(`${s.base}${s.sub ?? ''}`, value);
    }
    const eqs = causalEquations(fig415, assignCausality(fig415), symbols);
    let checked = 0;
    for (const { equations } of eqs) for (const e of equations) if (expectHolds(e, env, 200)) checked++;
    expect(checked).toBeGreaterThanOrEqual(20);
    // In causal form each storage in derivative causality gives its effort, as §4.4 writes e7 = m·df7/dt.
    const i7 = eqs.find((x) => x.element === 'I7')!.equations.map(equationText);
    expect(i7).toEqual(['e7 = m·df7/dt']);
  });

  it('state equation rows are A·x + B·u', () => {
    for (const id of SHIPPED) {
      const g = load(id);
      const ss = deriveStateSpace(g, assignCausality(g));
      const env = new Map<string, number>();
      ss.states.forEach((s, i) => env.set(s, i + 1.5));
      ss.inputs.forEach((u, j) => env.set(u, 0.25 * (j + 1)));
      stateEquationRows(ss).forEach((row, i) => {
        const expected = ss.A[i].reduce((t, a, j) => t + a * (j + 1.5), 0) + ss.B[i].reduce((t, b, j) => t + b * 0.25 * (j + 1), 0);
        expect(evaluate(row.rhs, env)).toBeCloseTo(expected, 12);
        expect(row.lhs).toEqual({ kind: 'id', base: ss.states[i][0], sub: ss.states[i].slice(1), dot: true });
      });
    }
  });

  it('parameter symbols come from the labels where they name one, and are unique', () => {
    for (const id of SHIPPED) {
      const g = load(id);
      const symbols = parameterSymbols(g);
      const texts = [...symbols.values()].map((s) => `${s.base}_${s.sub ?? ''}`);
      expect(new Set(texts).size).toBe(texts.length);
      for (const [elId, s] of symbols) {
        const label = raw(id).elements.find((e) => e.id === elId)!.label ?? '';
        if (s.sub === undefined) expect(label).toContain(s.base);
      }
    }
    const hostile = { ...fig415, elements: fig415.elements.map((e) => (e.id === 'R15' ? { ...e, label: '<img src=x onerror=alert(1)>' } : e)) };
    expect(parameterSymbols(hostile).get('R15')).toEqual({ base: 'R', sub: '15' });
    expect(elementGlyph(hostile.elements.find((e) => e.id === 'R15')!)).toBe('R');
  });

  it('parameter units follow the bond domains and agree with the plant settings’ units', () => {
    const units = new Map(fig415.elements.map((e) => [e.id, parameterUnit(fig415, e, (k) => PLANT_BOND_DOMAIN[k])]));
    const setting: Record<string, SettingName> = {
      I3: 'jr_kgm2',
      I11: 'jf_kgm2',
      R15: 're_ohm',
      C16: 'cb_f',
      TF_r: 'wheel_radius_m',
      GY_alpha: 'alpha_nm_per_a',
      MTF_g: 'gear_ratio',
    };
    // The settings table writes a dimensionless unit as "1"; the inspector shows none (issue 12).
    for (const [id, name] of Object.entries(setting)) expect(units.get(id), id).toBe(settingInfo(name).unit === '1' ? DIMENSIONLESS : settingInfo(name).unit);
    expect(units.get('MTF_g')).toBe('');
    expect(units.get('I7')).toBe('kg');
    // For the thesis plant I7 holds the weight in N (Appendix B.2: M = 1094.92 = (40.257 kg + 71.36 kg)·9.81).
    const i7 = fig415.elements.find((e) => e.id === 'I7')!;
    expect(parameterUnit(fig415, i7, (k) => PLANT_BOND_DOMAIN[k], { thesisPlant: true })).toBe('N');
    expect(parameterUnitNote(i7, { thesisPlant: true })).toContain(`${((40.257 * 9.81 + 700) / 9.81).toFixed(2)} kg`);
    expect(parameterUnitNote(i7)).toBeUndefined();
    expect(parameterUnit(fig415, fig415.elements.find((e) => e.id === 'I3')!, (k) => PLANT_BOND_DOMAIN[k], { thesisPlant: true })).toBe('kg·m²');
    expect(units.get('TF_inv_r')).toBe('1/m');
    expect(parameterUnit(load('fig4-11'), load('fig4-11').elements[2], () => undefined)).toBeUndefined();
  });
});

describe('energy ledger', () => {
  it('sources and sinks balance as the plant’s ledger does, and regeneration appears as a sink', () => {
    const out = plantOutputs(1, 3000);
    const bars = ledgerBars(out);
    const gross = read(out, 'battery_out_j') + read(out, 'battery_in_j') + read(out, 'pedal_work_j');
    expect(Math.abs(bars.sources_j - bars.sinks_j)).toBeLessThanOrEqual(read(out, 'energy_balance_rel_error') * gross * (1 + 1e-9) + 1e-9);
    expect(bars.sinks.find((p) => p.key === 'battery_in_j')!.value_j).toBe(read(out, 'battery_in_j'));
    expect(read(out, 'battery_in_j')).toBeGreaterThan(0);
    expect(bars.sources.find((p) => p.key === 'battery_out_j')!.value_j).toBe(read(out, 'battery_out_j'));
    for (const p of [...bars.sources, ...bars.sinks]) expect(p.value_j).toBeGreaterThanOrEqual(0);
  });

  it('every one-port of figure 4.15 has a ledger entry that the plant outputs; two-ports and junctions none', () => {
    for (const el of fig415.elements) {
      const bonds = fig415.bonds.filter((b) => b.from === el.id || b.to === el.id);
      const entry = bonds.length === 1 ? LEDGER_BY_PLANT_BOND[bonds[0].number] : undefined;
      if (['Se', 'I', 'C', 'R'].includes(el.type)) {
        expect(entry, el.id).toBeDefined();
        for (const key of entry!.entries) expect(OUTPUTS).toContain(key);
      } else {
        expect(entry, el.id).toBeUndefined();
      }
    }
  });
});

describe('the editable document', () => {
  it('exports the graph file format: figure 4.15 exported and parsed again is the same graph', () => {
    for (const id of SHIPPED) {
      const g = load(id);
      expect(parseBondGraph(docToJson(docFromGraph(g)), `${id}.json`)).toEqual(g);
      expect(toEditable(JSON.parse(docToJson(docFromGraph(g))))).toEqual(docFromGraph(g));
    }
  });

  it('edits keep the document well typed and never mutate the original', () => {
    const doc = docFromGraph(fig415);
    const before = docToJson(doc);
    const noR = removeElement(doc, 'R15');
    expect(noR.bonds.some((b) => b.number === 15)).toBe(false);
    expect(noR.elements.some((e) => e.id === 'R15')).toBe(false);
    const no16 = removeBond(doc, 16);
    expect(no16.outputs).toEqual(['f1', 'f7']);
    expect(() => addElement(doc, { id: 'R15', type: 'R', parameters: { resistance: 1 }, position: { x: 0, y: 0 } })).toThrow(EditError);
    expect(() => addBond(doc, { number: 3, from: 'Se1', to: 'J_rear' })).toThrow(/already a bond 3/);
    expect(() => addBond(doc, { number: 30, from: 'Se1', to: 'nobody' })).toThrow(/no element nobody/);
    expect(addElement(doc, { id: 'R17', type: 'R', parameters: {}, position: { x: 0, y: 0 } }).elements.at(-1)!.parameters).toEqual({ resistance: 1 });
    expect(docToJson(doc)).toBe(before);
    expect(toEditable({ elements: [{ id: 'A', type: 'Q', position: { x: 0, y: 0 } }], bonds: [] })).toBeUndefined();
    expect(toEditable('nonsense')).toBeUndefined();
  });

  it('removing bond 15 is reported by the parser naming R15; removing R15 too re-runs causality without Re', () => {
    const doc = docFromGraph(fig415);
    const broken = analyseForView(removeBond(doc, 15), 'edited', fig415);
    expect(broken.problem).toMatchObject({ kind: 'parse', subject: 'R15' });
    expect(broken.causality).toBeUndefined();
    const fixed = analyseForView(removeElement(doc, 'R15'), 'edited', fig415);
    expect(fixed.problem?.kind).not.toBe('parse');
    // Without Re the battery voltage is tied to α·ω through the junction: C16 is no longer independent.
    expect(fixed.causality?.derivativeCausality).toContain('C16');
    expect(fixed.mapping?.live).toBe(false);
  });
});
