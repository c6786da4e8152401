/**
 * parseBondGraph: checks a graph file's structure before anything uses it — element types,
 * unique ids and bond numbers, bonds that end on known elements, and the number of bonds each
 * element type allows — so that causality assignment and derivation can assume a well-formed
 * graph. Every problem is a BondGraphError naming the element or bond; nothing else is thrown.
 * The size limits (limits.ts) are checked first, before any per-element work, so a huge file is
 * refused in time proportional to reading it. Everything here is O(elements + bonds) with maps,
 * plus O(bonds) per element that has a law (the names it may read).
 *
 * The simulation fields (law, lawOf, source, simulation: docs/bondgraph.md, "Simulation") are
 * checked here too, so a law that does not parse is refused on import, with the element named.
 */
import { BondGraphError } from './errors.ts';
import { RuleError } from '../rules/index.ts';
import { BOND_GRAPH_LIMITS, checkDocumentCounts, checkElementSizes, checkJsonSize, overLimit, shortText } from './limits.ts';
import { lawContext, parseLaw } from './simulate/lawNames.ts';
import { SIMULATION_LIMITS } from './simulate/limits.ts';
import {
  ELEMENT_TYPES,
  SOURCE_KINDS,
  SOURCES,
  JUNCTIONS,
  ONE_PORTS,
  REQUIRED_PARAMETER,
  TWO_PORTS,
  type Bond,
  type BondElement,
  type BondGraph,
  type ElementType,
  type SimulationSpec,
  type SourceSignal,
} from './types.ts';

function isObject(v: unknown): v is Record<string, unknown> {
  return typeof v === 'object' && v !== null && !Array.isArray(v);
}

function finite(v: unknown): v is number {
  return typeof v === 'number' && Number.isFinite(v);
}

function parseElement(raw: unknown, k: number, where: string): BondElement {
  if (!isObject(raw)) throw new BondGraphError(`${where}: elements[${k}] must be an object`);
  const id = raw.id;
  if (typeof id !== 'string' || id.length === 0) {
    throw new BondGraphError(`${where}: elements[${k}] needs a non-empty string "id"`);
  }
  checkElementSizes({ id, label: raw.label, parameters: raw.parameters }, k, where);
  const type = raw.type;
  if (typeof type !== 'string' || !ELEMENT_TYPES.includes(type as ElementType)) {
    throw new BondGraphError(
      `${where}: element ${id} has unknown type ${JSON.stringify(typeof type === 'string' ? shortText(type) : type)} (known: ${ELEMENT_TYPES.join(', ')})`,
      id,
    );
  }
  const parameters: Record<string, number> = {};
  if (raw.parameters !== undefined) {
    if (!isObject(raw.parameters)) throw new BondGraphError(`${where}: element ${id}: "parameters" must be an object`, id);
    for (const [key, value] of Object.entries(raw.parameters)) {
      if (!finite(value)) {
        throw new BondGraphError(`${where}: element ${id}: parameter "${key}" must be a finite number`, id);
      }
      parameters[key] = value;
    }
  }
  const need = REQUIRED_PARAMETER[type as ElementType];
  if (need !== undefined) {
    const value = parameters[need];
    if (value === undefined) throw new BondGraphError(`${where}: element ${id} (${type}) needs parameter "${need}"`, id);
    // A zero storage or modulus makes the constitutive law degenerate; a negative R or storage
    // would create energy, which is never a modelling choice here.
    const twoPort = type === 'TF' || type === 'MTF' || type === 'GY';
    const bad = twoPort ? value === 0 : type === 'R' ? value < 0 : value <= 0;
    if (bad) throw new BondGraphError(`${where}: element ${id}: parameter "${need}" = ${value} is out of range`, id);
  }
  const pos = raw.position;
  if (!isObject(pos) || !finite(pos.x) || !finite(pos.y)) {
    throw new BondGraphError(`${where}: element ${id} needs "position": {"x": number, "y": number}`, id);
  }
  const far = Math.max(Math.abs(pos.x), Math.abs(pos.y));
  if (far > BOND_GRAPH_LIMITS.position) throw overLimit(where, `element ${id}: its position is`, far, 'grid units from the origin', 'position', id);
  const element: BondElement = { id, type: type as ElementType, parameters, position: { x: pos.x, y: pos.y } };
  if (raw.label !== undefined) {
    if (typeof raw.label !== 'string') throw new BondGraphError(`${where}: element ${id}: "label" must be a string`, id);
    element.label = raw.label;
  }
  if (raw.law !== undefined) {
    if (typeof raw.law !== 'string' || raw.law.trim() === '') throw new BondGraphError(`${where}: element ${id}: "law" must be a non-empty expression string`, id);
    if (raw.law.length > SIMULATION_LIMITS.lawChars) {
      throw new BondGraphError(`${where}: element ${id}: the law has ${raw.law.length} characters; the limit is ${SIMULATION_LIMITS.lawChars}`, id);
    }
    if (['0', '1'].includes(element.type)) throw new BondGraphError(`${where}: element ${id}: a ${element.type}-junction has no law`, id);
    element.law = raw.law;
  }
  if (raw.lawOf !== undefined) {
    if (element.type !== 'R' || (raw.lawOf !== 'e' && raw.lawOf !== 'f')) {
      throw new BondGraphError(`${where}: element ${id}: "lawOf" is "e" or "f" and only for an R`, id);
    }
    element.lawOf = raw.lawOf;
  }
  if (raw.source !== undefined) {
    if (!SOURCES.includes(element.type)) throw new BondGraphError(`${where}: element ${id}: only a source (Se, MSe, Sf) has a "source"`, id);
    element.source = parseSource(raw.source, `${where}: element ${id}`, id);
  }
  return element;
}

