/** Waiting on the bond-graph panel in the page, for the browser tests that time it. */
import type { Page } from 'playwright-core';

/** Two frames after everything the panel queued (sliced rows, the drawing's layout) is done. */
export const settled = (page: Page) =>
  page.evaluate(
    () =>
      new Promise<void>((resolve) => {
        const wait = () => {
          const pending = document.querySelector(
            '#bondgraph-panel [data-testid=bg-state-rows]:not([data-complete]), #bondgraph-panel [data-testid=bg-svg]:not([data-complete])',
          );
          if (pending) return setTimeout(wait, 50);
          requestAnimationFrame(() => requestAnimationFrame(() => setTimeout(resolve, 100)));
        };
        wait();
      }),
  );
