/**
 * Messages between the page (src/ui/routeWorkClient.ts) and the route Worker
 * (routeWorker.ts). One job at a time; the page stops a job by terminating the
 * worker, which is the only way to stop synchronous work, and starts a new one.
 */
import type { PreparedRoad, RouteJob } from './routeJob.ts';

export interface RouteJobMessage {
  id: number;
  job: RouteJob;
}

export type RouteWorkerEvent =
  | { id: number; type: 'progress'; stage: string }
  | { id: number; type: 'done'; road: PreparedRoad; elapsed_ms: number }
  | { id: number; type: 'error'; message: string; name: string };