function num(raw: Record<string, unknown>, key: string, what: string, id: string, fallback?: number): number {
  const v = raw[key] ?? fallback;
  if (!finite(v)) throw new BondGraphError(`${what}: source field "${key}" must be a finite number`, id);
  return v;
}

function parseSource(raw: unknown, what: string, id: string): SourceSignal {
  if (!isObject(raw) || typeof raw.kind !== 'string' || !SOURCE_KINDS.includes(raw.kind as SourceSignal['kind'])) {
    throw new BondGraphError(`${what}: "source" needs a "kind" (${SOURCE_KINDS.join(', ')})`, id);
  }
  switch (raw.kind) {
    case 'constant':
      return { kind: 'constant', value: num(raw, 'value', what, id) };
    case 'step':
      return { kind: 'step', at_s: num(raw, 'at_s', what, id, 0), before: num(raw, 'before', what, id, 0), after: num(raw, 'after', what, id) };
    case 'ramp':
      return { kind: 'ramp', at_s: num(raw, 'at_s', what, id, 0), start: num(raw, 'start', what, id, 0), slope_per_s: num(raw, 'slope_per_s', what, id) };
    case 'sine': {
      const f = num(raw, 'frequency_hz', what, id);
      if (f < 0) throw new BondGraphError(`${what}: source frequency_hz = ${f} must be ≥ 0`, id);
      return { kind: 'sine', amplitude: num(raw, 'amplitude', what, id), frequency_hz: f, phase_rad: num(raw, 'phase_rad', what, id, 0), offset: num(raw, 'offset', what, id, 0) };
    }
    case 'table': {
      const t = raw.t_s;
      const v = raw.values;
      if (!Array.isArray(t) || !Array.isArray(v) || t.length !== v.length || t.length === 0) {
        throw new BondGraphError(`${what}: a table source needs "t_s" and "values", arrays of one length ≥ 1`, id);
      }
      if (t.length > SIMULATION_LIMITS.tablePoints) {
        throw new BondGraphError(`${what}: the table has ${t.length} points; the limit is ${SIMULATION_LIMITS.tablePoints}`, id);
      }
      for (let k = 0; k < t.length; k++) {
        if (!finite(t[k]) || !finite(v[k])) throw new BondGraphError(`${what}: table point ${k} is not a pair of finite numbers`, id);
        if (k > 0 && !((t[k] as number) > (t[k - 1] as number))) throw new BondGraphError(`${what}: table times must increase (point ${k})`, id);
      }
      const interpolation = raw.interpolation ?? 'linear';
      if (interpolation !== 'linear' && interpolation !== 'hold') throw new BondGraphError(`${what}: table interpolation is "linear" or "hold"`, id);
      return { kind: 'table', t_s: t as number[], values: v as number[], interpolation };
    }
    default: {
      if (typeof raw.output !== 'string' || !/^[a-z0-9_]{1,64}$/.test(raw.output)) {
        throw new BondGraphError(`${what}: a plant source needs "output", the name of a plant output such as "rear_friction_torque_nm"`, id);
      }
      return { kind: 'plant', output: raw.output, scale: num(raw, 'scale', what, id, 1) };
    }
  }
}

