/**
 * A route as text: GPX 1.1 (a track with elevations), GeoJSON (a LineString
 * Feature, positions [lon, lat, elevation]) and the project's "ebike-route/1" file
 * with "points". Coordinates carry 7 decimals (≈ 1 cm), elevations 2 (1 cm), so
 * export then import gives the same points to that precision. The ride series as
 * CSV is seriesToCsv (../seriesCsv.ts), re-exported here so one module writes
 * everything a ride can be saved as.
 */
import type { GeoRoute } from './geoRoute.ts';
import { escapeXml } from './xmlText.ts';

export { seriesToCsv } from '../seriesCsv.ts';

const deg = (v: number): string => String(Number(v.toFixed(7)));
const metres = (v: number): string => String(Number(v.toFixed(2)));

export function routeToGpx(route: GeoRoute): string {
  const out: string[] = [
    '<?xml version="1.0" encoding="UTF-8"?>',
    '<gpx version="1.1" creator="ebike-regen-sim" xmlns="http://www.topografix.com/GPX/1/1">',
    '  <metadata>',
    `    <name>${escapeXml(route.name)}</name>`,
    `    <desc>${escapeXml(route.source)}</desc>`,
    `    <copyright author="see desc"><license>${escapeXml(route.licence)}</license></copyright>`,
    '  </metadata>',
    '  <trk>',
    `    <name>${escapeXml(route.name)}</name>`,
    '    <trkseg>',
  ];
  for (const p of route.points) {
    const ele = p.elevation_m === undefined ? '' : `<ele>${metres(p.elevation_m)}</ele>`;
    out.push(`      <trkpt lat="${deg(p.lat_deg)}" lon="${deg(p.lon_deg)}">${ele}</trkpt>`);
  }
  out.push('    </trkseg>', '  </trk>', '</gpx>', '');
  return out.join('\n');
}

const position = (p: GeoRoute['points'][number]): number[] =>
  p.elevation_m === undefined
    ? [Number(p.lon_deg.toFixed(7)), Number(p.lat_deg.toFixed(7))]
    : [Number(p.lon_deg.toFixed(7)), Number(p.lat_deg.toFixed(7)), Number(p.elevation_m.toFixed(2))];

export function routeToGeoJson(route: GeoRoute): string {
  const feature = {
    type: 'Feature',
    properties: { name: route.name, source: route.source, licence: route.licence },
    geometry: { type: 'LineString', coordinates: route.points.map(position) },
  };
  return JSON.stringify(feature) + '\n';
}

export interface EbikeRouteMeta {
  id: string;
  reconstructed: boolean;
  notes: string;
  /** Smoothing window for the grade derived from the points (routes.ts); omitted: the default. */
  grade_window_m?: number;
}

/** An "ebike-route/1" file with points and no grade table: parseRoute derives the grade. */
export function routeToEbikeRoute(route: GeoRoute, meta: EbikeRouteMeta): string {
  const points = route.points.map((p) =>
    p.elevation_m === undefined ? [Number(p.lat_deg.toFixed(7)), Number(p.lon_deg.toFixed(7))] : [Number(p.lat_deg.toFixed(7)), Number(p.lon_deg.toFixed(7)), Number(p.elevation_m.toFixed(2))],
  );
  const head = {
    format: 'ebike-route/1',
    id: meta.id,
    name: route.name,
    kind: 'points',
    reconstructed: meta.reconstructed,
    source: route.source,
    licence: route.licence,
    notes: meta.notes,
    ...(meta.grade_window_m === undefined ? {} : { grade_window_m: meta.grade_window_m }),
  };
  // One point a line keeps a file of hundreds of points readable and its diffs small.
  const body = JSON.stringify(head, null, 2).replace(/\n}$/, '');
  return `${body},\n  "points": [\n${points.map((p) => `    ${JSON.stringify(p)}`).join(',\n')}\n  ]\n}\n`;
}
