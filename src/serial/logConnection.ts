/**
 * Records a connection's traffic in a TelemetryLog: every valid line received ('in') and
 * every line sent ('out'), with the connection's page time, as it happens.
 */
import type { Connection } from './connection.ts';
import type { TelemetryLog } from './telemetryLog.ts';

/** Starts recording; returns the function that stops it. */
export function logConnection(connection: Connection, log: TelemetryLog): () => void {
  const offIn = connection.on('message', (m) => log.record('in', m.at_ms, m.raw));
  const offOut = connection.on('sent', (s) => log.record('out', s.at_ms, s.raw));
  return () => {
    offIn();
    offOut();
  };
}
