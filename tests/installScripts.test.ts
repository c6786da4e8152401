/**
 * The install-script policy is explicit (issue 12, item 7): every package in the lock file that has an
 * install script is named in package.json's allowScripts, approved or refused, so a fresh `npm install`
 * prints no "not yet covered by allowScripts" warning (npm 11 warns for each package missing from it).
 * A dependency that brings a new install script fails here until someone decides about it.
 */
import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';

const read = (file: string) => JSON.parse(readFileSync(new URL(`../${file}`, import.meta.url), 'utf8'));

describe('install scripts', () => {
  const lock = read('package-lock.json') as { packages: Record<string, { hasInstallScript?: boolean }> };
  const policy = (read('package.json') as { allowScripts?: Record<string, boolean> }).allowScripts ?? {};
  const withScripts = Object.entries(lock.packages)
    .filter(([path, p]) => path && p.hasInstallScript)
    .map(([path]) => path.slice(path.lastIndexOf('node_modules/') + 'node_modules/'.length));

  it('the lock file has packages with install scripts (else this test checks nothing)', () => {
    expect(withScripts.length).toBeGreaterThan(0);
  });

  it('each of them has a decision in allowScripts, and allowScripts names nothing that is not installed', () => {
    expect([...new Set(withScripts)].sort()).toEqual(Object.keys(policy).sort());
    for (const v of Object.values(policy)) expect(typeof v).toBe('boolean');
  });
});
