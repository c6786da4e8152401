/**
 * The page's Content-Security-Policy, one source for every way the app is served:
 *
 * - the dev server and `vite preview` send it as a header (server.headers, preview.headers);
 * - the production build carries it in a <meta> in dist/index.html, for hosts that send
 *   no headers; a meta cannot carry frame-ancestors (browsers ignore it there), so the
 *   build also writes dist/_headers (the format of Netlify and Cloudflare Pages) with the
 *   whole policy as a header, and docs/security.md gives it for any other host.
 *
 * connect-src names only the elevation API (src/sim/elevation/openMeteoClient.ts);
 * img-src only the tile servers (src/ui/tileSource.ts, TILE_HOSTS, the same list that
 * ?tiles= accepts without asking). style-src allows inline styles: Leaflet and Plotly
 * insert <style> elements and style attributes, and Vite's dev server injects CSS as
 * <style>; scripts stay strict ('self' only, plus 'wasm-unsafe-eval' to compile the
 * plant's WebAssembly, no inline script, no eval).
 */
import { OPEN_METEO_ELEVATION_URL } from './src/sim/elevation/openMeteoClient.ts';
import { TILE_HOSTS } from './src/ui/tileSource.ts';

const origin = (url: string): string => new URL(url).origin;

export const CSP_DIRECTIVES: [string, string[]][] = [
  ['default-src', ["'self'"]],
  ['script-src', ["'self'", "'wasm-unsafe-eval'"]],
  ['style-src', ["'self'", "'unsafe-inline'"]],
  // data: for the icons Leaflet's and Geoman's CSS embed; blob: for images the page makes (chart downloads).
  ['img-src', ["'self'", 'data:', 'blob:', ...TILE_HOSTS.map((h) => `https://${h}`)]],
  ['connect-src', ["'self'", origin(OPEN_METEO_ELEVATION_URL)]],
  ['font-src', ["'self'"]],
  ['worker-src', ["'self'"]],
  ['object-src', ["'none'"]],
  ['base-uri', ["'none'"]],
  ['form-action', ["'self'"]],
  ['frame-ancestors', ["'none'"]],
];

const render = (directives: [string, string[]][]): string => directives.map(([k, v]) => `${k} ${v.join(' ')}`).join('; ');

/** The policy as an HTTP header value. */
export const CSP_HEADER = render(CSP_DIRECTIVES);
/** The policy for a <meta http-equiv>: the same less frame-ancestors, which only a header can carry. */
export const CSP_META = render(CSP_DIRECTIVES.filter(([k]) => k !== 'frame-ancestors'));

/** Headers sent with the policy: no framing for browsers that predate frame-ancestors, no MIME sniffing, no referrer to tile servers. */
export const SECURITY_HEADERS: Record<string, string> = {
  'Content-Security-Policy': CSP_HEADER,
  'X-Frame-Options': 'DENY',
  'X-Content-Type-Options': 'nosniff',
  'Referrer-Policy': 'strict-origin-when-cross-origin',
};
