/** The tests' seeded generator, so "random" tests run (and fail) the same way every time: src/sim's one (Mulberry32), by the name the tests use. */
export { mulberry32 as seeded } from '../src/sim/seededRandom.ts';
