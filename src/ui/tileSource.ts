/**
 * Which map tiles a shared link may ask for (?tiles=<URL template>). A link must not make
 * the page fetch from any host it names, so:
 *
 * - only https templates with {z}, {x} and {y} are taken; javascript:, data:, http: and
 *   anything malformed are refused, and the page uses OpenStreetMap and says why;
 * - a template on a host of TILE_HOSTS is used as it is;
 * - any other https host is used only if the user confirms it in the page first.
 *
 * TILE_HOSTS is also the tile part of the page's Content-Security-Policy img-src
 * (vite.csp.ts), so an allowed host is one the CSP lets through; tiles from a host the
 * user confirmed load only where the site's own CSP allows it (docs/security.md).
 */
export const DEFAULT_TILES = 'https://tile.openstreetmap.org/{z}/{x}/{y}.png';

/** Hosts (a leading "*." for any one subdomain level) whose tiles need no question. */
export const TILE_HOSTS = [
  'tile.openstreetmap.org',
  '*.tile.openstreetmap.org',
  '*.tile.openstreetmap.fr',
  '*.tile-cyclosm.openstreetmap.fr',
  'tile.opentopomap.org',
  '*.tile.opentopomap.org',
  'tile.thunderforest.com',
  '*.tile.thunderforest.com',
] as const;

export interface TileChoice {
  /** The template to use; undefined for the map's default. */
  url: string | undefined;
  /** What the page says about a template it did not take. */
  note?: string;
}

const MAX_TEMPLATE = 2048;

export function hostAllowed(host: string): boolean {
  const h = host.toLowerCase();
  return TILE_HOSTS.some((p) => (p.startsWith('*.') ? h.endsWith(p.slice(1)) && !h.slice(0, -p.length + 1).includes('.') : h === p));
}

/** The host of a template, or why it is refused. */
export function templateHost(template: string): { host: string } | { refused: string } {
  if (template.length > MAX_TEMPLATE) return { refused: `longer than ${MAX_TEMPLATE} characters` };
  if (!/\{z\}/.test(template) || !/\{x\}/.test(template) || !/\{-?y\}/.test(template)) return { refused: 'it lacks {z}, {x} or {y}' };
  let url: URL;
  try {
    url = new URL(template.replace(/\{s\}/g, 'a').replace(/\{(?:z|x|-?y|r)\}/g, '0'));
  } catch {
    return { refused: 'it is not a URL' };
  }
  if (url.protocol !== 'https:') return { refused: `only https templates are taken, not ${url.protocol}` };
  if (url.username || url.password) return { refused: 'it carries a user name or password' };
  return { host: url.hostname };
}

/** The ?tiles= of a page address, checked; ask() puts a question to the user (window.confirm in the page). */
export function tilesFromQuery(search: string, ask: (question: string) => boolean): TileChoice {
  const template = new URLSearchParams(search).get('tiles');
  if (template === null || template === '') return { url: undefined };
  const shown = JSON.stringify(template.length > 80 ? `${template.slice(0, 79)}…` : template);
  const checked = templateHost(template);
  if ('refused' in checked) return { url: undefined, note: `Map tiles ${shown} from the link were refused (${checked.refused}); OpenStreetMap is shown.` };
  if (hostAllowed(checked.host)) return { url: template };
  const question =
    `This link asks the map to load tiles from ${checked.host}, which is not on the list of known tile servers.\n\n` +
    `That host would see which places you look at. Load its tiles?`;
  if (ask(question)) return { url: template, note: `Map tiles from ${checked.host}, as you confirmed (they load only if this site's security policy allows the host).` };
  return { url: undefined, note: `Map tiles from ${checked.host} were not loaded (you declined); OpenStreetMap is shown.` };
}
