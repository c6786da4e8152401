/**
 * The CVT position PID of chapter VII: editable gains and step, the thesis's gain
 * sets as presets, the step response plotted, and a table of the thesis's settling
 * times against the ones measured on the model. Every number comes from the wasm
 * actuator loop (src/sim/actuatorLoop.ts, the same C as `npm run pid`); this view only
 * reads the fields, shows refusals naming the field, and draws.
 */
import { ActuatorLoop, DEFAULT_DURATION_S, LoopInputError, type AdcBits, type StepConfig, type StepResult } from '../../sim/actuatorLoop.ts';
import type { EbikeCore } from '../../sim/wasm/ebikeCore.ts';
import { h } from './dom.ts';
import { PID_PRESETS, THESIS_STEP, type PidPreset } from './pidPresets.ts';
import { StepPlot } from './stepPlot.ts';

type Field = 'kp' | 'ki' | 'kd' | 'adcBits' | 'from_adc' | 'to_adc';
const LABELS: Record<Field, string> = { kp: 'Kp', ki: 'Ki', kd: 'Kd', adcBits: 'ADC resolution', from_adc: 'From (ADC)', to_adc: 'To (ADC)' };

export interface PidGains {
  kp: number;
  ki: number;
  kd: number;
}

export interface PidPanelOptions {
  /** Sends the gains to the connected board (an EB1 `P` line); undefined while none is connected. */
  sendGains?: (g: PidGains) => Promise<void> | void;
}

export class PidPanel {
  readonly el: HTMLElement;
  private loop: ActuatorLoop | undefined;
  private readonly inputs: Record<Exclude<Field, 'adcBits'>, HTMLInputElement>;
  private readonly bits: HTMLSelectElement;
  private readonly error: HTMLElement;
  private readonly plot: StepPlot;
  private readonly table: HTMLTableSectionElement;
  private readonly sendButton: HTMLButtonElement;
  private readonly sendNote: HTMLElement;
  private presetRows: { preset: PidPreset; result: StepResult }[] = [];
  private sendGains: PidPanelOptions['sendGains'];
  private lastGood: PidGains | undefined;

  /** firstShown: the presets run and the chart draws once it settles (the panel's view shown). */
  constructor(corePromise: Promise<EbikeCore>, firstShown: Promise<void> = Promise.resolve()) {
    const num = (field: Exclude<Field, 'adcBits'>, value: string, step: string) =>
      h('input', { type: 'number', step, value, 'data-testid': `pid-${field}`, name: field, 'aria-label': LABELS[field] });
    this.inputs = { kp: num('kp', '20', '1'), ki: num('ki', '0', '0.001'), kd: num('kd', '0', '1'), from_adc: num('from_adc', '100', '1'), to_adc: num('to_adc', '150', '1') };
    this.bits = h('select', { 'data-testid': 'pid-adc-bits', name: 'adcBits', 'aria-label': LABELS.adcBits },
      h('option', { value: '8', text: '8 bit (0–255)' }), h('option', { value: '10', text: '10 bit (0–1023)' }));
    this.error = h('p', { class: 'error', role: 'alert', 'data-testid': 'pid-error' });
    const plotEl = h('div', { class: 'pid-plot', 'data-testid': 'pid-plot' });
    this.plot = new StepPlot(plotEl);
    this.table = h('tbody');
    this.sendButton = h('button', { type: 'button', class: 'secondary', 'data-testid': 'pid-send', disabled: true, text: 'Send gains to the board' });
    this.sendNote = h('span', { class: 'hint', 'data-testid': 'pid-send-note' });

    const label = (field: Field, control: HTMLElement) => h('label', {}, LABELS[field], control);
    const presets = h('div', { class: 'pid-presets', role: 'group', 'aria-label': 'Thesis gain sets' },
      ...PID_PRESETS.map((p) => {
        const b = h('button', { type: 'button', class: 'secondary', 'data-testid': `pid-preset-${p.id}`, text: p.label });
        b.addEventListener('click', () => this.applyPreset(p));
        return b;
      }));
    const form = h('form', { class: 'pid-form', 'aria-label': 'PID gains and step' },
      label('kp', this.inputs.kp), label('ki', this.inputs.ki), label('kd', this.inputs.kd),
      label('adcBits', this.bits), label('from_adc', this.inputs.from_adc), label('to_adc', this.inputs.to_adc),
      h('button', { type: 'submit', 'data-testid': 'pid-run', text: 'Run step' }));
    const table = h('table', { class: 'pid-table', 'data-testid': 'pid-table' },
      h('caption', { text: `Settling time (±2 % band), overshoot and rise time (10–90 %). Presets at the thesis step (${THESIS_STEP.adcBits}-bit, ${THESIS_STEP.from_adc} → ${THESIS_STEP.to_adc}); "your gains" at the step above.` }),
      h('thead', {}, h('tr', {}, ...['gains', 'thesis (§7.1)', 'model settling', 'overshoot', 'rise time'].map((t) => h('th', { scope: 'col', text: t })))),
      this.table);
    this.el = h('section', { class: 'board-pid', 'aria-label': 'CVT position PID step response', 'data-testid': 'pid-panel' },
      h('h3', { text: 'CVT position PID — step response (chapter VII)' }),
      form, presets, this.error,
      h('div', { class: 'pid-send-row' }, this.sendButton, this.sendNote),
      h('div', { class: 'pid-body' }, plotEl, h('div', { class: 'pid-table-wrap' }, table)));

    form.addEventListener('submit', (e) => {
      e.preventDefault();
      this.run();
    });
    for (const input of [...Object.values(this.inputs)]) input.addEventListener('change', () => this.run());
    this.bits.addEventListener('change', () => this.rescaleStep());
    this.sendButton.addEventListener('click', () => void this.send());

    this.error.textContent = 'Loading the actuator loop…';
    Promise.all([corePromise, firstShown]).then(
      ([core]) => {
        this.loop = new ActuatorLoop(core, DEFAULT_DURATION_S);
        this.presetRows = PID_PRESETS.map((preset) => ({ preset, result: this.loop!.run({ ...preset, ...THESIS_STEP }, false).result }));
        this.error.textContent = '';
        this.run();
      },
      (e: Error) => (this.error.textContent = `The actuator loop could not be loaded: ${e.message}`),
    );
  }

