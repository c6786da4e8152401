/**
 * The compiled model (simulate/model.ts) as a runnable script, in the spirit of the thesis's
 * Appendix B.2 (its MATLAB script states A, B, C, D and simulates them): a Python script with
 * NumPy/SciPy (solve_ivp, DOP853, rtol 1e-12) and a GNU Octave / MATLAB script (ode45, RelTol 1e-10;
 * anonymous functions only, so one file runs in both). Each holds
 * the matrices of ẋ = A·x + B·u, v = C·x + D·u (v: every bond's e and f), the sources' signals, the
 * nonlinear laws transcribed from their syntax trees (exprCode.ts) in the simulator's evaluation
 * order, and integrates segment by segment between the inputs' discontinuities, taking the inputs
 * from the left at a segment's end exactly as the page does. It prints the final states and outputs
 * by name: Python one JSON object, Octave one `name = value` line each.
 *
 * A table or plant-run source is written out as its points (at most SIMULATION_LIMITS.tablePoints).
 */
import type { Ref, SimModel, SimProgram } from '../simulate/model.ts';
import { compileModel, SimulationError } from '../simulate/model.ts';
import { defaultOutputs, type SimulateOptions } from '../simulate/run.ts';
import type { BondGraph, SourceSignal } from '../types.ts';
import { exprCode, numberLiteral as lit, varName, type Language } from './exprCode.ts';

export type ExportFormat = Language;

/** How a named output is computed at the end: a Ref, or the j-th displacement integral. */
type OutputSource = { ref: Ref } | { disp: number };

interface Prepared {
  model: SimModel;
  prog: SimProgram;
  tEnd: number;
  x0: number[];
  outputs: string[];
  outputSources: OutputSource[];
  /** f rows integrated for the q<k> outputs of bonds without a C. */
  dispRows: number[];
  breaks: number[];
}

function prepare(graph: BondGraph, opt: SimulateOptions): Prepared {
  const where = graph.fileName;
  const model = compileModel(graph, opt);
  const prog = model.program;
  const tEnd = opt.t_end_s ?? graph.simulation?.t_end_s ?? 10;
  const x0 = model.states.map(() => 0);
  for (const [name, v] of Object.entries({ ...(graph.simulation?.initial ?? {}), ...(opt.initial ?? {}) })) {
    const k = model.states.indexOf(name);
    if (k < 0) throw new SimulationError(`${where}: initial value for ${name}, which is not a state`, name);
    x0[k] = v;
  }
  const outputs = [...(opt.outputs ?? graph.outputs ?? defaultOutputs(model))];
  const dispRows: number[] = [];
  const outputSources = outputs.map((name): OutputSource => {
    const k = model.states.indexOf(name);
    if (k >= 0) return { ref: { kind: 'state', index: k } };
    const m = /^([efpq])(\d+)$/.exec(name);
    const bi = m ? model.bondNumbers.indexOf(Number(m[2])) : -1;
    if (!m || bi < 0) throw new SimulationError(`${where}: output ${name} names no bond's e/f/q or state`, name);
    const st = model.storages.find((s) => s.bondIndex === bi);
    if (m[1] === 'e') return { ref: { kind: 'row', row: 2 * bi, scale: 1 } };
    if (m[1] === 'f') return { ref: { kind: 'row', row: 2 * bi + 1, scale: 1 } };
    if (m[1] === 'q' && st?.type !== 'C') {
      dispRows.push(2 * bi + 1);
      return { disp: dispRows.length - 1 };
    }
    if (m[1] === 'p' && st?.type === 'I') return { ref: { kind: 'row', row: 2 * bi + 1, scale: st.value * st.s } };
    if (m[1] === 'q' && st?.type === 'C') return { ref: { kind: 'row', row: 2 * bi, scale: st.value } };
    throw new SimulationError(`${where}: output ${name} names no storage`, name);
  });
  return { model, prog, tEnd, x0, outputs, outputSources, dispRows, breaks: model.breaks.filter((b) => b > 0 && b < tEnd) };
}

const matrix = (m: number[][], lang: Language, indent: string): string => {
  if (lang === 'python') return m.length === 0 ? '[]' : `[\n${m.map((r) => `${indent}    [${r.map(lit).join(', ')}],`).join('\n')}\n${indent}]`;
  return m.length === 0 ? '[]' : `[\n${m.map((r) => `${indent}  ${r.map(lit).join(', ')};`).join('\n')}\n${indent}]`;
};

