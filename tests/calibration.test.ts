/**
 * `npm run calibrate` is reproducible: the committed fit (docs/calibration.json) is what the code computes, the
 * generated preset values and the report's road section are that fit's, and the fit is a minimum. Fast: it
 * re-rides the committed optimum and its neighbours rather than refitting from the start.
 */
import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { OBSERVABLES, test1Ride, type CalibrationJson } from '../src/sim/calibration/calibrate.ts';
import { fitRoadTest } from '../src/sim/calibration/fit.ts';
import { calibratedPrototypeSource, roadSection, roadSectionOf } from '../src/sim/calibration/report.ts';
import { FIT_PARAMETERS, fitted } from '../src/sim/calibration/rides.ts';
import { routeVariants } from '../src/sim/calibration/routeVariants.ts';
import { CALIBRATED_PROTOTYPE } from '../src/sim/calibratedPrototype.ts';
import { loadLibraryRoute } from '../src/sim/node/routeFiles.ts';
import { core } from './helpers.ts';

const root = new URL('../', import.meta.url);
const committed: CalibrationJson = JSON.parse(readFileSync(new URL('docs/calibration.json', root), 'utf8'));
const route = loadLibraryRoute(committed.route);
const nominal = routeVariants(route)[0];
const ride = test1Ride(core, route, nominal);
const values = committed.parameters.map((p) => p.fitted);

describe('the committed calibration', () => {
  it('fits the parameters the code fits, in its order', () => {
    expect(committed.parameters.map((p) => p.name)).toEqual(FIT_PARAMETERS.map((p) => p.name));
  });
  it('src/sim/calibratedPrototype.ts holds exactly the fitted values', () => {
    expect(CALIBRATED_PROTOTYPE).toEqual(fitted(values));
    expect(readFileSync(new URL('src/sim/calibratedPrototype.ts', root), 'utf8')).toBe(calibratedPrototypeSource(committed));
  });
  it('docs/validation.md carries the road section written from this JSON', () => {
    expect(roadSectionOf(readFileSync(new URL('docs/validation.md', root), 'utf8'))).toBe(roadSection(committed));
  });
  it('re-riding the fitted values gives the committed ride and residuals, bit for bit', () => {
    const o = ride(values);
    expect(o).toEqual(committed.after_fit);
    committed.residuals.forEach((r, i) => {
      expect(OBSERVABLES[i].of(o)).toBe(r.model);
      expect((r.model - r.measured) / r.sigma).toBe(r.weighted);
    });
  });
  it('is a minimum: the fit restarted from it does not move beyond a hundredth of its σ', () => {
    const again = fitRoadTest(FIT_PARAMETERS, OBSERVABLES, ride, values);
    expect(again.objective).toBeGreaterThanOrEqual(committed.objective * (1 - 1e-6) - 1e-12);
    committed.parameters.forEach((p, i) => expect(Math.abs(again.values[i] - p.fitted)).toBeLessThan(p.sigma_fit / 100));
    // the Jacobian is re-taken about values that round-trip through p/p_scale, a few ulps away: 1e-4 relative
    again.sigma.forEach((s, i) => expect(Math.abs(s / committed.parameters[i].sigma_fit - 1)).toBeLessThan(1e-4));
  });
  it('a reduced rerun: the refit on one perturbed reconstruction (400 m smoothing) gives the committed values', () => {
    const v = routeVariants(route).find((x) => x.id === 'window-400')!;
    const refit = fitRoadTest(FIT_PARAMETERS, OBSERVABLES, test1Ride(core, route, v), values);
    const committedVariant = committed.variants.find((x) => x.id === 'window-400')!;
    refit.values.forEach((x, i) => expect(Math.abs(x / committedVariant.values[i] - 1)).toBeLessThan(1e-9));
  });
  it('the residuals are within their σ, and σ total combines fit and reconstruction in quadrature', () => {
    for (const r of committed.residuals) expect(Math.abs(r.weighted)).toBeLessThan(1);
    for (const p of committed.parameters) {
      expect(p.sigma_total).toBeCloseTo(Math.hypot(p.sigma_fit, p.sigma_route), 12);
      expect(p.sigma_route).toBeCloseTo(Math.hypot(...Object.values(p.route_by_category)), 12);
    }
  });
});
