/**
 * The sweep form: the base ride (a thesis scenario or a library route, the model, the road
 * model's preset, a regeneration strategy), the sampling (a grid, or a random or Latin-hypercube
 * sample with its count and seed), and the parameters with their values or ranges. It reads
 * itself into a SweepSpec, checked by the sweep engine's own planner, and says how many runs
 * that is; a mistake is shown at its row and nothing runs. Every value typed is checked as a point
 * would check it (sim/sweep/valueCheck.ts: a number inside the settings table's range, a known
 * name), the first bad one named with its position.
 */
import { isModelId, MODEL_IDS, MODELS, type ModelId } from '../../sim/models.ts';
import { PRESETS } from '../../sim/presets.ts';
import { LIBRARY_ROUTES } from '../../sim/routeLibrary.ts';
import { SCENARIOS } from '../../sim/scenarios.ts';
import { sweepSize, SweepSpecError } from '../../sim/sweep/plan.ts';
import { sweepRangeProblem, sweepValuesProblem, type SweepValueContext } from '../../sim/sweep/valueCheck.ts';
import { SPECIAL_AXES, type SweepAxis, type SweepBase, type SweepRange, type SweepSpec } from '../../sim/sweep/types.ts';
import { BUILTIN_STRATEGY_IDS, parseRule, RuleError } from '../../sim/rules/index.ts';
import { parseStrategy } from '../../sim/strategies/strategySpec.ts';
import { modelTakesInput, rowForModel } from '../../sim/sweep/modelSwitch.ts';
import { h } from '../board/dom.ts';
import { axisText, parseAxisValues, parseRange } from './axisText.ts';
import { NO_RIDE_ROUTE, RIDE_ROUTE_ID } from './rideRoute.ts';

const RIDE_ROUTE_OPTION = `route:${RIDE_ROUTE_ID}`;

/** Strategy names the form suggests: the built-ins (with parameters, e.g. descent:2%) and the custom rule. */
export const STRATEGY_SUGGESTIONS = [...BUILTIN_STRATEGY_IDS.filter((id) => id !== 'keypad'), 'keypad:0.5/1.5', 'above-speed:12', 'descent:2%', 'speed-limit:15', 'rule:mine'];
/** The form's custom rule is the spec's rules.mine, ridden by strategy rule:mine. */
export const FORM_RULE_NAME = 'mine';
/** The form refuses to start a sweep bigger than this (the engine's own limit is far above). */
export const MAX_PAGE_SWEEP_POINTS = 100_000;

type Kind = 'grid' | 'random' | 'lhs';

interface ParamRow {
  el: HTMLElement;
  name: HTMLSelectElement;
  values: HTMLInputElement;
  error: HTMLElement;
  /** What a model change did to the row (a setting switched to its equivalent). */
  note: HTMLElement;
}

const NON_NUMERIC = new Set<string>(['preset', 'route', 'scenario', 'strategy', 'model']);

export class SweepForm {
  readonly el: HTMLElement;
  private readonly ride = h('select', { 'data-testid': 'explore-ride' });
  private readonly model = h('select', { 'data-testid': 'explore-model' });
  private readonly preset = h('select', { 'data-testid': 'explore-preset' });
  private readonly strategy = h('input', { type: 'text', list: 'explore-strategies', placeholder: '(the model\'s own)', 'data-testid': 'explore-strategy' });
  private readonly rule = h('textarea', { rows: 2, cols: 60, spellcheck: 'false', placeholder: 'grade < -1.5% and speed > 12 mph -> regen 8 A', 'data-testid': 'explore-rule' });
  private readonly ruleError = h('p', { class: 'error field-error', role: 'alert', 'data-testid': 'explore-rule-error' });
  private readonly strategyError = h('p', { class: 'error field-error', role: 'alert', 'data-testid': 'explore-strategy-error' });
  private readonly kind = h('select', { 'data-testid': 'explore-kind' });
  private readonly count = h('input', { type: 'number', min: 1, step: 1, value: 200, 'data-testid': 'explore-count' });
  private readonly seed = h('input', { type: 'number', step: 1, value: 1, 'data-testid': 'explore-seed' });
  private readonly rows: ParamRow[] = [];
  private readonly rowsEl = h('div', { class: 'explore-params', 'data-testid': 'explore-params' });
  readonly size = h('p', { class: 'hint', 'data-testid': 'explore-size', 'aria-live': 'polite' });
  private readonly sampleFields = h('div', { class: 'explore-sample-fields' });