/** A source signal as an expression of t and `left` (a boolean). */
function signalCode(s: SourceSignal, lang: Language, tableName: string): string {
  const py = lang === 'python';
  const and = py ? ' and ' : ' && ';
  const or = py ? ' or ' : ' || ';
  const cond = (c: string, a: string, b: string) => (py ? `(${a} if ${c} else ${b})` : `ifelse_(${c}, ${a}, ${b})`);
  switch (s.kind) {
    case 'constant':
      return lit(s.value);
    case 'step':
      return cond(`t < ${lit(s.at_s)}${or}(left${and}t == ${lit(s.at_s)})`, lit(s.before), lit(s.after));
    case 'ramp':
      return cond(`t < ${lit(s.at_s)}`, lit(s.start), `${lit(s.start)} + ${lit(s.slope_per_s)} * (t - ${lit(s.at_s)})`);
    case 'sine':
      return `${lit(s.offset ?? 0)} + ${lit(s.amplitude)} * ${py ? 'math.sin' : 'sin'}(${lit(2 * Math.PI * s.frequency_hz)} * t + ${lit(s.phase_rad ?? 0)})`;
    case 'table':
      return `table_value(${tableName}_T, ${tableName}_V, ${s.interpolation === 'hold' ? (py ? 'True' : 'true') : py ? 'False' : 'false'}, t, left)`;
    case 'plant':
      throw new Error('a plant source is exported as its table');
  }
}

function refCode(r: Ref, lang: Language): string {
  switch (r.kind) {
    case 't':
      return 't';
    case 'const':
      return lit(r.value);
    case 'state':
      return lang === 'python' ? `x[${r.index}]` : `x(${r.index + 1})`;
    default: {
      const row = lang === 'python' ? `bond_row(${r.row}, x, u)` : `bond_row_(C, D, ${r.row + 1}, x, u, NLIN)`;
      return r.scale === 1 ? row : `${lit(r.scale)} * ${row}`;
    }
  }
}

function mapCode(kind: string, L: string, X: string, element: string, lang: Language): string {
  const guard = (code: string) => (lang === 'python' ? `modulus_div(${L}, ${code}, '${element}')` : `modulus_div_(${L}, ${code}, '${element}')`);
  switch (kind) {
    case 'L':
      return L;
    case '-L':
      return `-${L}`;
    case 'L*X':
      return `${L} * ${X}`;
    case 'X/L':
      return guard(X);
    default:
      return `-${guard(X)}`;
  }
}

/** The body of inputs(t, x, left): signals, then laws and the columns they drive, in order. */
function inputsBody(p: Prepared, lang: Language, indent: string): string[] {
  const py = lang === 'python';
  const idx = (c: number) => (py ? `u[${c}]` : `u(${c + 1})`);
  const end = py ? '' : ';';
  const lines: string[] = [];
  p.prog.signals.forEach((s, k) => lines.push(`${indent}${idx(s.col)} = ${signalCode(s.signal, lang, `SIG${k}`)}${end}  ${py ? '#' : '%'} ${s.element}`));
  for (const step of p.prog.plan) {
    if (step.kind === 'law') {
      lines.push(`${indent}${py ? '#' : '%'} law of ${step.element}: ${step.expr.source.replace(/\s+/g, ' ')}`);
      for (const [name, r] of step.reads) lines.push(`${indent}${varName(name)} = ${refCode(r, lang)}${end}`);
      lines.push(`${indent}L${step.node} = ${exprCode(step.expr.root, lang)}${end}`);
    } else {
      const X = step.extra ? refCode(step.extra, lang) : '0';
      lines.push(`${indent}${idx(step.col)} = ${mapCode(step.map, `L${step.law}`, X, step.element, lang)}${end}  ${py ? '#' : '%'} ${step.element}`);
    }
  }
  return lines;
}

function tables(p: Prepared, lang: Language): string[] {
  const out: string[] = [];
  p.prog.signals.forEach((s, k) => {
    if (s.signal.kind !== 'table') return;
    const T = s.signal.t_s.map(lit).join(', ');
    const V = s.signal.values.map(lit).join(', ');
    if (lang === 'python') out.push(`SIG${k}_T = np.array([${T}])`, `SIG${k}_V = np.array([${V}])`);
    else out.push(`SIG${k}_T = [${T}];`, `SIG${k}_V = [${V}];`);
  });
  return out;
}

