/**
 * Lines (track segments, routes, LineStrings) joined end to end into one track.
 * Every importer hands its lines here, so GPX, KML and GeoJSON share one policy:
 * tracks before routes, lines in file order, a gap between lines ridden as a
 * straight step (with a warning).
 */
import type { RawTrack } from './buildRoute.ts';

export type Line = RawTrack;

export const emptyLine = (): Line => ({ lat_deg: [], lon_deg: [], elevation_m: [] });

export function joinLines(lines: Line[], what: string, warnings: string[]): RawTrack {
  if (lines.length === 1) return lines[0];
  const out = emptyLine();
  for (const line of lines) {
    for (let k = 0; k < line.lat_deg.length; k++) {
      out.lat_deg.push(line.lat_deg[k]);
      out.lon_deg.push(line.lon_deg[k]);
      out.elevation_m.push(line.elevation_m[k]);
    }
  }
  if (lines.length > 1) warnings.push(`${lines.length} ${what} joined end to end; each gap is ridden as a straight line`);
  return out;
}
