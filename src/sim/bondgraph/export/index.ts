/** The derived model as a runnable script (docs/bondgraph.md, "Export"). */
export { exportScript, type ExportFormat } from './scripts.ts';