function header(p: Prepared, graph: BondGraph, lang: Language): string[] {
  const c = lang === 'python' ? '#' : '%';
  const ss = p.model.skeleton;
  return [
    `${c} ${graph.name}`,
    `${c} Exported by the e-bike simulator's bond-graph panel (docs/bondgraph.md, "Export"): the graph's`,
    `${c} state equations, as the thesis's Appendix B.2 writes them, integrated to t = ${p.tEnd} s.`,
    `${c}   states x: ${p.model.states.join(', ') || 'none'}`,
    `${c}   inputs u: ${p.prog.inputs.join(', ') || 'none'} (sources, and the sources that stand for nonlinear laws)`,
    `${c}   dx/dt = A*x + B*u;  v = C*x + D*u with v = [e, f] of bonds ${p.model.bondNumbers.join(', ')}`,
    ...ss.stateEquations.map((e) => `${c}   ${e}`),
    `${c} It prints the final states and outputs (${p.outputs.join(', ') || 'none'}) by name.`,
  ];
}

function python(p: Prepared, graph: BondGraph): string {
  const n = p.model.states.length;
  const outputs = p.outputs.map((name, j) => {
    const s = p.outputSources[j];
    return `    ${JSON.stringify(name)}: ${'disp' in s ? `float(x[${n + s.disp}])` : `float(${refCode(s.ref, 'python')})`},`;
  });
  return [
    '#!/usr/bin/env python3',
    ...header(p, graph, 'python'),
    'import json',
    'import math',
    '',
    'import numpy as np',
    'from scipy.integrate import solve_ivp',
    '',
    `T_END = ${lit(p.tEnd)}`,
    `NLIN = ${p.prog.nLin}`,
    `STATES = ${JSON.stringify(p.model.states)}`,
    `A = np.array(${matrix(p.prog.A, 'python', '')}, dtype=float).reshape(${p.prog.nLin}, ${p.prog.nLin})`,
    `B = np.array(${matrix(p.prog.B, 'python', '')}, dtype=float).reshape(${p.prog.nLin}, ${p.prog.inputs.length})`,
    `C = np.array(${matrix(p.prog.C, 'python', '')}, dtype=float).reshape(${p.prog.C.length}, ${p.prog.nLin})`,
    `D = np.array(${matrix(p.prog.D, 'python', '')}, dtype=float).reshape(${p.prog.D.length}, ${p.prog.inputs.length})`,
    `X0 = np.array([${[...p.x0, ...p.dispRows.map(() => 0)].map(lit).join(', ')}], dtype=float)`,
    `BREAKS = [${p.breaks.map(lit).join(', ')}]`,
    ...tables(p, 'python'),
    '',
    '',
    'def _sign(v):',
    '    return 1.0 if v > 0 else (-1.0 if v < 0 else 0.0)',
    '',
    '',
    'def modulus_div(modulus, v, element):',
    '    if modulus == 0:',
    "        raise ZeroDivisionError(element + \"'s modulus is 0, and its causality divides by it\")",
    '    return v / modulus',
    '',
    '',
    'def table_value(ts, vs, hold, t, left):',
    '    if t < ts[0] or (t == ts[0] and left):',
    '        return vs[0]',
    '    if t >= ts[-1]:',
    '        return vs[-1]',
    "    lo = int(np.searchsorted(ts, t, side='right')) - 1",
    '    if hold:',
    '        return vs[lo - 1] if (left and t == ts[lo] and lo > 0) else vs[lo]',
    '    w = (t - ts[lo]) / (ts[lo + 1] - ts[lo])',
    '    return vs[lo] + w * (vs[lo + 1] - vs[lo])',
    '',
    '',
    'def bond_row(row, x, u):',
    '    return float(C[row] @ x[:NLIN] + D[row] @ u)',
    '',
    '',
    'def inputs(t, x, left):',
    `    u = np.zeros(${p.prog.inputs.length})`,
    ...inputsBody(p, 'python', '    '),
    '    return u',
    '',
    '',
    'def rhs(t, x, seg_end):',
    '    u = inputs(t, x, t >= seg_end)',
    '    dx = np.zeros_like(x)',
    '    dx[:NLIN] = A @ x[:NLIN] + B @ u',
    ...p.prog.lawStates.map((r, k) => `    dx[${p.prog.nLin + k}] = ${refCode(r, 'python')}`),
    ...p.dispRows.map((row, j) => `    dx[${n + j}] = bond_row(${row}, x, u)`),
    '    return dx',
    '',
    '',
    'x = X0.copy()',
    'edges = [0.0] + BREAKS + [T_END]',
    'for a, b in zip(edges[:-1], edges[1:]):',
    "    sol = solve_ivp(rhs, (a, b), x, method='DOP853', rtol=1e-12, atol=1e-14, args=(b,))",
    '    if not sol.success:',
    "        raise SystemExit('integration failed at t = %g s: %s' % (sol.t[-1], sol.message))",
    '    x = sol.y[:, -1]',
    't = T_END',
    'u = inputs(t, x, False)',
    'result = {',
    "    't_end_s': T_END,",
    `    'states': {name: float(x[k]) for k, name in enumerate(STATES)},`,
    "    'outputs': {",
    ...outputs.map((l) => `    ${l}`),
    '    },',
    '}',
    'print(json.dumps(result, indent=2))',
    '',
  ].join('\n');
}

