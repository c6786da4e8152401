/** Node-only access to the route library in public/routes. */
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { parseRouteText, RouteFormatError, type Route } from '../routes.ts';

export const ROUTES_DIR = fileURLToPath(new URL('../../../public/routes/', import.meta.url));

/** A road file's text; an unreadable file is a RouteFormatError naming it. */
export function readRoadFile(path: string): string {
  try {
    return readFileSync(path, 'utf8');
  } catch (e) {
    throw new RouteFormatError(`${path}: cannot read (${(e as NodeJS.ErrnoException).code ?? (e as Error).message})`);
  }
}

export const readRouteFile = (path: string): Route => parseRouteText(readRoadFile(path), path);

export const loadLibraryRoute = (id: string): Route => readRouteFile(`${ROUTES_DIR}${id}.json`);
