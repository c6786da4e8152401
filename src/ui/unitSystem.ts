/** SI or imperial display. The model is SI; conversion happens only here, in the views. */
import { M_PER_FOOT, M_PER_MILE, mpsToMph } from '../sim/units.ts';

export type UnitSystem = 'si' | 'imperial';

export interface Units {
  speed: (v_mps: number) => number;
  speedLabel: string;
  distance: (x_m: number) => number;
  distanceLabel: string;
  elevation: (h_m: number) => number;
  elevationLabel: string;
}

export const UNITS: Record<UnitSystem, Units> = {
  si: {
    speed: (v) => v,
    speedLabel: 'm/s',
    distance: (x) => x / 1000,
    distanceLabel: 'km',
    elevation: (h) => h,
    elevationLabel: 'm',
  },
  imperial: {
    speed: mpsToMph,
    speedLabel: 'mph',
    distance: (x) => x / M_PER_MILE,
    distanceLabel: 'mi',
    elevation: (h) => h / M_PER_FOOT,
    elevationLabel: 'ft',
  },
};
