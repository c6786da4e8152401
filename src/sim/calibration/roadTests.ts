/**
 * The road tests of chapter VII as the thesis states them, and the uncertainty the calibration gives each
 * figure. The σ are the project's choices (stated with each): the thesis gives no error bars.
 */

export interface Measured {
  value: number;
  /** One standard deviation the fit weighs the residual by (residual / σ). */
  sigma: number;
  unit: string;
  source: string;
  /** Why this σ. */
  sigma_reason: string;
}

/** Road test 1 (§7.2.1, Table 7.1): battery only, to the controller's low-voltage signal. */
export const ROAD_TEST_1 = {
  cutoff_v: {
    value: 43.6,
    sigma: 0.3,
    unit: 'V',
    source: '§7.2.1: the ride stopped at the controller\'s low-voltage signal at 43.6 V, after 12 miles',
    sigma_reason: 'the tolerance of a controller\'s low-voltage threshold and of reading it (assumption: ±0.3 V)',
  },
  distance_mi: {
    value: 12,
    sigma: 0.3,
    unit: 'mi',
    source: 'Table 7.1: total distance 12 miles',
    sigma_reason: 'given to the whole mile: a uniform ±0.5 mi rounding is σ = 0.29 mi',
  },
  moving_avg_mph: {
    value: 10.1,
    sigma: 0.3,
    unit: 'mph',
    source: 'Table 7.1: average speed 10.1 mph (the apps average over moving time: 12 mi / 78 min is 9.2 mph)',
    sigma_reason: 'rounding ±0.05 mph plus the app\'s auto-pause threshold, which decides what counts as moving (assumption: ±3 %)',
  },
  max_mph: {
    value: 21.7,
    sigma: 1.0,
    unit: 'mph',
    source: 'Table 7.1: maximum speed 21.7 mph',
    sigma_reason: 'a single phone-GPS speed sample: about ±1 mph (assumption)',
  },
} satisfies Record<string, Measured>;

export const ROAD_TEST_1_FACTS = {
  duration_min: 78,
  start_voltage_v: 51.5,
  cutoff_voltage_v: 43.6,
  /** 78 min − 12 mi / 10.1 mph: the time the apps did not count as moving. */
  stood_still_s: 78 * 60 - (12 / 10.1) * 3600,
};

/** Road test 2 (§7.2.2, Table 7.2): regeneration at stop signals and downhill. */
export const ROAD_TEST_2 = {
  distance_mi: 14.19,
  duration_min: 138,
  moving_avg_mph: 8.2,
  max_mph: 16.9,
  max_altitude_ft: 902,
  min_altitude_ft: 144,
  ascent_ft: 1232,
  descent_ft: 1424,
  start_voltage_v: 51.5,
  end_voltage_v: 46,
};

/** Road test 3 (§7.2.3): charging mode, pedalling only, from a flat battery. */
export const ROAD_TEST_3 = {
  distance_mi: 12,
  moving_avg_mph: 10,
  max_mph: 18,
  start_voltage_v: 36.5,
  end_voltage_v: 50,
};
