/**
 * vitest globalSetup: one Vite dev server for every browser test file of a run, instead of one
 * per file. Each file still launches its own Chromium (tests/browser/harness.ts); the server is
 * stateless for them (no HMR), and starting it and transforming the app once per run, not once
 * per file, is most of a browser file's set-up on a two-core machine.
 */
import type { AddressInfo } from 'node:net';
import { fileURLToPath } from 'node:url';
import { createServer } from 'vite';
import type { TestProject } from 'vitest/node';
import { browserTestsEnabled } from './harness.ts';

declare module 'vitest' {
  export interface ProvidedContext {
    /** The shared dev server's origin; '' when browser tests are off (the harness then starts its own). */
    browserBase: string;
  }
}

export default async function setup(project: TestProject): Promise<() => Promise<void>> {
  if (!browserTestsEnabled) {
    project.provide('browserBase', '');
    return async () => {};
  }
  const root = fileURLToPath(new URL('../..', import.meta.url));
  const server = await createServer({ root, logLevel: 'error', server: { host: '127.0.0.1', port: 0, hmr: false } });
  await server.listen();
  project.provide('browserBase', `http://127.0.0.1:${(server.httpServer!.address() as AddressInfo).port}`);
  return () => server.close();
}
