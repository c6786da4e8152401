/**
 * Elevation cache keys: latitude and longitude rounded to KEY_DECIMALS (4 decimals
 * ≈ 11 m north–south, 8 m east–west at 41.5° N), well inside the 90 m cells of the
 * DEM behind Open-Meteo, so neighbouring points of a dense track share a lookup.
 * The rounded coordinates are also what is sent, so a key always names the
 * request that filled it.
 */
export const KEY_DECIMALS = 4;

/** A persistent cache (IndexedDB, a file, …) behind the in-memory Map; either method may be async. */
export interface ElevationStore {
  get(key: string): number | undefined | Promise<number | undefined>;
  set(key: string, elevation_m: number): void | Promise<void>;
}

export function roundedCoord(v_deg: number, decimals = KEY_DECIMALS): string {
  // Number() drops trailing zeros and "-0", so equal places give equal keys.
  return String(Number(v_deg.toFixed(decimals)) + 0);
}

export const elevationKey = (lat_deg: number, lon_deg: number, decimals = KEY_DECIMALS): string =>
  `${roundedCoord(lat_deg, decimals)},${roundedCoord(lon_deg, decimals)}`;
