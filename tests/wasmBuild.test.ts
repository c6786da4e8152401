/**
 * The committed public/wasm/ebike.wasm is exactly what `npm run build:wasm`
 * makes from native/, and the generated TypeScript layout matches it.
 * Without emcc the rebuild check is skipped, except under CI, where .ci/run
 * installs Emscripten and a missing emcc is a failure.
 */
import { execFileSync, spawnSync } from 'node:child_process';
import { mkdtempSync, readFileSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { describe, expect, it } from 'vitest';
import { WASM_PATH } from '../src/sim/node/loadWasm.ts';

const root = fileURLToPath(new URL('..', import.meta.url));
const hasEmcc = spawnSync('sh', ['-c', 'command -v emcc'], { encoding: 'utf8' }).status === 0;

describe('wasm build', () => {
  it.runIf(hasEmcc || process.env.CI)('a fresh build equals the committed .wasm byte for byte', () => {
    const dir = mkdtempSync(join(tmpdir(), 'ebike-wasm-'));
    try {
      const fresh = join(dir, 'ebike.wasm');
      execFileSync('bash', [`${root}native/build-wasm.sh`, fresh], { stdio: 'pipe' });
      const a = readFileSync(fresh);
      const b = readFileSync(WASM_PATH);
      expect(a.length).toBe(b.length);
      expect(a.equals(b)).toBe(true);
    } finally {
      rmSync(dir, { recursive: true, force: true });
    }
  });

  it('the generated layout and docs/parameters.md match the committed .wasm', () => {
    const r = spawnSync('npx', ['tsx', `${root}scripts/gen-plant-layout.ts`, '--check'], { encoding: 'utf8', cwd: root });
    expect(r.stderr).toBe('');
    expect(r.status).toBe(0);
  });
});

describe('docs/validation.md', () => {
  it('is what npm run validate writes from the committed plant', () => {
    const r = spawnSync('npx', ['tsx', `${root}src/cli/validate.ts`, '--stdout'], { encoding: 'utf8', cwd: root });
    expect(r.status).toBe(0);
    expect(r.stdout).toBe(readFileSync(`${root}docs/validation.md`, 'utf8'));
  });
});
