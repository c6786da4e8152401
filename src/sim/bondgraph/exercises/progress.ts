/**
 * Exercise progress kept in the browser (localStorage), versioned: {"version": 1, "selected"?:
 * exerciseId, "exercises": {exerciseId: {taskId: {done, attempts, hints, answer?}}}}. Reading never throws and never loses
 * what was there: a store that is not JSON, has the wrong shape, or was written by a newer version
 * is copied, unchanged, to BACKUP_KEY before anything new is written, and `notice` says so. If that
 * copy cannot be made (storage full or blocked) the progress of this visit is not saved at all
 * (`readOnly`), since saving would overwrite the only copy. Entries of the right version that are
 * malformed one by one are dropped by name, the rest kept, and the whole text backed up as well.
 *
 * Limits: the stored text is read only up to MAX_STORED_CHARS (a store that large is not ours);
 * answers are kept up to MAX_ANSWER_CHARS each.
 */

export const PROGRESS_KEY = 'ebike-bondgraph-exercises';
export const BACKUP_KEY = 'ebike-bondgraph-exercises.unreadable';
export const PROGRESS_VERSION = 1;
export const MAX_STORED_CHARS = 200_000;
export const MAX_ANSWER_CHARS = 500;

export interface TaskProgress {
  done: boolean;
  attempts: number;
  hints: number;
  /** The last answer given, so a reload shows it. */
  answer?: string;
}

/** Progress by exercise id, then by task id. Maps: ids come from data and may be "__proto__". */
export type Progress = Map<string, Map<string, TaskProgress>>;

export interface LoadedProgress {
  progress: Progress;
  /** The exercise open last time. */
  selected?: string;
  /** What was wrong with the stored progress and where it was kept; undefined when all was well. */
  notice?: string;
  /** Saving is off for this visit: the unreadable store could not be backed up. */
  readOnly: boolean;
}

/** The part of the Web Storage API used here (a test passes its own). */
export type ProgressStorage = Pick<Storage, 'getItem' | 'setItem' | 'removeItem'>;

const isCount = (x: unknown): x is number => typeof x === 'number' && Number.isInteger(x) && x >= 0 && x <= 1e9;

function readTask(raw: unknown): TaskProgress | undefined {
  if (raw === null || typeof raw !== 'object' || Array.isArray(raw)) return undefined;
  const r = raw as Record<string, unknown>;
  if (typeof r.done !== 'boolean' || !isCount(r.attempts) || !isCount(r.hints)) return undefined;
  if (r.answer !== undefined && (typeof r.answer !== 'string' || r.answer.length > MAX_ANSWER_CHARS)) return undefined;
  return { done: r.done, attempts: r.attempts, hints: r.hints, ...(typeof r.answer === 'string' ? { answer: r.answer } : {}) };
}

const ownEntries = (o: object) => Object.keys(o).map((k) => [k, (o as Record<string, unknown>)[k]] as const);

/** Parses stored text; a string says why it cannot be used at all. */
function parse(text: string): { progress: Progress; dropped: string[]; selected?: string } | string {
  if (text.length > MAX_STORED_CHARS) return `it is ${text.length.toLocaleString('en-US')} characters, over the ${MAX_STORED_CHARS.toLocaleString('en-US')} this store can be`;
  let raw: unknown;
  try {
    raw = JSON.parse(text);
  } catch (e) {
    return `it is not valid JSON (${(e as Error).message})`;
  }
  if (raw === null || typeof raw !== 'object' || Array.isArray(raw)) return 'it is not an object';
  const r = raw as Record<string, unknown>;
  if (typeof r.version !== 'number') return 'it has no version number';
  if (r.version > PROGRESS_VERSION) return `it was written by a newer version of this page (format ${r.version}; this page reads ${PROGRESS_VERSION})`;
  if (r.version !== PROGRESS_VERSION) return `its format ${String(r.version)} is unknown`;
  if (r.exercises === null || typeof r.exercises !== 'object' || Array.isArray(r.exercises)) return 'it has no exercises object';
  const progress: Progress = new Map();
  const dropped: string[] = [];
  for (const [exercise, tasks] of ownEntries(r.exercises)) {
    if (tasks === null || typeof tasks !== 'object' || Array.isArray(tasks)) {
      dropped.push(`exercise ${exercise}`);
      continue;
    }
    const m = new Map<string, TaskProgress>();
    for (const [task, value] of ownEntries(tasks)) {
      const t = readTask(value);
      if (t) m.set(task, t);
      else dropped.push(`${exercise} / ${task}`);
    }
    progress.set(exercise, m);
  }
  const selected = typeof r.selected === 'string' && r.selected.length <= 100 ? r.selected : undefined;
  if (r.selected !== undefined && selected === undefined) dropped.push('the selected exercise');
  return { progress, dropped, ...(selected !== undefined ? { selected } : {}) };
}

