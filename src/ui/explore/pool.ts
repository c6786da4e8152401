/** The sweep engine's browser pool, loaded when the first sweep starts (its Workers start then, not before). */
import type { StartSweep } from '../../sim/sweep/types.ts';

export async function loadStartSweep(): Promise<StartSweep> {
  return (await import('../../sim/sweep/browserPool.ts')).startSweep;
}
