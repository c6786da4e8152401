/**
 * vitest globalSetup: one Vite dev server and one production build (served by `vite preview`) for
 * every browser test file of a run, instead of one per file. Each file still launches its own
 * Chromium (tests/browser/harness.ts). Pages load from the build by default: the app as users get
 * it, and ~2.0 s a page instead of ~3.3 s on the dev server's ~300 unbundled modules (measured on
 * two cores; the build itself takes ~15 s once). A file that imports /src/ modules into the page
 * asks the harness for the dev server ({ dev: true }). Both are stateless for the tests (no HMR).
 */
import type { AddressInfo } from 'node:net';
import { fileURLToPath } from 'node:url';
import { mkdtempSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { build, createServer, preview } from 'vite';
import type { TestProject } from 'vitest/node';
import { browserTestsEnabled } from './harness.ts';

declare module 'vitest' {
  export interface ProvidedContext {
    /** The shared dev server's origin; '' when browser tests are off (the harness then starts its own). */
    browserBase: string;
    /** A production build of the app, served once for the run (pages load in ~2 s instead of ~3.3 s); '' when off. */
    browserBuiltBase: string;
  }
}

/**
 * Whether this run may include a browser file: no file filter on the command line (`vitest run`,
 * `-t name`), or one that names a browser file. `vitest run tests/cli.test.ts` skips the build.
 */
function mayRunBrowserFiles(argv: readonly string[] = process.argv): boolean {
  const from = argv.indexOf('run') + 1;
  const args = argv.slice(from > 0 ? from : 2);
  const filters = args.filter((a, k) => !a.startsWith('-') && !(k > 0 && /^(-t|--testNamePattern|--exclude|--project|--reporter|--shard)$/.test(args[k - 1])));
  return filters.length === 0 || filters.some((f) => f.includes('browser'));
}

export default async function setup(project: TestProject): Promise<() => Promise<void>> {
  if (!browserTestsEnabled) {
    project.provide('browserBase', '');
    project.provide('browserBuiltBase', '');
    return async () => {};
  }
  const root = fileURLToPath(new URL('../..', import.meta.url));
  const server = await createServer({ root, logLevel: 'error', server: { host: '127.0.0.1', port: 0, hmr: false } });
  await server.listen();
  project.provide('browserBase', `http://127.0.0.1:${(server.httpServer!.address() as AddressInfo).port}`);
  if (!mayRunBrowserFiles()) {
    project.provide('browserBuiltBase', '');
    return () => server.close();
  }
  // The app as users get it: one build for the run, in a directory of its own (never the repo's dist/).
  const outDir = mkdtempSync(join(tmpdir(), 'ebike-built-'));
  await build({ root, logLevel: 'error', build: { outDir, emptyOutDir: true } });
  const built = await preview({ root, logLevel: 'error', build: { outDir }, preview: { host: '127.0.0.1', port: 0, strictPort: false } });
  project.provide('browserBuiltBase', `http://127.0.0.1:${(built.httpServer.address() as AddressInfo).port}`);
  return async () => {
    await server.close();
    await new Promise<void>((done) => built.httpServer.close(() => done()));
    rmSync(outDir, { recursive: true, force: true });
  };
}
