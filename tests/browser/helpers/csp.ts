/**
 * Content-Security-Policy violations as the browser tests see them, two ways: RECORD_CSP_VIOLATIONS,
 * given as a page's init script, keeps every `securitypolicyviolation` event of the document in
 * window.__csp as "directive blocked-URI" (cspViolations reads them back); watchCspConsole keeps
 * Chromium's own CSP console reports, which also cover Workers, where the document's event does not
 * reach.
 */
import type { Page } from 'playwright-core';

export const RECORD_CSP_VIOLATIONS = `window.__csp = [];
document.addEventListener('securitypolicyviolation', (e) => window.__csp.push(e.violatedDirective + ' ' + e.blockedURI));`;

/** The violations recorded so far, as "directive blocked-URI". */
export const cspViolations = (page: Page): Promise<string[]> => page.evaluate(() => (window as unknown as { __csp: string[] }).__csp);

/** Collects, from now on, the console messages of the page and its Workers that report a CSP violation. */
export function watchCspConsole(page: Page): string[] {
  const reports: string[] = [];
  const take = (text: string) => {
    if (/Content Security Policy|Content-Security-Policy/.test(text)) reports.push(text);
  };
  page.on('console', (m) => take(m.text()));
  page.on('worker', (w) => w.on('console', (m) => take(m.text())));
  return reports;
}
