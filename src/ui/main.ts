/**
 * The page: the app shell (src/ui/shell/app.ts) mounted on <body>. Everything else is a view
 * that mounts itself (src/ui/shell/context.ts).
 */
import './style.css';
import { mountApp } from './shell/app.ts';

mountApp(document.getElementById('app')!);
