/**
 * Appending many nodes without one long task: the first slice at once (a small graph is complete
 * immediately), the rest a slice per macrotask, so a 1,000-row table or equation list never holds
 * the main thread for long. A newer render into the same container cancels an older one.
 */
const running = new WeakMap<Element, { cancelled: boolean }>();

export const CHUNK = 100;

export function appendInChunks<T>(container: Element, items: readonly T[], build: (item: T, i: number) => Node | undefined, size = CHUNK): void {
  const previous = running.get(container);
  if (previous) previous.cancelled = true;
  const token = { cancelled: false };
  running.set(container, token);
  let i = 0;
  const slice = () => {
    if (token.cancelled) return;
    const end = Math.min(items.length, i + size);
    const frag = document.createDocumentFragment();
    for (; i < end; i++) {
      const node = build(items[i], i);
      if (node) frag.append(node);
    }
    container.append(frag);
    if (i < items.length) setTimeout(slice, 0);
    else {
      running.delete(container);
      (container as HTMLElement).dataset.complete = 'true';
    }
  };
  delete (container as HTMLElement).dataset.complete;
  slice();
}
