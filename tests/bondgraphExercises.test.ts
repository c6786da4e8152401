/**
 * The exercises engine against expectations worked out by hand from the figures, not from the
 * engine: the DC motor's causal strokes by the SCAP rules, the states, the state equations written
 * from the element and junction laws, the time constants from the closed-form eigenvalues of the
 * 2×2 DC-motor matrix and from the e-bike's effective inertia and back-EMF damping; and the
 * progress store against corrupt, newer and partly malformed stores and a storage that refuses writes.
 */
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { parseBondGraph } from '../src/sim/bondgraph/parse.ts';
import { assignCausality } from '../src/sim/bondgraph/causality.ts';
import type { BondGraph } from '../src/sim/bondgraph/types.ts';
import { textbookGraph } from '../src/sim/bondgraph/textbook/index.ts';
import { parseSeconds, timeConstantTarget } from '../src/sim/bondgraph/exercises/checks.ts';
import {
  BACKUP_KEY,
  EXERCISES,
  loadProgress,
  prepareExercise,
  PROGRESS_KEY,
  progressToJson,
  record,
  saveProgress,
  type PreparedExercise,
  type ProgressStorage,
} from '../src/sim/bondgraph/exercises/index.ts';

const load = (id: string): BondGraph => parseBondGraph(JSON.parse(readFileSync(join(__dirname, '..', 'public/bondgraphs', `${id}.json`), 'utf8')), `${id}.json`);
const graphOf = (ex: (typeof EXERCISES)[number]): BondGraph =>
  ex.source === 'textbook' ? parseBondGraph(textbookGraph(ex.graph)!.json, `${ex.graph}.json`) : load(ex.graph);
const prepared = (id: string): PreparedExercise => {
  const ex = EXERCISES.find((e) => e.id === id)!;
  return prepareExercise(ex, graphOf(ex));
};
const task = (p: PreparedExercise, id: string) => p.tasks.find((t) => t.id === id)!;

// Figure 4.11's parameters as the file gives them.
const LA = 0.01, RA = 20.0853, ALPHA = 4.971, J = 0.1012, RB = 0.01;

describe('exercise catalogue', () => {
  it('every exercise prepares on its graph, with unique task ids and a mode for every time constant asked', () => {
    for (const ex of EXERCISES) {
      const p = prepareExercise(ex, graphOf(ex));
      const ids = p.tasks.map((t) => t.id);
      expect(new Set(ids).size, ex.id).toBe(ids.length);
      expect(p.tasks.filter((t) => t.kind === 'causality').length, ex.id).toBe(p.graph.bonds.length);
      for (const t of p.tasks) expect(t.hint().text.length, `${ex.id} ${t.id}`).toBeGreaterThan(20);
      for (const t of p.tasks.filter((x) => x.kind === 'timeConstant')) expect(t.check('1e9').feedback, t.id).toMatch(/too long/);
    }
  });
});

describe('causality, bond by bond', () => {
  // By the rules of §3.4: Se1 imposes effort on J_i; I2 integral; J_i's flow comes from I2, so R3
  // and the GY receive flow (stroke at J_i); the GY gives effort on both sides (stroke at J_w on 5);
  // I6 integral; R7 receives J_w's flow; Se8 imposes effort on J_w.
  const BY_HAND: Record<number, [string, string]> = {
    1: ['J_i', 'Se1'], 2: ['I2', 'J_i'], 3: ['J_i', 'R3'], 4: ['J_i', 'GY_alpha'],
    5: ['J_w', 'GY_alpha'], 6: ['I6', 'J_w'], 7: ['J_w', 'R7'], 8: ['J_w', 'Se8'],
  };
  it('accepts the stroke the procedure puts and refuses the other end, for every bond of figure 4.11', () => {
    const p = prepared('dc-motor');
    for (const [k, [right, wrong]] of Object.entries(BY_HAND)) {
      const t = task(p, `causality-${k}`);
      expect(t.choices!.map((c) => c.value).sort()).toEqual([right, wrong].sort());
      expect(t.check(wrong).correct, `bond ${k} at ${wrong}`).toBe(false);
      expect(t.check(right).correct, `bond ${k} at ${right}`).toBe(true);
    }
    expect(task(p, 'causality-3').check('I6').feedback).toContain('joins J_i and R3');
  });

  it('the hint names the SCAP step that fixed the bond and gives the log’s reason', () => {
    const p = prepared('dc-motor');
    const log = assignCausality(load('fig4-11')).log;
    const h7 = task(p, 'causality-7').hint();
    const entry = log.find((e) => e.bond === 7)!;
    expect(entry.element).toBe('J_w');
    expect(h7.from[0]).toEqual(entry);
    expect(h7.text).toContain('propagation');
    expect(h7.text).toContain(entry.explanation);
    // Bond 1 is the first step, a source.
    expect(task(p, 'causality-1').hint().text).toMatch(/^Step 1 of 8 .* by a source \(Se1\)/);
    // Figure 4.15: the bond that forces I7 into derivative causality says so in its hint.
    const bike = prepared('ebike');
    expect(task(bike, 'causality-7').hint().text).toMatch(/I7 .*derivative causality/);
  });
});

