/**
 * Rolling-resistance coefficients by surface, for route files' "surface" tables.
 *
 *   F_roll = crr · m · g · cos θ      (N)
 *
 * Two families, kept apart because they differ by a factor of two or more: the thesis's
 * Table 2.1 (its reference [6], car and truck tyres) and bicycle tyres. A route should use
 * the bicycle values; the car values are here because the thesis prints them.
 */
export interface Surface {
  id: string;
  label: string;
  crr: number;
  /** The printed range, when the source gives one (crr is then its middle). */
  range?: [number, number];
  tyre: 'car' | 'truck' | 'rail' | 'bicycle';
  source: string;
}

const TABLE_2_1 = 'thesis Table 2.1 (its reference [6])';
const WILSON = 'Wilson, Bicycling Science (3rd ed., 2004), ch. 6';

export const SURFACES: readonly Surface[] = [
  { id: 'car-asphalt', label: 'Car tyres on concrete or asphalt', crr: 0.013, tyre: 'car', source: TABLE_2_1 },
  { id: 'car-rolled-gravel', label: 'Car tyres on a rolled gravel road', crr: 0.02, tyre: 'car', source: TABLE_2_1 },
  { id: 'car-tar', label: 'Car tyres, tar road', crr: 0.025, tyre: 'car', source: TABLE_2_1 },
  { id: 'car-unpaved', label: 'Car tyres, unpaved road', crr: 0.05, tyre: 'car', source: TABLE_2_1 },
  { id: 'car-field', label: 'Car tyres, field', crr: 0.225, range: [0.1, 0.35], tyre: 'car', source: TABLE_2_1 },
  { id: 'truck-asphalt', label: 'Truck tyres on concrete or asphalt', crr: 0.008, range: [0.006, 0.01], tyre: 'truck', source: TABLE_2_1 },
  { id: 'rail', label: 'Wheel on iron rail', crr: 0.0015, range: [0.001, 0.002], tyre: 'rail', source: TABLE_2_1 },
  { id: 'road-slick', label: 'Bicycle road slick on smooth asphalt', crr: 0.004, range: [0.003, 0.005], tyre: 'bicycle', source: `${WILSON}: 0.002–0.005 for narrow high-pressure tyres` },
  { id: 'commuter-asphalt', label: 'Bicycle commuter tyre on asphalt', crr: 0.006, range: [0.005, 0.008], tyre: 'bicycle', source: `${WILSON}; assumption for the exact figure` },
  { id: 'thesis-prototype', label: 'The thesis prototype (§4.1.1)', crr: 0.0045, tyre: 'bicycle', source: 'thesis §4.1.1 and App. B.2 (0.0045)' },
  { id: 'concrete', label: 'Bicycle tyre on concrete', crr: 0.007, tyre: 'bicycle', source: 'assumption: a little above asphalt for expansion joints' },
  { id: 'rough-asphalt', label: 'Bicycle tyre on rough, patched asphalt', crr: 0.008, tyre: 'bicycle', source: 'assumption' },
  { id: 'cobbles', label: 'Bicycle tyre on cobbles or brick', crr: 0.015, tyre: 'bicycle', source: 'assumption' },
  { id: 'gravel', label: 'Bicycle tyre on hard-packed gravel', crr: 0.01, range: [0.008, 0.012], tyre: 'bicycle', source: 'assumption: hard-packed gravel roughly twice smooth asphalt' },
  { id: 'loose-gravel', label: 'Bicycle tyre on loose gravel', crr: 0.02, tyre: 'bicycle', source: 'assumption' },
  { id: 'dirt', label: 'Bicycle tyre on a dry dirt path', crr: 0.015, tyre: 'bicycle', source: 'assumption' },
  { id: 'grass', label: 'Bicycle tyre on grass', crr: 0.05, range: [0.03, 0.08], tyre: 'bicycle', source: 'assumption' },
];

export const surfaceById = (id: string): Surface | undefined => SURFACES.find((s) => s.id === id);
