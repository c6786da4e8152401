import { configDefaults, defineConfig } from 'vitest/config';

/**
 * Two groups, one after the other. The files that time something against a wall-clock bound
 * (a 200 ms main-thread task, a 200 ms cancel, a 3 s serial recovery) run one at a time, as a
 * user's machine would run the page: alone. Everything else, the other Chromium tests included,
 * runs two files at a time: vitest's own default on 2 cores is one worker, which leaves a core
 * idle while a file waits on Chromium or a child process.
 */
const TIMED = [
  'tests/browser/import.test.ts',
  'tests/browser/boardReplayLarge.test.ts',
  'tests/browser/bondgraphLimits.test.ts',
  'tests/browser/bondgraphSimulate.test.ts',
  'tests/browser/exploreSweep.test.ts',
  'tests/browser/sweepPool.test.ts',
  'tests/routeImportChromium.test.ts',
  'tests/sweepEngine.test.ts',
  'tests/serial/*.e2e.test.ts',
];

/** `--exclude PATTERN` from the command line: a project that sets its own exclude list does not get it from vitest. */
function cliExcludes(): string[] {
  const out: string[] = [];
  process.argv.forEach((a, k) => {
    if (a === '--exclude' && process.argv[k + 1]) out.push(process.argv[k + 1]);
    else if (a.startsWith('--exclude=')) out.push(a.slice('--exclude='.length));
  });
  return out;
}

export default defineConfig({
  test: {
    globalSetup: ['tests/browser/sharedServer.ts'],
    testTimeout: 120_000,
    hookTimeout: 120_000,
    projects: [
      {
        extends: true,
        test: { name: 'parallel', include: ['tests/**/*.test.ts'], exclude: [...configDefaults.exclude, ...TIMED, ...cliExcludes()], maxWorkers: 2, sequence: { groupOrder: 0 } },
      },
      {
        extends: true,
        test: { name: 'alone', include: TIMED, fileParallelism: false, sequence: { groupOrder: 1 } },
      },
    ],
  },
});