describe('states', () => {
  it('names the storages in integral causality, and says why a dependent one is not a state', () => {
    const motor = task(prepared('dc-motor'), 'states');
    expect(motor.check('p2, p6').correct).toBe(true);
    expect(motor.check('I6 I2').correct).toBe(true);
    expect(motor.check('p2').feedback).toContain('1 state is missing');
    // A storage named twice (by its state, or by its state and its element) is not a right answer.
    expect(motor.check('p2 p6 p6').correct).toBe(false);
    expect(motor.check('p2 p6 p6').feedback).toContain('p6 is named twice');
    expect(motor.check('p2, I2, p6').feedback).toContain('p2 is named twice');
    expect(motor.check('').correct).toBe(false);
    const slope = task(prepared('wheel-slope'), 'states');
    expect(slope.check('p3').correct).toBe(true);
    expect(slope.check('p3, p5').feedback).toContain('p5 is not a state: I5 is in derivative causality');
    const bike = task(prepared('ebike'), 'states');
    expect(bike.check('p3 q16').correct).toBe(true);
    expect(bike.check('p3 p7 p11 q16').feedback).toMatch(/p7 is not a state: I7 .*; p11 is not a state: I11/);
    expect(bike.check('p3 x9 q16').feedback).toContain('x9 is not the momentum or displacement');
    expect(bike.hint().text).toContain('I7');
  });
});

