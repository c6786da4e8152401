/**
 * Which view the URL names: `?view=explore|board|bondgraph`, none for the Ride view. A query
 * parameter, not the hash: the hash already carries share links (`#s=…`,
 * src/ui/dashboardState.ts). Every other parameter (`?tiles=`, Explore's sweep links) and the
 * hash are kept as they are.
 */
import { VIEWS, type ViewName } from './context.ts';

export const VIEW_PARAM = 'view';

export function viewFromUrl(href: string): ViewName {
  const named = new URL(href).searchParams.get(VIEW_PARAM);
  return VIEWS.find((v) => v.name === named)?.name ?? 'ride';
}

/** The same address showing `view`: only its view parameter changes. */
export function urlForView(href: string, view: ViewName): string {
  const url = new URL(href);
  if (view === 'ride') url.searchParams.delete(VIEW_PARAM);
  else url.searchParams.set(VIEW_PARAM, view);
  return `${url.pathname}${url.search}${url.hash}`;
}
