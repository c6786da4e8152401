/**
 * One reusable plant per worker (a PlantSource): kept while the model and the road stay the
 * same, its settings brought to the next ride's by setting only those that differ (every
 * other back to its default), then reset. plant_reset restarts every state, mode, ledger,
 * statistic and search hint, so a reused plant rides exactly as a fresh one does; the sweep
 * tests check it bit for bit against the CLI, which makes a fresh plant every time. A change
 * the plant refuses on the way (a cross-field check on a half-changed set) falls back to a
 * fresh plant, which then gives the ride's own error, if any.
 */
import type { ModelDescription } from '../models.ts';
import type { Plant, SettingName, Settings } from '../plant.ts';
import { SETTINGS } from '../plantLayout.generated.ts';
import type { RideRoad } from '../rideRoad.ts';
import { FRESH_PLANTS, type PlantSource } from '../strategies/index.ts';
import type { EbikeCore } from '../wasm/ebikeCore.ts';

const MODEL_VARIANT_ID = SETTINGS.findIndex((s) => s.name === 'model_variant');

export class PlantCache implements PlantSource {
  private plant: Plant | undefined;
  private model: ModelDescription | undefined;
  private road: RideRoad | undefined;
  private inUse = false;

  acquire(core: EbikeCore, model: ModelDescription, settings: Settings, road: RideRoad): Plant {
    if (this.plant && !this.inUse && this.model === model && this.road === road && this.plant.core === core) {
      try {
        this.bringTo(this.plant, settings, road);
        this.inUse = true;
        return this.plant;
      } catch {
        this.drop();
      }
    }
    this.drop();
    this.plant = FRESH_PLANTS.acquire(core, model, settings, road);
    this.model = model;
    this.road = road;
    this.inUse = true;
    return this.plant;
  }

  release(plant: Plant): void {
    if (plant === this.plant) this.inUse = false;
    else plant.destroy();
  }

  drop(): void {
    this.plant?.destroy();
    this.plant = undefined;
    this.model = undefined;
    this.road = undefined;
    this.inUse = false;
  }

  private bringTo(plant: Plant, settings: Settings, road: RideRoad): void {
    for (let id = 0; id < SETTINGS.length; id++) {
      if (id === MODEL_VARIANT_ID) continue;
      const s = SETTINGS[id];
      const want = settings[s.name as SettingName] ?? s.default;
      // Object.is: a -0 asked for is set, as a fresh plant would hold it. The values are
      // re-read each time: a set may grow wasm memory and move the view.
      if (!Object.is(plant.settingValues[id], want)) plant.set(s.name as SettingName, want);
    }
    // As applyRoad: the route's end lowers max_distance_m (the tables are this road's already).
    if (road.length_m !== undefined) plant.set('max_distance_m', Math.min(road.length_m, plant.get('max_distance_m')));
    plant.reset();
  }
}