describe('equations, checked at random points of parameters, states and inputs', () => {
  it('accepts the laws written by hand for figure 4.11 and refuses a sign error with the numbers that show it', () => {
    const p = prepared('dc-motor');
    expect(p.names.all).toEqual(['p2', 'p6', 'e1', 'e8', 'LA', 'RA', 'alpha', 'J', 'Rb']);
    const shaft = task(p, 'equation-p6');
    // 1-junction ω: e5 − e6 − e7 − e8 = 0 with e5 = α·i = α·p2/LA, e7 = Rb·p6/J, e8 = TL.
    expect(shaft.check('alpha*p2/LA - Rb*p6/J - e8').correct).toBe(true);
    expect(shaft.check('dp6/dt = alpha·p2/LA − Rb·p6/J − e8').correct).toBe(true);
    const wrong = shaft.check('alpha*p2/LA - Rb*p6/J + e8');
    expect(wrong.correct).toBe(false);
    expect(wrong.feedback).toMatch(/^Not yet: at .*e8 = .* the expression gives .* but the derived dp6\/dt is/);
    const armature = task(p, 'equation-p2');
    expect(armature.check('e1 - RA*p2/LA - alpha*p6/J').correct).toBe(true);
    expect(armature.check('e1 - RA*p2/LA - alpha*p6').correct).toBe(false);
  });

  it('tells a numbers-only answer from a law: right at the file’s values, wrong at others', () => {
    const shaft = task(prepared('dc-motor'), 'equation-p6');
    const numeric = shaft.check(`${ALPHA / LA}*p2 - ${RB / J}*p6 - e8`);
    expect(numeric.correct).toBe(false);
    expect(numeric.feedback).toContain("matches this graph's numbers, but not as a law");
  });

  it('derivative causality: figure 4.3’s wheel with the body mass eliminated, and the e-bike’s battery', () => {
    // (J + M·r²)·ω̇ = τ − r·F, so ṗ3 = J·ω̇ = J·(e1 − r·e6)/(J + M·r²).
    expect(task(prepared('wheel-slope'), 'equation-p3').check('J*(e1 - r*e6)/(J + M*r^2)').correct).toBe(true);
    expect(task(prepared('wheel-slope'), 'equation-p3').check('(e1 - r*e6)').correct).toBe(false);
    // Battery: q̇16 = −i, with Re·i = q16/Cb − α·ω_front and ω_front = rinv·r·p3/Jr.
    expect(task(prepared('ebike'), 'equation-q16').check('(alpha*rinv*r*p3/Jr - q16/Cb)/Re').correct).toBe(true);
    expect(task(prepared('ebike'), 'equation-q16').check('(alpha*r*p3/Jr - q16/Cb)/Re').correct).toBe(false);
  });

  it('refuses what does not parse, unknown names and host names, with the place named', () => {
    const shaft = task(prepared('dc-motor'), 'equation-p6');
    expect(shaft.check('alpha*p2/').feedback).toMatch(/^Cannot read the expression: .* at 1:\d+/);
    expect(shaft.check('omega*J').feedback).toMatch(/Cannot read the expression: .*omega/);
    expect(shaft.check('constructor').correct).toBe(false);
    expect(shaft.check('p2/(LA-LA)').feedback).toMatch(/cannot be evaluated/);
  });

  it('reads α as the equations view typesets it (the name listed is alpha), and an error’s column is the one typed', () => {
    const shaft = task(prepared('dc-motor'), 'equation-p6');
    expect(shaft.check('α*p2/LA − Rb·p6/J − e8').correct).toBe(true);
    expect(shaft.check('dp6/dt = α·p2/LA − Rb·p6/J − e8').correct).toBe(true);
    expect(shaft.check('α*p2/LA − Rb·p6/J + e8').correct).toBe(false);
    // The error is at the 10th character typed ("$"), whatever α and "dp6/dt =" became for the parser.
    expect(shaft.check('α*p2/LA +$').feedback).toMatch(/^Cannot read the expression: unexpected character '\$' at 1:10\./);
    expect(shaft.check('dp6/dt = α*p2/LA +$').feedback).toMatch(/ at 1:19\./);
    // A Greek letter that is no name of this graph is named as the student can read it.
    expect(shaft.check('ω*J').feedback).toMatch(/unknown variable 'omega'.* at 1:1\./);
  });
});

describe('time constants against the eigenvalues', () => {
  // A = [[−RA/LA, −α/J], [α/LA, −Rb/J]] (the hand-written equations above): closed-form eigenvalues.
  const tr = -RA / LA - RB / J;
  const det = (RA * RB) / (LA * J) + (ALPHA * ALPHA) / (LA * J);
  const slow = (tr + Math.sqrt(tr * tr - 4 * det)) / 2;
  const fast = (tr - Math.sqrt(tr * tr - 4 * det)) / 2;

  it('the DC motor’s mechanical and electrical time constants, within the stated 5 %', () => {
    const p = prepared('dc-motor');
    const mech = task(p, 'tau-p6');
    expect(mech.prompt).toContain('within 5 %');
    expect(mech.check(String(-1 / slow)).correct).toBe(true);
    // The textbook estimate J·RA/α² (Rb and LA neglected) is 1.4 % off: accepted.
    expect(mech.check(String((J * RA) / ALPHA ** 2)).correct).toBe(true);
    expect(mech.check(String(-1.06 / slow)).feedback).toMatch(/6\.0 % too long/);
    expect(mech.check(String(-0.94 / slow)).correct).toBe(false);
    expect(mech.check('81 ms').correct).toBe(true);
    const elec = task(p, 'tau-p2');
    expect(elec.check(String(-1 / fast)).correct).toBe(true);
    expect(elec.check(String(LA / RA)).correct).toBe(true);
    expect(elec.check(String(-1 / slow)).correct).toBe(false);
  });

  it('the e-bike’s speed mode: the effective inertia over the back-EMF damping, within 5 %', () => {
    const g = load('fig4-15');
    const v = (id: string) => Object.values(g.elements.find((e) => e.id === id)!.parameters)[0];
    const n = v('TF_r') * v('TF_inv_r');
    const jEff = v('I3') + v('I7') * v('TF_r') ** 2 + v('I11') * n * n;
    const damping = (v('GY_alpha') * n) ** 2 / v('R15');
    const t = task(prepared('ebike'), 'tau-p3');
    expect(t.check(String(jEff / damping)).correct).toBe(true);
    expect(t.check(String((1.1 * jEff) / damping)).correct).toBe(false);
  });

  it('reads seconds and milliseconds, refuses a decimal comma and non-positive times clearly', () => {
    expect(parseSeconds('0.08')).toBe(0.08);
    expect(parseSeconds(' 80 ms ')).toBeCloseTo(0.08, 15);
    expect(parseSeconds('8e-2 s')).toBe(0.08);
    expect(parseSeconds('0,08')).toMatch(/decimal point/);
    expect(parseSeconds('-1')).toMatch(/positive/);
    expect(parseSeconds('fast')).toMatch(/not a time/);
  });

  it('reads microseconds (µs, μs or us) and minutes: the DC motor’s electrical mode is 501 µs', () => {
    expect(parseSeconds('500 µs')).toBeCloseTo(5e-4, 18);
    expect(parseSeconds('500 μs')).toBeCloseTo(5e-4, 18);
    expect(parseSeconds('500us')).toBeCloseTo(5e-4, 18);
    expect(parseSeconds('1.5 min')).toBe(90);
    expect(parseSeconds('500 ns')).toMatch(/not a time/);
    // τ = −1/λ for the fast root of LA·J·s² + (LA·Rb + RA·J)·s + RA·Rb + α² (closed form above).
    const [a, b, c] = [LA * J, LA * RB + RA * J, RA * RB + ALPHA ** 2];
    const tauFast = -1 / ((-b - Math.sqrt(b * b - 4 * a * c)) / (2 * a));
    const t = task(prepared('dc-motor'), 'tau-p2');
    expect(t.check(`${(tauFast * 1e6).toFixed(0)} µs`).correct).toBe(true);
    expect(t.check(`${(tauFast * 1e6 * 1.2).toFixed(0)} us`).correct).toBe(false);
  });
});

