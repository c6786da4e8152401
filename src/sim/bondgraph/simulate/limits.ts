/**
 * The limits of a simulation, beside the graph's own (../limits.ts), so that no file or request can
 * make the integrator take unbounded time or memory. Each refusal names the quantity and the limit.
 *
 * Why these numbers: a law is one line of the rules language (the textbook laws are under 60
 * characters); a table of 10,000 points is a ride sampled at 1 s for almost three hours; 2,000,000
 * accepted steps of a 200-element graph is about a minute of worker time, past which a run is
 * almost certainly stiff (a step size collapsed by a discontinuous law) and is stopped with that said.
 */
export const SIMULATION_LIMITS = {
  /** Characters of one element's law. */
  lawChars: 400,
  /** Points of one table source. */
  tablePoints: 10_000,
  /** Longest end time (s): a day. */
  tEnd_s: 86_400,
  /** Integrator steps (accepted + rejected) of one run. */
  steps: 2_000_000,
  /** Samples kept for plots: the run is thinned to at most this many rows. */
  samples: 4_000,
} as const;
