/**
 * Distance on the sphere (haversine), radius R = 6 371 008.8 m (IUGG mean radius):
 *
 *   a = sin²(Δφ/2) + cos φ1 · cos φ2 · sin²(Δλ/2),   d = 2R · asin(√a)      (m; φ, λ in rad)
 *
 * Why a sphere and not the WGS-84 ellipsoid (Vincenty, Karney): over a ride the
 * spherical distance is within 0.3 % of the geodesic at Cleveland's latitude
 * (at most 0.5 % anywhere), well inside GPS track error and the thesis's rounding
 * of distances, and haversine is stable for the metre-scale steps of a GPS track.
 */
export const EARTH_RADIUS_M = 6_371_008.8;
const RAD_PER_DEG = Math.PI / 180;

export function haversine_m(lat1_deg: number, lon1_deg: number, lat2_deg: number, lon2_deg: number): number {
  const phi1 = lat1_deg * RAD_PER_DEG;
  const phi2 = lat2_deg * RAD_PER_DEG;
  const sDphi = Math.sin((phi2 - phi1) / 2);
  const sDlambda = Math.sin(((lon2_deg - lon1_deg) * RAD_PER_DEG) / 2);
  const a = sDphi * sDphi + Math.cos(phi1) * Math.cos(phi2) * sDlambda * sDlambda;
  return 2 * EARTH_RADIUS_M * Math.asin(Math.min(1, Math.sqrt(a)));
}

/**
 * Cumulative distances along parallel arrays of latitudes and longitudes: haversine_m
 * step by step, each point's cos φ computed once (it ends one step and starts the
 * next), so the sums are haversine_m's to the last bit at a third fewer cosines.
 */
export function cumulativeDistance_m(lat_deg: ArrayLike<number>, lon_deg: ArrayLike<number>): Float64Array {
  const n = lat_deg.length;
  const d = new Float64Array(n);
  if (n === 0) return d;
  let phi1 = lat_deg[0] * RAD_PER_DEG;
  let cos1 = Math.cos(phi1);
  let lon1 = lon_deg[0];
  for (let k = 1; k < n; k++) {
    const phi2 = lat_deg[k] * RAD_PER_DEG;
    const cos2 = Math.cos(phi2);
    const lon2 = lon_deg[k];
    const sDphi = Math.sin((phi2 - phi1) / 2);
    const sDlambda = Math.sin(((lon2 - lon1) * RAD_PER_DEG) / 2);
    const a = sDphi * sDphi + cos1 * cos2 * sDlambda * sDlambda;
    d[k] = d[k - 1] + 2 * EARTH_RADIUS_M * Math.asin(Math.min(1, Math.sqrt(a)));
    phi1 = phi2;
    cos1 = cos2;
    lon1 = lon2;
  }
  return d;
}

/**
 * Initial great-circle bearing from point 1 to point 2 (rad, compass: 0 north, π/2 east, in [0, 2π)):
 *
 *   θ = atan2(sin Δλ · cos φ2, cos φ1 · sin φ2 − sin φ1 · cos φ2 · cos Δλ)
 *
 * Over the metres between two track points this is the heading of travel.
 */
export function bearing_rad(lat1_deg: number, lon1_deg: number, lat2_deg: number, lon2_deg: number): number {
  const phi1 = lat1_deg * RAD_PER_DEG;
  const phi2 = lat2_deg * RAD_PER_DEG;
  const dl = (lon2_deg - lon1_deg) * RAD_PER_DEG;
  const y = Math.sin(dl) * Math.cos(phi2);
  const x = Math.cos(phi1) * Math.sin(phi2) - Math.sin(phi1) * Math.cos(phi2) * Math.cos(dl);
  const t = Math.atan2(y, x);
  return t < 0 ? t + 2 * Math.PI : t;
}