  /** rideRouteName: the name of the ride's drawn or imported route, if it has one (offered as a ride). */
  constructor(
    private readonly onChange: () => void,
    private readonly rideRouteName: () => string | undefined = () => undefined,
  ) {
    for (const s of SCENARIOS) this.ride.add(new Option(`scenario: ${s.title}`, `scenario:${s.id}`));
    for (const r of LIBRARY_ROUTES) this.ride.add(new Option(`route: ${r.label}`, `route:${r.id}`));
    this.refreshRideRoute();
    // The ride's route can change while this view is mounted: the list is brought up to date as it is opened.
    for (const type of ['focus', 'pointerdown']) this.ride.addEventListener(type, () => this.refreshRideRoute());
    for (const id of MODEL_IDS) this.model.add(new Option(MODELS[id].label, id));
    for (const p of PRESETS) this.preset.add(new Option(p.label, p.id));
    this.kind.add(new Option('grid (every combination)', 'grid'));
    this.kind.add(new Option('random sample', 'random'));
    this.kind.add(new Option('Latin hypercube sample', 'lhs'));
    const datalist = h('datalist', { id: 'explore-strategies' }, ...STRATEGY_SUGGESTIONS.map((s) => h('option', { value: s })));
    this.sampleFields.append(h('label', {}, 'runs', this.count), h('label', {}, 'seed', this.seed));
    const add = h('button', { type: 'button', class: 'secondary', 'data-testid': 'explore-add-param', text: '+ parameter' });
    add.addEventListener('click', () => {
      this.addRow('gear_ratio', '1.2:4.6:0.2');
      this.changed();
    });
    this.el = h(
      'fieldset',
      { class: 'explore-form' },
      h('legend', { text: 'Sweep' }),
      h('div', { class: 'explore-base' }, h('label', {}, 'Ride', this.ride), h('label', {}, 'Model', this.model), h('label', {}, 'Preset (road model)', this.preset), h('label', {}, 'Regeneration strategy', this.strategy), datalist),
      this.strategyError,
      h('details', { class: 'explore-rule' }, h('summary', { text: `Custom rule (strategy rule:${FORM_RULE_NAME}; docs/rules.md)` }), this.rule, this.ruleError),
      h('div', { class: 'explore-base' }, h('label', {}, 'Sampling', this.kind), this.sampleFields),
      h('p', { class: 'hint', text: 'Values, in the setting\'s own units (the name ends in its unit: rider_weight_n in N, rider_mass_kg in kg): a list (60, 80, 100 or off, always) or from:to:step (50:120:5). Random and Latin-hypercube samples take lo:hi for numbers; lists are crossed with every sample.' }),
      this.rowsEl,
      add,
      this.size,
    );
    for (const c of [this.ride, this.preset, this.kind, this.count, this.seed]) c.addEventListener('change', () => this.changed());
    this.model.addEventListener('change', () => this.modelChanged());
    this.strategy.addEventListener('change', () => this.changed());
    this.rule.addEventListener('change', () => this.changed());
    this.fill(defaultSpec());
  }

  /**
   * The option for the ride's drawn or imported route, named as it is now. Chosen and then gone (the
   * ride went back to a library route), it stays, marked, and read() refuses it: nothing is swapped silently.
   */
  refreshRideRoute(keep = false): void {
    const name = this.rideRouteName();
    let option = [...this.ride.options].find((o) => o.value === RIDE_ROUTE_OPTION);
    if (!name && !keep && option && this.ride.value !== RIDE_ROUTE_OPTION) return option.remove();
    if (!name && !keep && !option) return;
    if (!option) this.ride.add((option = new Option('', RIDE_ROUTE_OPTION)));
    option.text = name ? `route: the ride's drawn or imported route (${name})` : 'route: the ride\'s drawn or imported route (none now)';
  }

  private get modelNow() {
    return MODELS[this.model.value as keyof typeof MODELS] ?? MODELS.road;
  }

  private paramNames(): string[] {
    const model = this.modelNow;
    // The thesis variants take rider_mass_kg as a weight m·g (settingValue.ts), so it is offered there too.
    const extra = model.id === 'road' ? [] : ['rider_mass_kg'];
    return [...SPECIAL_AXES, ...model.settings.map((s) => s.name).filter((n) => n !== 'model_variant' && n !== 'drive_mode'), ...extra];
  }

  /** The select's options: the model's inputs, and the row's own name if the model does not read it (flagged by read()). */
  private fillNames(select: HTMLSelectElement, name: string): void {
    select.replaceChildren(...this.paramNames().map((n) => new Option(n, n)));
    if (![...select.options].some((o) => o.value === name)) select.add(new Option(`${name} (not read by this model)`, name));
    select.value = name;
  }

  /** Every row's setting list rebuilt for the new model; a setting it does not read is switched to its equivalent or flagged. */
  private modelChanged(): void {
    const model = this.modelNow;
    for (const r of this.rows) {
      const next = rowForModel(model, r.name.value, r.values.value);
      this.fillNames(r.name, next.name);
      r.values.value = next.values;
      r.note.textContent = next.kind === 'switched' ? next.note : '';
    }
    this.changed();
  }

