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
    /** That build's directory (index.html, _headers), for a test that reads the files; '' when off. */
    browserBuiltDir: string;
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

interface Servers {
  browserBase: string;
  browserBuiltBase: string;
  browserBuiltDir: string;
  close(): Promise<void>;
}

async function startServers(): Promise<Servers> {
  const root = fileURLToPath(new URL('../..', import.meta.url));
  const server = await createServer({ root, logLevel: 'error', server: { host: '127.0.0.1', port: 0, hmr: false } });
  await server.listen();
  const browserBase = `http://127.0.0.1:${(server.httpServer!.address() as AddressInfo).port}`;
  if (!mayRunBrowserFiles()) return { browserBase, browserBuiltBase: '', browserBuiltDir: '', close: () => server.close() };
  // The app as users get it: one build for the run, in a directory of its own (never the repo's dist/).
  const outDir = mkdtempSync(join(tmpdir(), 'ebike-built-'));
  await build({ root, logLevel: 'error', build: { outDir, emptyOutDir: true } });
  const built = await preview({ root, logLevel: 'error', build: { outDir }, preview: { host: '127.0.0.1', port: 0, strictPort: false } });
  return {
    browserBase,
    browserBuiltBase: `http://127.0.0.1:${(built.httpServer.address() as AddressInfo).port}`,
    browserBuiltDir: outDir,
    async close() {
      await server.close();
      await new Promise<void>((done) => built.httpServer.close(() => done()));
      rmSync(outDir, { recursive: true, force: true });
    },
  };
}

/**
 * vitest calls a global setup once per project (vitest.config.ts has two, and the root config
 * makes a third): one set of servers for all of them, kept on globalThis since each project may
 * load this module afresh, and closed by the last teardown. Three builds cost ~20 s of wall time
 * on two cores before the first test.
 */
const SHARED = Symbol.for('ebike-regen-sim.browserServers');
type Shared = { servers: Promise<Servers>; users: number };

export default async function setup(project: TestProject): Promise<() => Promise<void>> {
  if (!browserTestsEnabled) {
    project.provide('browserBase', '');
    project.provide('browserBuiltBase', '');
    project.provide('browserBuiltDir', '');
    return async () => {};
  }
  const g = globalThis as { [SHARED]?: Shared };
  const shared = (g[SHARED] ??= { servers: startServers(), users: 0 });
  shared.users++;
  const servers = await shared.servers;
  project.provide('browserBase', servers.browserBase);
  project.provide('browserBuiltBase', servers.browserBuiltBase);
  project.provide('browserBuiltDir', servers.browserBuiltDir);
  return async () => {
    if (--shared.users > 0) return;
    delete g[SHARED];
    await servers.close();
  };
}
