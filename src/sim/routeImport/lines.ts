/**
 * Lines (track segments, routes, LineStrings) joined end to end into one track.
 * Every importer hands its lines here, so GPX, KML and GeoJSON share one policy:
 * tracks before routes, lines in file order, a gap between lines ridden as a
 * straight step (with a warning).
 */
import type { RawTrack } from './buildRoute.ts';

export type Line = RawTrack;

/** A line read into plain arrays (GeoJSON, KML), grown by push. */
export interface ArrayLine extends RawTrack {
  lat_deg: number[];
  lon_deg: number[];
  elevation_m: number[];
}

export const emptyLine = (): ArrayLine => ({ lat_deg: [], lon_deg: [], elevation_m: [] });

/**
 * A line read point by point into typed arrays that double as they fill, copied once to
 * their length at the end (line()): for the GPX reader, where three Array pushes a point
 * were a tenth of its own time at 1 000 000 points.
 */
export class LineBuilder {
  lat_deg: Float64Array = new Float64Array(16);
  lon_deg: Float64Array = new Float64Array(16);
  /** NaN until the point's elevation is read. */
  elevation_m: Float64Array = new Float64Array(16);
  length = 0;

  /** Appends a point without elevation; returns its index. */
  push(lat_deg: number, lon_deg: number): number {
    const k = this.length;
    if (k === this.lat_deg.length) this.grow();
    this.lat_deg[k] = lat_deg;
    this.lon_deg[k] = lon_deg;
    this.elevation_m[k] = NaN;
    this.length = k + 1;
    return k;
  }

  private grow(): void {
    const grown = (a: Float64Array): Float64Array => {
      const b = new Float64Array(a.length * 2);
      b.set(a);
      return b;
    };
    this.lat_deg = grown(this.lat_deg);
    this.lon_deg = grown(this.lon_deg);
    this.elevation_m = grown(this.elevation_m);
  }

  line(): Line {
    const n = this.length;
    return { lat_deg: this.lat_deg.slice(0, n), lon_deg: this.lon_deg.slice(0, n), elevation_m: this.elevation_m.slice(0, n) };
  }
}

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