  private addRow(name: string, values: string): void {
    const k = this.rows.length;
    const select = h('select', { 'data-testid': `explore-param-name-${k}`, 'aria-label': `parameter ${k + 1}` });
    this.fillNames(select, name);
    const input = h('input', { type: 'text', value: values, 'data-testid': `explore-param-values-${k}`, 'aria-label': `values of parameter ${k + 1}` });
    const error = h('p', { class: 'error field-error', role: 'alert', 'data-testid': `explore-param-error-${k}` });
    const note = h('p', { class: 'hint', 'aria-live': 'polite', 'data-testid': `explore-param-note-${k}` });
    const remove = h('button', { type: 'button', class: 'secondary small', 'aria-label': `remove parameter ${k + 1}`, text: '×' });
    const el = h('div', { class: 'explore-param' }, select, input, remove, error, note);
    const row = { el, name: select, values: input, error, note };
    remove.addEventListener('click', () => {
      this.rows.splice(this.rows.indexOf(row), 1);
      el.remove();
      this.changed();
    });
    select.addEventListener('change', () => {
      note.textContent = '';
      this.changed();
    });
    input.addEventListener('input', () => this.changed());
    this.rows.push(row);
    this.rowsEl.append(el);
  }

  private changed(): void {
    this.preset.disabled = this.model.value !== 'road';
    this.sampleFields.hidden = this.kind.value === 'grid';
    const r = this.read();
    this.size.classList.toggle('error', typeof r === 'string');
    this.size.textContent = typeof r === 'string' ? r : `${r.points.toLocaleString('en-US')} run${r.points === 1 ? '' : 's'}`;
    this.onChange();
  }

  /** The spec the form describes and its size, or what is wrong (also shown at the row). */
  read(): { spec: SweepSpec; points: number } | string {
    for (const r of this.rows) {
      r.error.textContent = '';
      r.values.removeAttribute('aria-invalid');
    }
    this.count.removeAttribute('aria-invalid');
    this.seed.removeAttribute('aria-invalid');
    const [what, id] = this.ride.value.split(':');
    const rideRoute = this.rideRouteName() !== undefined;
    if (this.ride.value === RIDE_ROUTE_OPTION && !rideRoute) return NO_RIDE_ROUTE;
    const base: SweepBase = { [what]: id, model: this.model.value };
    if (this.model.value === 'road') base.preset = this.preset.value;
    if (this.strategy.value.trim()) base.strategy = this.strategy.value.trim();
    this.strategyError.textContent = this.ruleError.textContent = '';
    this.strategy.removeAttribute('aria-invalid');
    this.rule.removeAttribute('aria-invalid');
    const rules: Record<string, string> = {};
    if (this.rule.value.trim()) {
      try {
        parseRule(this.rule.value);
      } catch (e) {
        const message = e instanceof RuleError ? e.message : String(e);
        this.ruleError.textContent = message;
        this.rule.setAttribute('aria-invalid', 'true');
        return `custom rule: ${message}`;
      }
      rules[FORM_RULE_NAME] = this.rule.value;
    }
    if (base.strategy) {
      try {
        parseStrategy(base.strategy);
        if (base.strategy.startsWith('rule:') && !(base.strategy.slice(5) in rules)) throw new Error(`${base.strategy}: write the rule under "Custom rule" (it is rule:${FORM_RULE_NAME})`);
      } catch (e) {
        this.strategyError.textContent = (e as Error).message;
        this.strategy.setAttribute('aria-invalid', 'true');
        return (e as Error).message;
      }
    }
    const kind = this.kind.value as Kind;
    const axes: SweepAxis[] = [];
    const ranges: SweepRange[] = [];
    const parsedRows: (SweepAxis | SweepRange)[] = [];
    const modelValues = this.rows.find((r) => r.name.value === 'model')?.values.value;
    const swept = modelValues === undefined ? undefined : parseAxisValues(modelValues);
    const models = Array.isArray(swept) ? swept.filter((m): m is ModelId => typeof m === 'string' && isModelId(m)).map((m) => MODELS[m]) : [this.modelNow];
    for (const [k, r] of this.rows.entries()) {
      const name = r.name.value;
      const unread = models.find((m) => !modelTakesInput(m, name));
      if (unread) return this.rowError(k, `${name} is not read by the ${unread.id} model: choose one of its settings`);
      const sampled = kind !== 'grid' && !NON_NUMERIC.has(name) && name !== 'drive_mode' && /^\s*[^,]+:[^,:]+\s*$/.test(r.values.value);
      const parsed = sampled ? parseRange(r.values.value) : parseAxisValues(r.values.value);
      if (typeof parsed === 'string') return this.rowError(k, parsed);
      parsedRows.push(Array.isArray(parsed) ? { name, values: parsed } : { name, ...parsed });
    }
    if (this.rows.length === 0) return 'add a parameter to sweep';
    // Every value as a point would check it, before anything runs; a model axis's models are the ones ridden.
    const modelAxis = parsedRows.find((p): p is SweepAxis => p.name === 'model' && 'values' in p);
    const ridden = modelAxis ? modelAxis.values.filter((m): m is ModelId => typeof m === 'string' && isModelId(m)) : [this.model.value as ModelId];
    const ctx: SweepValueContext = { models: ridden.map((m) => MODELS[m]), routeIds: [...LIBRARY_ROUTES.map((r) => r.id), ...(rideRoute ? [RIDE_ROUTE_ID] : [])], ruleNames: Object.keys(rules) };
    for (const [k, p] of parsedRows.entries()) {
      const problem = 'values' in p ? sweepValuesProblem(p.name, p.values, ctx) : sweepRangeProblem(p.name, p.lo, p.hi, ctx);
      if (problem) return this.rowError(k, problem);
      if ('values' in p) axes.push(p);
      else ranges.push(p);
    }
    let sampling: SweepSpec['sampling'];
    if (kind === 'grid') sampling = { kind, axes };
    else {
      if (ranges.length === 0) return 'a random or Latin-hypercube sample needs at least one lo:hi range';
      // Number('') is 0: an emptied field would be a count or seed nobody typed.
      const count = this.count.value.trim() === '' ? NaN : Number(this.count.value);
      const seed = this.seed.value.trim() === '' ? NaN : Number(this.seed.value);
      if (!Number.isInteger(count) || count < 1) return this.sampleError(this.count, `runs: "${this.count.value}" is not a whole number ≥ 1`);
      if (!Number.isInteger(seed)) return this.sampleError(this.seed, `seed: "${this.seed.value}" is not a whole number (the same seed gives the same sample)`);
      sampling = { kind, ranges, count, seed, ...(axes.length ? { fixed: axes } : {}) };
    }
    const spec: SweepSpec = { version: 1, base, sampling, ...(Object.keys(rules).length ? { rules } : {}) };
    try {
      const points = sweepSize(spec);
      if (points > MAX_PAGE_SWEEP_POINTS) return `${points.toLocaleString('en-US')} runs: the page runs at most ${MAX_PAGE_SWEEP_POINTS.toLocaleString('en-US')} (use the CLI's sweep with --shard for more)`;
      return { spec, points };
    } catch (e) {
      if (e instanceof SweepSpecError) {
        const m = /\[(\d+)\]/.exec(e.field);
        if (m && kind === 'grid') return this.rowError(Number(m[1]), e.message);
        return e.message;
      }
      throw e;
    }
  }

