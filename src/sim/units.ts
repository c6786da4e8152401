/** Unit conversions, used only at the edges (CLI output, views). The model is SI. */
export const M_PER_MILE = 1609.344;
export const M_PER_FOOT = 0.3048;
export const MPS_PER_MPH = M_PER_MILE / 3600;
export const J_PER_WH = 3600;

export const mpsToMph = (v_mps: number): number => v_mps / MPS_PER_MPH;
export const mToMi = (x_m: number): number => x_m / M_PER_MILE;
export const miToM = (x_mi: number): number => x_mi * M_PER_MILE;
