/**
 * Guided exercises under the bond-graph panel: pick an exercise, see its graph with the strokes
 * got right so far, and answer its tasks one by one — the causal stroke of each bond, the states,
 * an equation, a time constant. Every verdict and hint comes from the exercise engine
 * (src/sim/bondgraph/exercises), which checks against the causality procedure, the derivation and
 * the eigenvalues; this view only shows them and keeps the progress in localStorage (progress.ts:
 * versioned, and an unreadable store is backed up and named in a notice, never dropped silently).
 *
 * Graph files and answers are text: everything goes into the DOM as text nodes (dom.ts).
 */
import { docFromGraph } from '../../sim/bondgraph/editableGraph.ts';
import { EXERCISES, type Exercise } from '../../sim/bondgraph/exercises/catalogue.ts';
import type { PreparedExercise, PreparedTask } from '../../sim/bondgraph/exercises/prepare.ts';
import { loadProgress, record, saveProgress, type LoadedProgress, type ProgressStorage, type TaskProgress } from '../../sim/bondgraph/exercises/progress.ts';
import { parseBondGraph } from '../../sim/bondgraph/parse.ts';
import type { BondGraph } from '../../sim/bondgraph/types.ts';
import { h } from './dom.ts';
import { fetchShipped } from './graphStore.ts';
import { BondGraphSvg } from './svgView.ts';

/**
 * The checking engine (with mathjs for the eigenvalues) and the textbook graphs load when the
 * exercises are first opened, not with the page: the page's start-up and the panel's long-task
 * budget do not pay for a view most visits never open.
 */
let engine: Promise<typeof import('../../sim/bondgraph/exercises/prepare.ts')> | undefined;
const loadEngine = () => (engine ??= import('../../sim/bondgraph/exercises/prepare.ts'));

const TASK_GROUPS: Record<PreparedTask['kind'], string> = {
  causality: 'Causality, bond by bond',
  states: 'The states',
  equation: 'An equation',
  timeConstant: 'A time constant',
};

async function graphFor(ex: Exercise): Promise<BondGraph> {
  if (ex.source === 'textbook') {
    const t = (await import('../../sim/bondgraph/textbook/index.ts')).textbookGraph(ex.graph);
    if (!t) throw new Error(`textbook graph ${ex.graph} is not there`);
    return parseBondGraph(t.json, `${ex.graph}.json`);
  }
  return parseBondGraph(JSON.parse(await fetchShipped(ex.graph)), `${ex.graph}.json`);
}

