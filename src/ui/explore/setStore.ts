/**
 * The user's scenario sets, kept in localStorage as a scenario-set file (the same format as
 * export), beside the built-in ones, which cannot be changed. A stored text that no longer
 * reads is set aside under its own key, never overwritten, and said once.
 */
import { BUILT_IN_SETS } from '../../sim/scenarioSets/builtIn.ts';
import { parseScenarioSets, serializeScenarioSets, type ScenarioSet } from '../../sim/scenarioSets/schema.ts';

const KEY = 'ebike-explorer/scenario-sets';
const UNREADABLE_KEY = 'ebike-explorer/scenario-sets.unreadable';

export class SetStore {
  private own: ScenarioSet[] = [];
  /** Said once, when the stored sets could not be read. */
  readonly note: string;

  constructor(private readonly storage: Storage | undefined = globalThis.localStorage) {
    let note = '';
    const text = this.storage?.getItem(KEY);
    if (text) {
      try {
        this.own = parseScenarioSets(text);
      } catch (e) {
        this.storage?.setItem(UNREADABLE_KEY, text);
        this.storage?.removeItem(KEY);
        note = `Your saved scenario sets could not be read (${(e as Error).message}); they are kept aside under "${UNREADABLE_KEY}".`;
      }
    }
    this.note = note;
  }

  get builtIn(): readonly ScenarioSet[] {
    return BUILT_IN_SETS;
  }

  get user(): readonly ScenarioSet[] {
    return this.own;
  }

  all(): readonly ScenarioSet[] {
    return [...BUILT_IN_SETS, ...this.own];
  }

  isBuiltIn(name: string): boolean {
    return BUILT_IN_SETS.some((s) => s.name === name);
  }

  replaceUser(sets: ScenarioSet[]): void {
    this.own = sets;
    try {
      this.storage?.setItem(KEY, serializeScenarioSets(sets));
    } catch {
      // A full quota: the sets live on in the page; export keeps them.
    }
  }
}