/**
 * The inputs u(t, x, left) as one anonymous function: the signals fill the starting vector
 * w = [u; L] (L: the laws' values), then each law and column step of the plan is a function
 * w → w, applied in order (nested calls; the depth is the number of steps).
 */
function octaveInputs(p: Prepared): string[] {
  const m = p.prog.inputs.length;
  const laws = new Map<number, number>();
  for (const step of p.prog.plan) if (step.kind === 'law') laws.set(step.node, m + laws.size + 1);
  const size = m + laws.size;
  const start = new Array<string>(size).fill('0');
  p.prog.signals.forEach((sg, k) => (start[sg.col] = signalCode(sg.signal, 'octave', `SIG${k}`)));
  const lines = [`W0_ = @(t, left) [${start.join('; ')}];`];
  const names: string[] = [];
  p.prog.plan.forEach((step, k) => {
    const name = `U${k + 1}_`;
    names.push(name);
    if (step.kind === 'law') {
      const params = step.reads.map(([n]) => varName(n)).join(', ');
      const args = step.reads.map(([, r]) => refCode(r, 'octave')).join(', ');
      lines.push(`% law of ${step.element}: ${step.expr.source.replace(/\s+/g, ' ')}`);
      lines.push(`${name} = @(t, x, left, w, u) set_(w, ${laws.get(step.node)}, feval(@(${params}) ${exprCode(step.expr.root, 'octave')}${args ? `, ${args}` : ''}));`);
    } else {
      const X = step.extra ? refCode(step.extra, 'octave') : '0';
      lines.push(`${name} = @(t, x, left, w, u) set_(w, ${step.col + 1}, ${mapCode(step.map, `w(${laws.get(step.law)})`, X, step.element, 'octave')});  % ${step.element}`);
    }
  });
  const chain = names.reduce((acc, n) => `step_(${n}, t, x, left, ${acc})`, 'W0_(t, left)');
  lines.push(`inputs = @(t, x, left) pick_(${chain}, 1:M_);`);
  return lines;
}

/**
 * GNU Octave wants a script's functions defined before their use and MATLAB (R2016b+) after the
 * script's code, so the script defines none: every helper is an anonymous function, defined after
 * the values it captures (A, B, C, D, the tables) and before its use.
 */
