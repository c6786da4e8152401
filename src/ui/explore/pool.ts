/** The sweep engine's browser pool, loaded when the first sweep starts (its Workers start then, not before). */
import type { StartSweep } from '../../sim/sweep/types.ts';

// A glob, not an import, until the pool has landed: the page builds either way.
const pools = import.meta.glob<{ startSweep: StartSweep }>('../../sim/sweep/browserPool.ts');

export async function loadStartSweep(): Promise<StartSweep> {
  const load = Object.values(pools)[0];
  if (!load) throw new Error('the sweep engine\'s browser pool is not in this build');
  return (await load()).startSweep;
}