  private sampleError(field: HTMLInputElement, message: string): string {
    field.setAttribute('aria-invalid', 'true');
    return message;
  }

  private rowError(k: number, message: string): string {
    const r = this.rows[k];
    if (r) {
      r.error.textContent = message;
      r.values.setAttribute('aria-invalid', 'true');
    }
    return `parameter ${k + 1} (${r?.name.value}): ${message}`;
  }

  /** The form as a spec describes it (a share link, an imported sweep). */
  fill(spec: SweepSpec): void {
    const b = spec.base;
    if (b.route === RIDE_ROUTE_ID) this.refreshRideRoute(true);
    this.ride.value = b.scenario ? `scenario:${b.scenario}` : `route:${b.route ?? LIBRARY_ROUTES[0].id}`;
    this.model.value = b.model ?? (b.scenario ? 'thesis' : 'road');
    if (b.preset) this.preset.value = b.preset;
    this.strategy.value = b.strategy ?? '';
    this.rule.value = spec.rules?.[FORM_RULE_NAME] ?? '';
    this.kind.value = spec.sampling.kind;
    for (const r of this.rows) r.el.remove();
    this.rows.length = 0;
    if (spec.sampling.kind === 'grid') {
      for (const a of spec.sampling.axes) this.addRow(a.name, axisText(a.values));
    } else {
      this.count.value = String(spec.sampling.count);
      this.seed.value = String(spec.sampling.seed);
      for (const r of spec.sampling.ranges) this.addRow(r.name, `${r.lo}:${r.hi}`);
      for (const a of spec.sampling.fixed ?? []) this.addRow(a.name, axisText(a.values));
    }
    this.changed();
  }
}

/** The form's first sweep: the thesis's scenario 3 by rider weight, with and without regeneration (its "lighter bike goes further"). */
export function defaultSpec(): SweepSpec {
  return {
    version: 1,
    base: { scenario: 'thesis-s3-regen', model: 'thesis' },
    sampling: { kind: 'grid', axes: [{ name: 'rider_weight_n', values: [500, 600, 700, 800, 900, 1000] }, { name: 'drive_mode', values: ['battery', 'regen'] }] },
  };
}
