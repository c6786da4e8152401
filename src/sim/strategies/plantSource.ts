/**
 * Where a ride's plant comes from. FRESH_PLANTS makes one per ride (model.create, the road,
 * destroyed after), as the CLI's single run does. A worker running thousands of rides can
 * instead reuse one (sweep/plantCache.ts): creating a road plant and loading its road cost
 * about as much as a fast ride itself.
 */
import type { ModelDescription } from '../models.ts';
import type { Plant, Settings } from '../plant.ts';
import { applyRoad, type RideRoad } from '../rideRoad.ts';
import type { EbikeCore } from '../wasm/ebikeCore.ts';

export interface PlantSource {
  /** A plant of this model with exactly these settings (every other at its default) on this road, reset. */
  acquire(core: EbikeCore, model: ModelDescription, settings: Settings, road: RideRoad): Plant;
  release(plant: Plant): void;
}

export const FRESH_PLANTS: PlantSource = {
  acquire(core, model, settings, road) {
    const plant = model.create(core, settings);
    try {
      applyRoad(plant, road);
    } catch (e) {
      plant.destroy();
      throw e;
    }
    return plant;
  },
  release: (plant) => plant.destroy(),
};