function parseSimulation(raw: unknown, where: string): SimulationSpec {
  if (!isObject(raw)) throw new BondGraphError(`${where}: "simulation" must be an object`);
  const spec: SimulationSpec = {};
  if (raw.t_end_s !== undefined) {
    if (!finite(raw.t_end_s) || raw.t_end_s <= 0 || raw.t_end_s > SIMULATION_LIMITS.tEnd_s) {
      throw new BondGraphError(`${where}: simulation.t_end_s must be a number in (0, ${SIMULATION_LIMITS.tEnd_s}] s`);
    }
    spec.t_end_s = raw.t_end_s;
  }
  if (raw.initial !== undefined) {
    if (!isObject(raw.initial)) throw new BondGraphError(`${where}: simulation.initial must map state names ("p3") to numbers`);
    const initial: Record<string, number> = {};
    for (const [k, v] of Object.entries(raw.initial)) {
      if (!/^[pq]\d+$/.test(k) || !finite(v)) throw new BondGraphError(`${where}: simulation.initial.${shortText(k)} must be a state name p<k>/q<k> with a finite number`, shortText(k));
      initial[k] = v;
    }
    spec.initial = initial;
  }
  return spec;
}

function parseBond(raw: unknown, k: number, where: string): Bond {
  if (!isObject(raw)) throw new BondGraphError(`${where}: bonds[${k}] must be an object`);
  const n = raw.number;
  if (!Number.isInteger(n) || (n as number) < 1) {
    throw new BondGraphError(`${where}: bonds[${k}] needs a positive integer "number"`);
  }
  if ((n as number) > BOND_GRAPH_LIMITS.bondNumber) throw overLimit(where, `bonds[${k}]: its number is`, n as number, '', 'bondNumber', `bond ${n}`);
  const from = raw.from;
  const to = raw.to;
  if (typeof from !== 'string' || typeof to !== 'string') {
    throw new BondGraphError(`${where}: bond ${n} needs string "from" and "to" element ids`, `bond ${n}`);
  }
  if (from === to) throw new BondGraphError(`${where}: bond ${n} starts and ends on element ${from}`, `bond ${n}`);
  return { number: n as number, from, to };
}

