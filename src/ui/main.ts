/**
 * The page: the app shell (src/ui/shell/app.ts) mounted on <body>. The page's one Plotly
 * (src/ui/plotly.ts) has run before this module (index.html's deferred script); if it failed, the
 * charts say so and the rest works. Everything else is a view that mounts itself
 * (src/ui/shell/context.ts).
 */
import './style.css';
import { loadPlotly } from './plotly.ts';
import { mountApp } from './shell/app.ts';

const root = document.getElementById('app')!;
mountApp(root);
loadPlotly().catch((e: unknown) => {
  // Same origin as the page, so a broken deployment or a blocked file: the rest of the page works.
  const p = document.createElement('p');
  p.setAttribute('role', 'alert');
  p.className = 'error';
  p.textContent = `Charts cannot be drawn: ${e instanceof Error ? e.message : String(e)}. Reload the page; if it persists, the site's copy of Plotly is missing or blocked.`;
  root.prepend(p);
});
