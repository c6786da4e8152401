/**
 * A `?tiles=` attack in Chromium: a javascript: template and an http one are refused
 * without a question (the map uses OpenStreetMap and the page says why); an https host
 * off the allowlist (src/ui/tileSource.ts, TILE_HOSTS) is used only if the user accepts
 * the page's confirm, and a listed host needs none. What the map asks for is read from
 * the requests Chromium makes (all refused: the machine is offline).
 */
import type { Page } from 'playwright-core';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { hostAllowed, templateHost, tilesFromQuery } from '../../src/ui/tileSource.ts';
import { browserTestsEnabled, startBrowserHarness, type BrowserHarness } from './harness.ts';
import { cspViolations, RECORD_CSP_VIOLATIONS } from './helpers/csp.ts';

describe('tileSource: which ?tiles= templates are taken', () => {
  it('https only, with {z}/{x}/{y}; listed hosts without a question, others only when confirmed', () => {
    const never = () => expect.fail('no question expected');
    expect(tilesFromQuery('', never)).toEqual({ url: undefined });
    expect(tilesFromQuery(`?tiles=${encodeURIComponent('javascript:alert(1)//{z}{x}{y}')}`, never).note).toMatch(/refused \(only https templates are taken, not javascript:\)/);
    expect(tilesFromQuery('?tiles=http://tile.openstreetmap.org/{z}/{x}/{y}.png', never).note).toMatch(/not http:/);
    expect(tilesFromQuery('?tiles=https://tile.openstreetmap.org/tile.png', never).note).toMatch(/lacks \{z\}, \{x\} or \{y\}/);
    expect(tilesFromQuery('?tiles=https://user:pw@tile.openstreetmap.org/{z}/{x}/{y}.png', never).note).toMatch(/user name or password/);
    const listed = 'https://{s}.tile.opentopomap.org/{z}/{x}/{y}.png';
    expect(tilesFromQuery(`?tiles=${encodeURIComponent(listed)}`, never)).toEqual({ url: listed });
    const off = 'https://tiles.example.com/{z}/{x}/{y}.png';
    const asked: string[] = [];
    expect(tilesFromQuery(`?tiles=${encodeURIComponent(off)}`, (q) => (asked.push(q), false))).toEqual({ url: undefined, note: expect.stringMatching(/tiles\.example\.com were not loaded \(you declined\)/) });
    expect(tilesFromQuery(`?tiles=${encodeURIComponent(off)}`, () => true).url).toBe(off);
    expect(asked[0]).toMatch(/tiles from tiles\.example\.com, which is not on the list/);
  });
  it('the allowlist matches whole host names, one subdomain level for a wildcard', () => {
    expect(hostAllowed('tile.openstreetmap.org')).toBe(true);
    expect(hostAllowed('b.tile.openstreetmap.org')).toBe(true);
    expect(hostAllowed('evil.b.tile.openstreetmap.org')).toBe(false);
    expect(hostAllowed('tile.openstreetmap.org.evil.com')).toBe(false);
    expect(hostAllowed('eviltile.openstreetmap.org')).toBe(false);
    expect(templateHost('https://{s}.tile.openstreetmap.fr/{z}/{x}/{y}.png')).toEqual({ host: 'a.tile.openstreetmap.fr' });
  });
});

describe.runIf(browserTestsEnabled)('a ?tiles= attack in Chromium', () => {
  let harness: BrowserHarness;
  beforeAll(async () => {
    harness = await startBrowserHarness();
  });
  afterAll(async () => {
    await harness?.close();
  });

  /** Opens the app with a ?tiles=, answering any confirm with `accept`; returns the questions, the hosts asked for tiles, the note. */
  async function open(template: string, accept: boolean): Promise<{ page: Page; questions: string[]; hosts: Set<string>; errors: string[] }> {
    const context = await harness.browser.newContext();
    const questions: string[] = [];
    const hosts = new Set<string>();
    context.on('request', (r) => {
      const url = new URL(r.url());
      if (!url.href.startsWith(harness.base)) hosts.add(`${url.protocol}//${url.host}`);
    });
    context.on('page', (p) =>
      p.on('dialog', (d) => {
        questions.push(`${d.type()}: ${d.message()}`);
        void (accept ? d.accept() : d.dismiss());
      }),
    );
    const { page, errors } = await harness.openPage({ context, path: `/?tiles=${encodeURIComponent(template)}`, initScript: RECORD_CSP_VIOLATIONS });
    await page.waitForTimeout(1500); // tiles are asked for as the map draws
    return { page, questions, hosts, errors };
  }

  it('javascript: is refused without a question; no script runs; the map asks OpenStreetMap only', async () => {
    const { page, questions, hosts, errors } = await open('javascript:window.__pwned=1//{z}/{x}/{y}', true);
    expect(questions).toEqual([]);
    expect(await page.evaluate(() => (window as unknown as { __pwned?: number }).__pwned)).toBeUndefined();
    expect(await page.getByTestId('state-notes').innerText()).toMatch(/Map tiles "javascript:.*" from the link were refused \(only https templates are taken, not javascript:\); OpenStreetMap is shown/);
    expect([...hosts].filter((h) => !h.includes('open-meteo'))).toEqual(['https://tile.openstreetmap.org']);
    expect(errors).toEqual([]);
    await page.context().close();
  });

  it('an off-list https host asks first: declined, nothing is fetched from it', async () => {
    const { page, questions, hosts } = await open('https://tiles.example.com/{z}/{x}/{y}.png', false);
    expect(questions).toEqual([expect.stringMatching(/^confirm: This link asks the map to load tiles from tiles\.example\.com, which is not on the list/)]);
    expect(hosts.has('https://tiles.example.com')).toBe(false);
    expect(await page.getByTestId('state-notes').innerText()).toMatch(/tiles\.example\.com were not loaded \(you declined\)/);
    await page.context().close();
  });

  it('an off-list host, accepted, is used (and the CSP still keeps its images out); a listed host asks nothing', async () => {
    const accepted = await open('https://tiles.example.com/{z}/{x}/{y}.png', true);
    expect(accepted.questions).toHaveLength(1);
    expect(await accepted.page.locator('.leaflet-tile-pane img').first().getAttribute('src')).toMatch(/^https:\/\/tiles\.example\.com\/\d+\/\d+\/\d+\.png$/);
    // img-src names only the listed hosts: the page's policy still refuses the confirmed host's images.
    await expect.poll(async () => (await cspViolations(accepted.page)).some((v) => v.startsWith('img-src https://tiles.example.com/'))).toBe(true);
    await accepted.page.context().close();
    const listed = await open('https://{s}.tile.opentopomap.org/{z}/{x}/{y}.png', true);
    expect(listed.questions).toEqual([]);
    expect([...listed.hosts].some((h) => /^https:\/\/[abc]\.tile\.opentopomap\.org$/.test(h))).toBe(true);
    await listed.page.context().close();
  });
});