export function parseBondGraph(json: unknown, fileName: string): BondGraph {
  let doc: unknown = json;
  if (typeof json === 'string') {
    checkJsonSize(json, fileName);
    try {
      doc = JSON.parse(json);
    } catch (e) {
      throw new BondGraphError(`${fileName}: not valid JSON (${(e as Error).message})`);
    }
  }
  if (!isObject(doc)) throw new BondGraphError(`${fileName}: a bond graph must be a JSON object`);
  if (doc.format !== undefined && doc.format !== 'ebike-bondgraph/1') {
    throw new BondGraphError(`${fileName}: unknown format ${JSON.stringify(doc.format)} (expected "ebike-bondgraph/1")`);
  }
  checkDocumentCounts(doc, fileName);
  if (!Array.isArray(doc.elements)) throw new BondGraphError(`${fileName}: "elements" must be an array`);
  if (!Array.isArray(doc.bonds)) throw new BondGraphError(`${fileName}: "bonds" must be an array`);

  const elements = doc.elements.map((e, k) => parseElement(e, k, fileName));
  const byId = new Map<string, BondElement>();
  for (const e of elements) {
    if (byId.has(e.id)) throw new BondGraphError(`${fileName}: duplicate element id ${e.id}`, e.id);
    byId.set(e.id, e);
  }

  const bonds = doc.bonds.map((b, k) => parseBond(b, k, fileName));
  const numbers = new Set<number>();
  const bondsOf = new Map<string, Bond[]>(elements.map((e) => [e.id, []]));
  for (const b of bonds) {
    if (numbers.has(b.number)) throw new BondGraphError(`${fileName}: duplicate bond number ${b.number}`, `bond ${b.number}`);
    numbers.add(b.number);
    for (const end of [b.from, b.to]) {
      const list = bondsOf.get(end);
      if (!list) {
        throw new BondGraphError(`${fileName}: bond ${b.number} is dangling: no element with id ${end}`, `bond ${b.number}`);
      }
      list.push(b);
    }
  }

  for (const e of elements) {
    const list = bondsOf.get(e.id)!;
    if (ONE_PORTS.includes(e.type) && list.length !== 1) {
      throw new BondGraphError(`${fileName}: ${e.type} element ${e.id} has ${list.length} bonds; a one-port needs exactly one`, e.id);
    }
    if (TWO_PORTS.includes(e.type)) {
      const ins = list.filter((b) => b.to === e.id).length;
      if (list.length !== 2 || ins !== 1) {
        throw new BondGraphError(
          `${fileName}: ${e.type} element ${e.id} has ${list.length} bonds (${ins} in); a two-port needs one bond in and one out, ` +
            'because its modulus is defined along the power direction',
          e.id,
        );
      }
    }
    if (JUNCTIONS.includes(e.type) && list.length < 2) {
      throw new BondGraphError(`${fileName}: ${e.type}-junction ${e.id} has ${list.length} bond(s); a junction needs at least two`, e.id);
    }
  }

  let outputs: string[] | undefined;
  if (doc.outputs !== undefined) {
    if (!Array.isArray(doc.outputs) || !doc.outputs.every((o) => typeof o === 'string')) {
      throw new BondGraphError(`${fileName}: "outputs" must be an array of names like "f7" or "q16"`);
    }
    outputs = doc.outputs as string[];
    const byNumber = new Map(bonds.map((b) => [b.number, b]));
    for (const o of outputs) {
      const m = /^([efpq])(\d+)$/.exec(o);
      if (!m || !numbers.has(Number(m[2]))) {
        throw new BondGraphError(`${fileName}: output ${JSON.stringify(shortText(o))} does not name a bond's e/f or a storage's p/q`, o);
      }
      if (m[1] === 'p' || m[1] === 'q') {
        const b = byNumber.get(Number(m[2]))!;
        const storage = [b.from, b.to].map((id) => byId.get(id)!).find((el) => el.type === (m[1] === 'p' ? 'I' : 'C'));
        if (!storage) throw new BondGraphError(`${fileName}: output ${o}: bond ${m[2]} has no ${m[1] === 'p' ? 'I' : 'C'} element`, o);
      }
    }
  }

  const lawful = elements.filter((e) => e.law !== undefined);
  if (lawful.length > 0) {
    const ctx = lawContext(elements, bonds);
    for (const e of lawful) {
      try {
        parseLaw(e, ctx);
      } catch (err) {
        if (!(err instanceof RuleError)) throw err;
        const at = err.column > 0 ? ` (column ${err.column})` : '';
        throw new BondGraphError(`${fileName}: element ${e.id}: its law "${shortText(e.law!, 60)}" does not parse: ${err.problem}${at}`, e.id);
      }
    }
  }
  const simulation = doc.simulation !== undefined ? parseSimulation(doc.simulation, fileName) : undefined;

  return {
    fileName,
    name: typeof doc.name === 'string' ? doc.name : fileName,
    notes: typeof doc.notes === 'string' ? doc.notes : '',
    elements,
    bonds,
    outputs,
    ...(simulation ? { simulation } : {}),
  };
}