export function loadProgress(storage: ProgressStorage): LoadedProgress {
  let text: string | null;
  try {
    text = storage.getItem(PROGRESS_KEY);
  } catch (e) {
    return { progress: new Map(), readOnly: true, notice: `Exercise progress cannot be read or kept in this browser (${(e as Error).message}); it lasts until the page is closed.` };
  }
  if (text === null) return { progress: new Map(), readOnly: false };
  const parsed = parse(text);
  if (typeof parsed !== 'string' && parsed.dropped.length === 0) return { progress: parsed.progress, readOnly: false, ...(parsed.selected !== undefined ? { selected: parsed.selected } : {}) };
  const why = typeof parsed === 'string' ? parsed : `${parsed.dropped.length} entr${parsed.dropped.length > 1 ? 'ies were' : 'y was'} malformed (${parsed.dropped.slice(0, 5).join(', ')}${parsed.dropped.length > 5 ? ', …' : ''})`;
  const progress = typeof parsed === 'string' ? new Map() : parsed.progress;
  const kept = typeof parsed !== 'string' && parsed.selected !== undefined ? { selected: parsed.selected } : {};
  const what = typeof parsed === 'string' ? 'The saved exercise progress could not be read' : 'Part of the saved exercise progress could not be read';
  try {
    storage.setItem(BACKUP_KEY, text);
  } catch (e) {
    return {
      progress,
      ...kept,
      readOnly: true,
      notice: `${what}: ${why}. It could not be backed up (${(e as Error).message}), so it is left untouched under "${PROGRESS_KEY}" and progress made now will not be saved.`,
    };
  }
  return {
    progress,
    ...kept,
    readOnly: false,
    notice: `${what}: ${why}. The stored text is kept unchanged under "${BACKUP_KEY}" in this site's local storage; ${typeof parsed === 'string' ? 'progress starts afresh' : 'the readable entries are kept'}.`,
  };
}

export function progressToJson(progress: Progress, selected?: string): string {
  const exercises: Record<string, Record<string, TaskProgress>> = {};
  for (const [id, tasks] of progress) {
    // defineProperty: an id "__proto__" must stay an ordinary key.
    Object.defineProperty(exercises, id, { value: Object.fromEntries(tasks), enumerable: true, writable: true, configurable: true });
  }
  return JSON.stringify({ version: PROGRESS_VERSION, ...(selected !== undefined ? { selected } : {}), exercises });
}

/** Writes the progress; returns why it could not be, or undefined. */
export function saveProgress(storage: ProgressStorage, loaded: Pick<LoadedProgress, 'progress' | 'readOnly' | 'selected'>): string | undefined {
  if (loaded.readOnly) return 'progress is not being saved in this visit (see the notice above)';
  try {
    storage.setItem(PROGRESS_KEY, progressToJson(loaded.progress, loaded.selected));
    return undefined;
  } catch (e) {
    return `progress could not be saved: ${(e as Error).message}`;
  }
}

/** Records one attempt (and whether it was right) or one hint shown; returns the task's new record. */
export function record(progress: Progress, exercise: string, task: string, event: { answer: string; correct: boolean } | 'hint'): TaskProgress {
  let tasks = progress.get(exercise);
  if (!tasks) progress.set(exercise, (tasks = new Map()));
  const old = tasks.get(task) ?? { done: false, attempts: 0, hints: 0 };
  const next: TaskProgress =
    event === 'hint'
      ? { ...old, hints: old.hints + 1 }
      : { ...old, done: old.done || event.correct, attempts: old.attempts + 1, answer: event.answer.slice(0, MAX_ANSWER_CHARS) };
  tasks.set(task, next);
  return next;
}

export function clearExercise(progress: Progress, exercise: string): void {
  progress.delete(exercise);
}