  /** Enables "Send gains to the board" while a board is connected; else why not (a replay cannot hear). */
  setSendGains(send: PidPanelOptions['sendGains'], why = 'Connect a board to send it these gains (a P line).'): void {
    this.sendGains = send;
    this.sendButton.disabled = !send;
    this.sendNote.textContent = send ? '' : why;
  }

  applyPreset(p: PidPreset): void {
    this.inputs.kp.value = String(p.kp);
    this.inputs.ki.value = String(p.ki);
    this.inputs.kd.value = String(p.kd);
    this.run();
  }

  /** The same positions on the other scale: ×4 from 8 to 10 bits, as fw_adc8_to_bits does. */
  private rescaleStep(): void {
    const to10 = this.bits.value === '10';
    for (const input of [this.inputs.from_adc, this.inputs.to_adc]) {
      const v = Number(input.value);
      if (input.value.trim() !== '' && Number.isFinite(v)) input.value = String(to10 ? v * 4 : Math.round(v / 4));
    }
    this.run();
  }

  private readConfig(): StepConfig | { field: Field; message: string } {
    const values: Partial<Record<Field, number>> = {};
    for (const field of Object.keys(this.inputs) as Exclude<Field, 'adcBits'>[]) {
      const text = this.inputs[field].value.trim();
      const v = Number(text);
      // A number field reports '' for text it cannot parse, so the message cannot quote it.
      if (text === '' || !Number.isFinite(v)) return { field, message: 'is empty or not a number' };
      values[field] = v;
    }
    return { kp: values.kp!, ki: values.ki!, kd: values.kd!, adcBits: Number(this.bits.value) as AdcBits, from_adc: values.from_adc!, to_adc: values.to_adc! };
  }

  private fail(field: Field, message: string): void {
    this.error.textContent = `${LABELS[field]}: ${message}`;
    this.error.dataset.field = field;
    for (const [f, input] of Object.entries({ ...this.inputs, adcBits: this.bits })) input.toggleAttribute('aria-invalid', f === field);
  }

  /** Runs the user's step; refused input is reported and the last good plot stays. */
  run(): void {
    if (!this.loop) return;
    const c = this.readConfig();
    if ('message' in c) return this.fail(c.field, c.message);
    let out: ReturnType<ActuatorLoop['run']>;
    try {
      out = this.loop.run(c, true);
    } catch (e) {
      if (e instanceof LoopInputError && e.field in LABELS) return this.fail(e.field as Field, e.message);
      return this.fail('kp', `the loop refused these gains: ${(e as Error).message}`);
    }
    this.error.textContent = '';
    delete this.error.dataset.field;
    for (const input of [...Object.values(this.inputs), this.bits]) input.removeAttribute('aria-invalid');
    this.lastGood = { kp: c.kp, ki: c.ki, kd: c.kd };
    const label = `Kp ${c.kp}, Ki ${c.ki}, Kd ${c.kd}`;
    void this.plot.show({ series: out.series, from_adc: c.from_adc, to_adc: c.to_adc, adcBits: c.adcBits, settling_time_s: out.result.settling_time_s, label });
    this.renderTable(c, out.result);
    this.el.dataset.settlingS = String(out.result.settling_time_s);
  }

  private renderTable(c: StepConfig, mine: StepResult): void {
    const duration_s = DEFAULT_DURATION_S;
    const settle = (r: StepResult) => (r.settling_time_s >= duration_s ? `> ${duration_s} s (not settled)` : `${r.settling_time_s.toFixed(2)} s`);
    const row = (name: string, thesis: string, r: StepResult, testid: string, current: boolean) =>
      h('tr', { 'data-testid': testid, class: current ? 'current' : undefined },
        h('th', { scope: 'row', text: name }), h('td', { text: thesis }), h('td', { text: settle(r) }),
        h('td', { text: `${r.overshoot_pct.toFixed(1)} %` }), h('td', { text: r.rise_time_s === null ? '–' : `${r.rise_time_s.toFixed(2)} s` }));
    const same = (p: PidPreset) => p.kp === c.kp && p.ki === c.ki && p.kd === c.kd;
    this.table.replaceChildren(
      ...this.presetRows.map(({ preset, result }) => row(preset.label, preset.thesis_text, result, `pid-row-${preset.id}`, same(preset))),
      row(`Your gains: Kp ${c.kp}, Ki ${c.ki}, Kd ${c.kd} (${c.adcBits}-bit, ${c.from_adc} → ${c.to_adc})`, '–', mine, 'pid-row-user', true),
    );
  }

  private async send(): Promise<void> {
    if (!this.sendGains || !this.lastGood) return;
    try {
      await this.sendGains(this.lastGood);
      this.sendNote.textContent = `Sent Kp ${this.lastGood.kp}, Ki ${this.lastGood.ki}, Kd ${this.lastGood.kd}.`;
    } catch (e) {
      this.sendNote.textContent = `Not sent: ${(e as Error).message}`;
    }
  }
}