/** Mounts the exercises into `parent` (appended); returns what removes them again. */
export function mountExercisesView(parent: HTMLElement, storage: ProgressStorage = localStorage): () => void {
  const loaded: LoadedProgress = loadProgress(storage);
  const select = h('select', { 'data-testid': 'bg-ex-select', 'aria-label': 'Exercise' });
  const notice = h('p', { class: 'bg-message error', 'data-testid': 'bg-ex-notice', role: 'alert' });
  const intro = h('p', { class: 'hint', 'data-testid': 'bg-ex-intro' });
  const summary = h('p', { 'data-testid': 'bg-ex-progress', 'aria-live': 'polite' });
  const reset = h('button', { type: 'button', class: 'secondary', 'data-testid': 'bg-ex-reset' }, 'Start this exercise again');
  const tasksEl = h('div', { class: 'bg-ex-tasks', 'data-testid': 'bg-ex-tasks' });
  const svg = new BondGraphSvg(() => undefined);
  // The panel's own drawing is "bg-svg"; this one must not answer to its selectors.
  svg.el.setAttribute('data-testid', 'bg-ex-svg');
  const diagram = h('div', { class: 'bg-diagram' }, svg.el);
  diagram.style.contain = 'content';
  const root = h(
    'details',
    { class: 'bg-exercises', 'data-testid': 'bg-exercises' },
    h('summary', {}, h('strong', {}, 'Exercises'), ' — assign causality, name the states, write an equation, predict a time constant; each answer is checked by the engine'),
    h('div', { class: 'bg-head' }, h('label', { class: 'inline' }, 'Exercise ', select), reset),
    intro,
    summary,
    diagram,
    tasksEl,
  );
  // The notice sits outside the folded exercises: a store that could not be read is said at once.
  parent.append(notice, root);

  const messages: string[] = loaded.notice ? [loaded.notice] : [];
  const showNotice = () => {
    notice.textContent = messages.join(' ');
    notice.hidden = messages.length === 0;
  };
  showNotice();

  let current: PreparedExercise | undefined;
  let generation = 0;
  let disposed = false;

  const tasksOf = (id: string) => loaded.progress.get(id);
  const doneCount = (ex: Exercise, total?: number) => {
    const t = tasksOf(ex.id);
    const done = t ? [...t.values()].filter((x) => x.done).length : 0;
    return total === undefined ? `${done} done` : `${done} of ${total} done`;
  };

  function save(): void {
    const problem = saveProgress(storage, loaded);
    const i = messages.findIndex((m) => m.startsWith('Exercise progress: '));
    if (i >= 0) messages.splice(i, 1);
    if (problem) messages.push(`Exercise progress: ${problem}.`);
    showNotice();
  }

  function fillSelect(): void {
    select.replaceChildren(...EXERCISES.map((ex) => h('option', { value: ex.id }, `${ex.title} (${doneCount(ex, ex.id === current?.exercise.id ? current.tasks.length : undefined)})`)));
    select.value = current?.exercise.id ?? loaded.selected ?? EXERCISES[0].id;
  }

  function paintProgress(): void {
    if (!current) return;
    const t = tasksOf(current.exercise.id);
    const done = current.tasks.filter((x) => t?.get(x.id)?.done).length;
    summary.textContent = `${done} of ${current.tasks.length} tasks done${done === current.tasks.length ? ' — exercise complete' : ''}.`;
    summary.dataset.done = String(done);
    summary.dataset.total = String(current.tasks.length);
    // The drawing shows the strokes got right, and the storages those steps made dependent.
    const stroked = new Set<number>();
    for (const task of current.tasks) if (task.kind === 'causality' && t?.get(task.id)?.done) stroked.add(Number(task.id.slice('causality-'.length)));
    const derivative = new Set(current.causality.log.filter((s) => s.step === 'storage-derivative' && stroked.has(s.bond)).map((s) => s.element));
    svg.showCausality(stroked, undefined, derivative);
    const selected = select.value;
    fillSelect();
    select.value = selected;
  }

  function taskRow(ex: PreparedExercise, task: PreparedTask): HTMLElement {
    const id = task.id;
    const saved: TaskProgress | undefined = tasksOf(ex.exercise.id)?.get(id);
    let input: HTMLSelectElement | HTMLInputElement;
    if (task.choices) {
      input = h('select', { 'data-testid': `bg-ex-answer-${id}`, 'aria-label': `Answer: ${task.prompt}` }, h('option', { value: '' }, 'choose the end…'), ...task.choices.map((c) => h('option', { value: c.value }, c.label)));
    } else {
      input = h('input', { type: 'text', 'data-testid': `bg-ex-answer-${id}`, 'aria-label': `Answer: ${task.prompt}`, autocomplete: 'off', spellcheck: 'false', size: task.kind === 'equation' ? 48 : 24 });
    }
    if (saved?.answer !== undefined) input.value = saved.answer;
    const check = h('button', { type: 'button', 'data-testid': `bg-ex-check-${id}` }, 'Check');
    const hintButton = h('button', { type: 'button', class: 'secondary', 'data-testid': `bg-ex-hint-${id}` }, 'Hint');
    const feedback = h('p', { class: 'bg-ex-feedback', 'data-testid': `bg-ex-feedback-${id}`, 'aria-live': 'polite' });
    const hint = h('p', { class: 'hint bg-ex-hint', 'data-testid': `bg-ex-hinttext-${id}` });
    hint.hidden = true;
    const counts = h('span', { class: 'hint', 'data-testid': `bg-ex-counts-${id}` });
    const row = h(
      'li',
      { 'data-task': id, 'data-kind': task.kind },
      h('p', {}, task.prompt),
      task.help ? h('p', { class: 'hint' }, task.help) : undefined,
      h('div', { class: 'bg-walk-buttons' }, input, check, hintButton, counts),
      feedback,
      hint,
    );
    const paint = (p: TaskProgress | undefined) => {
      row.dataset.done = String(!!p?.done);
      counts.textContent = p ? `${p.done ? '✓ done · ' : ''}${p.attempts} attempt${p.attempts === 1 ? '' : 's'}${p.hints ? ` · ${p.hints} hint${p.hints === 1 ? '' : 's'}` : ''}` : '';
    };
    const showResult = (r: { correct: boolean; feedback: string }) => {
      feedback.textContent = r.feedback;
      feedback.dataset.correct = String(r.correct);
      feedback.classList.toggle('error', !r.correct);
    };
    paint(saved);
    // A reload shows the verdict on the answer kept (checking is deterministic and records nothing).
    if (saved?.answer) showResult(task.check(saved.answer));
    check.addEventListener('click', () => {
      const answer = input.value;
      if (answer.trim() === '') {
        showResult({ correct: false, feedback: task.choices ? 'Choose one end of the bond first.' : 'Write an answer first.' });
        return;
      }
      const r = task.check(answer);
      showResult(r);
      paint(record(loaded.progress, ex.exercise.id, id, { answer, correct: r.correct }));
      save();
      paintProgress();
    });
    if (input instanceof HTMLInputElement) {
      input.addEventListener('keydown', (e) => {
        if (e.key === 'Enter') check.click();
      });
    }
    hintButton.addEventListener('click', () => {
      hint.textContent = task.hint().text;
      hint.hidden = false;
      paint(record(loaded.progress, ex.exercise.id, id, 'hint'));
      save();
    });
    return row;
  }

  function render(ex: PreparedExercise): void {
    current = ex;
    intro.textContent = ex.exercise.intro;
    const strokes = new Map(ex.causality.bonds.map((b) => [b.number, b.strokeAt]));
    svg.render(docFromGraph(ex.graph), strokes, ex.graph.name, () => paintProgress());
    const groups = new Map<PreparedTask['kind'], PreparedTask[]>();
    for (const t of ex.tasks) groups.set(t.kind, [...(groups.get(t.kind) ?? []), t]);
    tasksEl.replaceChildren(
      ...[...groups].map(([kind, list]) => h('section', { 'data-group': kind }, h('h4', {}, TASK_GROUPS[kind]), h('ol', {}, ...list.map((t) => taskRow(ex, t))))),
    );
    paintProgress();
  }

  async function open(id: string): Promise<void> {
    const ex = EXERCISES.find((e) => e.id === id) ?? EXERCISES[0];
    const mine = ++generation;
    let prepared: PreparedExercise;
    try {
      const [{ prepareExercise }, graph] = await Promise.all([loadEngine(), graphFor(ex)]);
      prepared = prepareExercise(ex, graph);
    } catch (e) {
      if (mine !== generation || disposed) return;
      messages.push(`${ex.title} could not be opened: ${(e as Error).message}.`);
      showNotice();
      return;
    }
    if (mine !== generation || disposed) return;
    if (loaded.selected !== ex.id) {
      loaded.selected = ex.id;
      save();
    }
    render(prepared);
  }

  const onChange = () => {
    if (root.open) void open(select.value);
    else {
      loaded.selected = select.value;
      save();
    }
  };
  const onToggle = () => {
    if (root.open && current?.exercise.id !== select.value) void open(select.value);
  };
  select.addEventListener('change', onChange);
  root.addEventListener('toggle', onToggle);
  // Two clicks, so one stray click does not clear an exercise's answers.
  let armed: ReturnType<typeof setTimeout> | undefined;
  const disarm = () => {
    clearTimeout(armed);
    armed = undefined;
    reset.textContent = 'Start this exercise again';
  };
  reset.addEventListener('click', () => {
    if (!current) return;
    if (!armed) {
      reset.textContent = 'Click again to clear this exercise’s answers';
      armed = setTimeout(disarm, 4000);
      return;
    }
    disarm();
    loaded.progress.delete(current.exercise.id);
    save();
    render(current);
  });
  fillSelect();
  summary.textContent = 'Loading the exercise…';

  return () => {
    disposed = true;
    clearTimeout(armed);
    select.removeEventListener('change', onChange);
    root.removeEventListener('toggle', onToggle);
    root.remove();
    notice.remove();
  };
}