/** A Storage of one's own: a Map, with writes to chosen keys refused as a full browser store does. */
function memoryStorage(initial: Record<string, string> = {}, refuse: string[] = []): ProgressStorage & { data: Map<string, string> } {
  const data = new Map(Object.entries(initial));
  return {
    data,
    getItem: (k) => data.get(k) ?? null,
    setItem: (k, v) => {
      if (refuse.includes(k)) throw new Error('QuotaExceededError: the quota has been exceeded');
      data.set(k, v);
    },
    removeItem: (k) => void data.delete(k),
  };
}

describe('progress store', () => {
  it('round-trips attempts, hints and the last answer, an id "__proto__" included', () => {
    const s = memoryStorage();
    const loaded = loadProgress(s);
    expect(loaded).toEqual({ progress: new Map(), readOnly: false });
    record(loaded.progress, 'dc-motor', 'causality-1', { answer: 'Se1', correct: false });
    record(loaded.progress, 'dc-motor', 'causality-1', 'hint');
    record(loaded.progress, 'dc-motor', 'causality-1', { answer: 'J_i', correct: true });
    record(loaded.progress, '__proto__', 'x', { answer: 'a', correct: true });
    expect(saveProgress(s, { ...loaded, selected: 'quarter-car' })).toBeUndefined();
    const again = loadProgress(s);
    expect(again.notice).toBeUndefined();
    expect(again.selected).toBe('quarter-car');
    expect(again.progress.get('dc-motor')!.get('causality-1')).toEqual({ done: true, attempts: 2, hints: 1, answer: 'J_i' });
    expect(again.progress.get('__proto__')!.get('x')!.done).toBe(true);
    expect(JSON.parse(s.data.get(PROGRESS_KEY)!).version).toBe(1);
  });

  it('a corrupt store is backed up unchanged and named in the notice, then progress starts afresh', () => {
    const s = memoryStorage({ [PROGRESS_KEY]: '{"version":1,"exercises":{' });
    const loaded = loadProgress(s);
    expect(loaded.notice).toMatch(/could not be read: it is not valid JSON .*kept unchanged under "ebike-bondgraph-exercises.unreadable"/);
    expect(s.data.get(BACKUP_KEY)).toBe('{"version":1,"exercises":{');
    expect(loaded.readOnly).toBe(false);
    record(loaded.progress, 'dc-motor', 'states', { answer: 'p2 p6', correct: true });
    expect(saveProgress(s, loaded)).toBeUndefined();
    expect(s.data.get(BACKUP_KEY)).toBe('{"version":1,"exercises":{');
  });

  it('a store from a newer version, or one whose backup cannot be written, is never overwritten', () => {
    const newer = JSON.stringify({ version: 2, exercises: {} });
    const s = memoryStorage({ [PROGRESS_KEY]: newer });
    expect(loadProgress(s).notice).toContain('newer version of this page (format 2; this page reads 1)');
    expect(s.data.get(BACKUP_KEY)).toBe(newer);
    const full = memoryStorage({ [PROGRESS_KEY]: 'not json' }, [BACKUP_KEY]);
    const loaded = loadProgress(full);
    expect(loaded.readOnly).toBe(true);
    expect(loaded.notice).toMatch(/could not be backed up \(QuotaExceededError.*left untouched .*will not be saved/);
    record(loaded.progress, 'dc-motor', 'states', { answer: 'p2', correct: false });
    expect(saveProgress(full, loaded)).toMatch(/not being saved/);
    expect(full.data.get(PROGRESS_KEY)).toBe('not json');
  });

  it('malformed entries are dropped by name, the rest kept, the original backed up', () => {
    const text = JSON.stringify({ version: 1, exercises: { 'dc-motor': { states: { done: true, attempts: 1, hints: 0 }, 'causality-1': { done: 'yes' } }, regen: 5 } });
    const s = memoryStorage({ [PROGRESS_KEY]: text });
    const loaded = loadProgress(s);
    expect(loaded.notice).toMatch(/Part of the saved exercise progress could not be read: 2 entries were malformed \(dc-motor \/ causality-1, exercise regen\)/);
    expect(loaded.progress.get('dc-motor')!.get('states')!.done).toBe(true);
    expect(s.data.get(BACKUP_KEY)).toBe(text);
    expect(progressToJson(loaded.progress)).toBe(JSON.stringify({ version: 1, exercises: { 'dc-motor': { states: { done: true, attempts: 1, hints: 0 } } } }));
  });
});

describe('textbook exercises (graphs from src/sim/bondgraph/textbook)', () => {
  /** Eigenvalues of a small real matrix, independent of eigen.ts: Faddeev–LeVerrier, then Durand–Kerner. */
  function eigenvaluesByHand(A: number[][]): { re: number; im: number }[] {
    const n = A.length;
    const mul = (X: number[][], Y: number[][]) => X.map((r) => Y[0].map((_, j) => r.reduce((s, x, k) => s + x * Y[k][j], 0)));
    const c = [1];
    let M = A.map((r) => r.map(() => 0));
    for (let k = 1; k <= n; k++) {
      M = mul(A, M).map((r, i) => r.map((x, j) => x + (i === j ? c[k - 1] : 0)));
      const AM = mul(A, M);
      c.push(-AM.reduce((s, r, i) => s + r[i], 0) / k);
    }
    type C = { re: number; im: number };
    const cm = (a: C, b: C): C => ({ re: a.re * b.re - a.im * b.im, im: a.re * b.im + a.im * b.re });
    const cd = (a: C, b: C): C => {
      const d = b.re * b.re + b.im * b.im;
      return { re: (a.re * b.re + a.im * b.im) / d, im: (a.im * b.re - a.re * b.im) / d };
    };
    const poly = (z: C) => c.reduce<C>((acc, ck) => ({ re: cm(acc, z).re + ck, im: cm(acc, z).im }), { re: 0, im: 0 });
    const scale = Math.max(...c.map((x, k) => (k ? Math.abs(x) ** (1 / k) : 0)));
    let roots: C[] = Array.from({ length: n }, (_, k) => ({ re: scale * 0.4 * Math.cos(2.3 * k + 0.4), im: scale * 0.9 * Math.sin(2.3 * k + 0.4) }));
    for (let it = 0; it < 2000; it++) {
      roots = roots.map((r, i) => {
        let den: C = { re: 1, im: 0 };
        roots.forEach((s, j) => {
          if (j !== i) den = cm(den, { re: r.re - s.re, im: r.im - s.im });
        });
        const step = cd(poly(r), den);
        return { re: r.re - step.re, im: r.im - step.im };
      });
    }
    return roots;
  }

  it('quarter-car: four states, the body equation from the spring and damper, the bounce decay within 20 %', () => {
    const p = prepared('quarter-car');
    expect(task(p, 'states').check('q2 p4 q7 p10').correct).toBe(true);
    expect(task(p, 'states').check('p4 p10').feedback).toContain('2 states are missing');
    // J_body: the suspension force e9 = q7/cs + bs·(v_wheel − v_body) drives the body.
    expect(task(p, 'equation-p10').check('q7/cs + bs*(p4/mu - p10/ms)').correct).toBe(true);
    expect(task(p, 'equation-p10').check('q7/cs - bs*(p4/mu - p10/ms)').correct).toBe(false);
    const v = (id: string) => Object.values(p.graph.elements.find((e) => e.id === id)!.parameters)[0];
    const [ct, mu, cs, bs, ms] = ['C2', 'I4', 'C7', 'R8', 'I10'].map(v);
    // The same equations by hand, states (q2, p4, q7, p10).
    const A = [
      [0, -1 / mu, 0, 0],
      [1 / ct, -bs / mu, -1 / cs, bs / ms],
      [0, 1 / mu, 0, -1 / ms],
      [0, bs / mu, 1 / cs, -bs / ms],
    ];
    const body = eigenvaluesByHand(A).sort((a, b) => Math.hypot(a.re, a.im) - Math.hypot(b.re, b.im))[0];
    const tau = -1 / body.re;
    // The engine's own τ (eigen.ts) and the hand-computed one agree closely, not just within the task's 20 %.
    expect(Math.abs(timeConstantTarget(p.stateSpace, 'p10')!.tau_s - tau) / tau).toBeLessThan(1e-6);
    const t = task(p, 'tau-p10');
    expect(t.check(String(tau)).correct).toBe(true);
    // The one-mass estimate 2·ms/bs (0.5 s) is inside the stated 20 %; 1.25 τ is not.
    expect(t.check(String((2 * ms) / bs)).correct).toBe(true);
    expect(t.check(String(1.25 * tau)).correct).toBe(false);
  });

  it('DC motor with a gear: the load in derivative causality, the reflected inertia Jm + n²·JL', () => {
    const p = prepared('dc-motor-gear');
    expect(task(p, 'states').check('p2 p6').correct).toBe(true);
    expect(task(p, 'states').check('p2 p6 p10').feedback).toContain('p10 is not a state: I10 is in derivative causality');
    const law = 'Jm*(Ke*p2/La - (bm + n^2*bL)*p6/Jm - n*e12)/(Jm + n^2*JL)';
    expect(task(p, 'equation-p6').check(law).correct).toBe(true);
    expect(task(p, 'equation-p6').check('Ke*p2/La - bm*p6/Jm - n*e12').correct).toBe(false);
    const v = (id: string) => Object.values(p.graph.elements.find((e) => e.id === id)!.parameters)[0];
    const [La, Ra, Ke, Jm, bm, n, JL, bL] = ['I2', 'R3', 'GY_ke', 'I6', 'R7', 'TF_gear', 'I10', 'R11'].map(v);
    const jEff = Jm + n * n * JL;
    const A = [
      [-Ra / La, -Ke / Jm],
      [(Jm * Ke) / (La * jEff), -(bm + n * n * bL) / jEff],
    ];
    const tr = A[0][0] + A[1][1];
    const det = A[0][0] * A[1][1] - A[0][1] * A[1][0];
    const slow = (tr + Math.sqrt(tr * tr - 4 * det)) / 2;
    const t = task(p, 'tau-p6');
    expect(t.check(String(-1 / slow)).correct).toBe(true);
    expect(t.check(String((jEff * Ra) / (Ke * Ke))).correct).toBe(true);
    // Forgetting the load (Jm alone) is off by a factor of two.
    expect(t.check(String((Jm * Ra) / (Ke * Ke))).correct).toBe(false);
  });

  it('hydraulic line: four states and the orifice volume’s equation', () => {
    const p = prepared('hydraulic-line');
    expect(task(p, 'states').check('p3, q5, p8, q10').correct).toBe(true);
    // J_d: the flow in (p8/I8) less the orifice's, whose pressure is q10/C10.
    expect(task(p, 'equation-q10').check('p8/I8 - q10/(C10*R11)').correct).toBe(true);
    expect(task(p, 'equation-q10').check('p8/I8 - q10*R11/C10').correct).toBe(false);
  });
});
