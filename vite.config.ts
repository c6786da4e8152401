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

export default defineConfig({
  publicDir: 'public',
  plugins: [contentSecurityPolicy()],
  server: { host: '127.0.0.1', port: 5173, headers: SECURITY_HEADERS },
  preview: { host: '127.0.0.1', port: 4173, headers: SECURITY_HEADERS },
});
