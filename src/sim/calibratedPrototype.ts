/**
 * The prototype preset's fitted values (road test 1). `npm run calibrate` regenerates this
 * file; until it has run, it is empty and the prototype preset is the table's defaults.
 */
import type { Settings } from './plant.ts';

export const CALIBRATED_PROTOTYPE: Settings = {};
