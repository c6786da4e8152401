/**
 * The project's one seeded pseudo-random generator: Mulberry32 (Tommy Ettinger, 2017), 32 bits of
 * state, period 2^32, uniform numbers in [0, 1) at 2^-32 resolution.
 *
 * Why this one: a seed must give the same sequence in Node, every browser and every Worker, so an
 * exercise's check, a sweep's random or Latin-hypercube sample and a fuzz test repeat exactly.
 * Mulberry32 uses only 32-bit integer steps (Math.imul, shifts), which JavaScript defines to the
 * bit, where Math.random cannot be seeded at all. It is small and mixes well enough for sampling
 * and tests; it is not for anything that needs unpredictability (no secrets, no tokens).
 */

/** A generator of uniform numbers in [0, 1), the same sequence for the same seed (taken as uint32). */
export function mulberry32(seed: number): () => number {
  let state = seed >>> 0;
  return () => {
    state = (state + 0x6d2b79f5) >>> 0;
    let t = state;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
}
