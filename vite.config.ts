import { defineConfig, type Plugin } from 'vite';
import { CSP_META, SECURITY_HEADERS } from './vite.csp.ts';

/** The CSP as a <meta> in index.html (dev and build), and dist/_headers for static hosts (vite.csp.ts says why both). */
function contentSecurityPolicy(): Plugin {
  return {
    name: 'content-security-policy',
    transformIndexHtml: () => [{ tag: 'meta', attrs: { 'http-equiv': 'Content-Security-Policy', content: CSP_META }, injectTo: 'head-prepend' }],
    generateBundle() {
      const lines = Object.entries(SECURITY_HEADERS).map(([k, v]) => `  ${k}: ${v}`);
      this.emitFile({ type: 'asset', fileName: '_headers', source: `/*\n${lines.join('\n')}\n` });
    },
  };
}

/**
 * The page's one Plotly (src/ui/plotly.ts) as a deferred classic script ahead of the app's module
 * script: fetched beside it and run before it, as the basic bundle used to be inside the app's
 * chunk, so no 1.4 MB parse lands on the page after it is interactive. plotly.ts's `?url` import
 * emits the file; this names it (dev: the package's file, as that import gives it).
 */
const PLOTLY_FILE = 'plotly-cartesian.min.js';
function plotlyFirst(): Plugin {
  const tag = (src: string) => `<script defer src="${src}"></script>\n    `;
  return {
    name: 'plotly-first',
    transformIndexHtml: {
      order: 'post',
      handler(html, ctx) {
        let src = `/node_modules/plotly.js-cartesian-dist-min/${PLOTLY_FILE}`;
        if (ctx.bundle) {
          const asset = Object.values(ctx.bundle).find((o) => o.type === 'asset' && (o.originalFileNames ?? []).some((f) => f.endsWith(PLOTLY_FILE)));
          if (!asset) throw new Error(`plotly-first: the build has no ${PLOTLY_FILE} asset (src/ui/plotly.ts imports it with ?url)`);
          src = `/${asset.fileName}`;
        }
        const at = html.indexOf('<script type="module"');
        if (at < 0) throw new Error('plotly-first: index.html has no module script to put Plotly ahead of');
        return html.slice(0, at) + tag(src) + html.slice(at);
      },
    },
  };
}

export default defineConfig({
  publicDir: 'public',
  plugins: [contentSecurityPolicy(), plotlyFirst()],
  server: { host: '127.0.0.1', port: 5173, headers: SECURITY_HEADERS },
  preview: { host: '127.0.0.1', port: 4173, headers: SECURITY_HEADERS },
});