function octave(p: Prepared, graph: BondGraph): string {
  const n = p.model.states.length;
  const outputs = p.outputs.map((name, j) => {
    const s = p.outputSources[j];
    return `fprintf('%s = %.17g\\n', '${name}', ${'disp' in s ? `x(${n + s.disp + 1})` : refCode(s.ref, 'octave')});`;
  });
  const extraRows = [...p.prog.lawStates.map((r) => refCode(r, 'octave')), ...p.dispRows.map((row) => `bond_row_(C, D, ${row + 1}, x, u, NLIN)`)];
  return [
    ...header(p, graph, 'octave'),
    '% Runs in GNU Octave and in MATLAB (R2016b+): it defines no functions, only anonymous ones, since',
    '% Octave needs a script\'s functions before their use and MATLAB after the code.',
    '',
    `T_END = ${lit(p.tEnd)};`,
    `NLIN = ${p.prog.nLin};`,
    `M_ = ${p.prog.inputs.length};`,
    `A = reshape(${matrix(p.prog.A, 'octave', '')}, ${p.prog.nLin}, ${p.prog.nLin});`,
    `B = reshape(${matrix(p.prog.B, 'octave', '')}, ${p.prog.nLin}, ${p.prog.inputs.length});`,
    `C = reshape(${matrix(p.prog.C, 'octave', '')}, ${p.prog.C.length}, ${p.prog.nLin});`,
    `D = reshape(${matrix(p.prog.D, 'octave', '')}, ${p.prog.D.length}, ${p.prog.inputs.length});`,
    `x = [${[...p.x0, ...p.dispRows.map(() => 0)].map(lit).join('; ')}];`,
    `edges = [0, ${p.breaks.map(lit).join(', ')}${p.breaks.length ? ', ' : ''}T_END];`,
    ...tables(p, 'octave'),
    '',
    '% Helpers. ifelse_ evaluates both branches (the rules language is total where it is used);',
    '% lazy_ calls only the chosen one (a table lookup outside its range would fail).',
    'pick_ = @(v, k) v(k);',
    'pickc_ = @(c, k) c{k};',
    'ifelse_ = @(c, a, b) pick_([b, a], double(logical(c)) + 1);',
    'lazy_ = @(c, fa, fb) feval(pickc_({fb, fa}, double(logical(c)) + 1));',
    '% raise_ goes through evalc, which returns a value: error itself returns none, and MATLAB refuses',
    '% to call it where an anonymous function needs one, before it could say why.',
    "raise_ = @(msg) evalc(['error(''bondgraph:modulus'', ''', strrep(msg, '''', ''''''), ''')']);",
    "modulus_div_ = @(m, v, element) lazy_(m == 0, @() raise_([element, '''s modulus is 0, and its causality divides by it']), @() v / m);",
    'set_ = @(w, k, v) [w(1:k - 1); v; w(k + 1:end)];',
    'step_ = @(f, t, x, left, w) f(t, x, left, w, w(1:M_));',
    'table_in_ = @(ts, vs, hold, t, left, lo) ifelse_(hold, vs(lo - double(left && t == ts(lo) && lo > 1)), vs(lo) + (t - ts(lo)) / (ts(lo + 1) - ts(lo)) * (vs(lo + 1) - vs(lo)));',
    "table_value = @(ts, vs, hold, t, left) lazy_(t < ts(1) || (t == ts(1) && left), @() vs(1), @() lazy_(t >= ts(end), @() vs(end), @() table_in_(ts, vs, hold, t, left, find(ts <= t, 1, 'last'))));",
    'bond_row_ = @(C, D, row, x, u, NLIN) C(row, :) * x(1:NLIN) + D(row, :) * u;',
    '',
    ...octaveInputs(p),
    `rhs_u_ = @(t, x, u) [A * x(1:NLIN) + B * u${extraRows.map((r) => `; ${r}`).join('')}];`,
    'rhs = @(t, x, seg_end) rhs_u_(t, x, inputs(t, x, t >= seg_end));',
    '',
    "opts = odeset('RelTol', 1e-10, 'AbsTol', 1e-13);",
    'for k = 1:numel(edges) - 1',
    '  b = edges(k + 1);',
    '  [~, y] = ode45(@(t, x) rhs(t, x, b), [edges(k), b], x, opts);',
    "  x = y(end, :)';",
    'end',
    't = T_END;',
    'u = inputs(t, x, false);',
    `states = {${p.model.states.map((s) => `'${s}'`).join(', ')}};`,
    'for k = 1:numel(states)',
    "  fprintf('%s = %.17g\\n', states{k}, x(k));",
    'end',
    ...outputs,
    '',
  ].join('\n');
}

/** The graph's model as a script that reproduces simulateBondGraph(graph, opt)'s final values. */
export function exportScript(graph: BondGraph, format: ExportFormat, opt: SimulateOptions = {}): string {
  const p = prepare(graph, opt);
  return format === 'python' ? python(p, graph) : octave(p, graph);
}
