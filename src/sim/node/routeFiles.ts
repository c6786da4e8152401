/** Node-only access to the route library in public/routes. */
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { decodeRouteFile } from '../routeImport/textEncoding.ts';
import { parseRouteText, RouteFormatError, type Route } from '../routes.ts';

export const ROUTES_DIR = fileURLToPath(new URL('../../../public/routes/', import.meta.url));

/** A road file's text, decoded as the page decodes it (decodeRouteFile); an unreadable file is a RouteFormatError naming it. */
export function readRoadFile(path: string): string {
  let bytes: Uint8Array;
  try {
    bytes = readFileSync(path);
  } catch (e) {
    throw new RouteFormatError(`${path}: cannot read (${(e as NodeJS.ErrnoException).code ?? (e as Error).message})`);
  }
  return decodeRouteFile(bytes, path);
}

export const readRouteFile = (path: string): Route => parseRouteText(readRoadFile(path), path);

export const loadLibraryRoute = (id: string): Route => readRouteFile(`${ROUTES_DIR}${id}.json`);
