/**
 * The Node pool's worker (nodeWorker.ts and what it imports) as one plain ES module, so a
 * worker thread starts without tsx: through tsx's loader each worker transforms and resolves
 * ~50 TypeScript files in its own module-hook thread, about 0.35 s of CPU a worker (0.74 s for
 * two, against 0.28 s bundled, wasm included; measured in one run), paid again by every sweep
 * command.
 *
 * Built by esbuild once and kept in node_modules/.cache/ebike-sweep-worker/ beside a manifest of
 * its inputs' sizes and modification times; rebuilt when any of them changed. Written to a
 * temporary name and renamed, so shards started at once (GNU parallel) never read half a file.
 * Any failure (no esbuild, a read-only tree) gives undefined and the pool falls back to the
 * tsx boot (nodeWorkerBoot.mjs): slower to start, the same rides.
 */
import { mkdirSync, readFileSync, renameSync, statSync, writeFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';

const ENTRY = fileURLToPath(new URL('./nodeWorker.ts', import.meta.url));
const ROOT = fileURLToPath(new URL('../../..', import.meta.url));
const CACHE_DIR = join(ROOT, 'node_modules', '.cache', 'ebike-sweep-worker');
const BUNDLE = join(CACHE_DIR, 'nodeWorker.mjs');
const MANIFEST = join(CACHE_DIR, 'manifest.json');

type Manifest = Record<string, string>;

const stamp = (path: string): string => {
  const s = statSync(path);
  return `${s.size}:${s.mtimeMs}`;
};

function fresh(): boolean {
  try {
    const m = JSON.parse(readFileSync(MANIFEST, 'utf8')) as Manifest;
    const inputs = Object.entries(m);
    return inputs.length > 0 && inputs.every(([path, s]) => stamp(join(ROOT, path)) === s) && statSync(BUNDLE).isFile();
  } catch {
    return false;
  }
}

async function build(): Promise<void> {
  const { build: esbuild } = await import('esbuild');
  const r = await esbuild({
    entryPoints: [ENTRY],
    bundle: true,
    format: 'esm',
    platform: 'node',
    target: 'node20',
    absWorkingDir: ROOT,
    metafile: true,
    write: false,
    logLevel: 'silent',
  });
  const manifest: Manifest = Object.fromEntries(Object.keys(r.metafile.inputs).map((p) => [p, stamp(join(ROOT, p))]));
  mkdirSync(dirname(BUNDLE), { recursive: true });
  const tmp = `${BUNDLE}.${process.pid}.tmp`;
  writeFileSync(tmp, r.outputFiles[0].contents);
  renameSync(tmp, BUNDLE);
  const tmpM = `${MANIFEST}.${process.pid}.tmp`;
  writeFileSync(tmpM, JSON.stringify(manifest));
  renameSync(tmpM, MANIFEST);
}

let pending: Promise<URL | undefined> | undefined;

/** The bundled worker's URL, built if it is missing or stale; undefined if it cannot be. */
export function nodeWorkerBundle(): Promise<URL | undefined> {
  pending ??= (async () => {
    try {
      if (!fresh()) await build();
      return pathToFileURL(BUNDLE);
    } catch {
      return undefined;
    }
  })();
  return pending;
}
