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
const DEFAULTS = Float64Array.from(SETTINGS, (s) => s.default);
const settingIds = new Map<string, number>(SETTINGS.map((s, id) => [s.name, id]));

export class PlantCache implements PlantSource {
  private plant: Plant | undefined;
  private model: ModelDescription | undefined;
  private road: RideRoad | undefined;
  private inUse = false;
  /** The next ride's settings by id, every one (bringTo's scratch). */
  private readonly want = new Float64Array(SETTINGS.length);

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
    const want = this.want;
    want.set(DEFAULTS);
    for (const name in settings) {
      const value = settings[name as SettingName];
      const id = settingIds.get(name);
      // An unknown name goes to plant.set, which refuses it as a fresh plant's would.
      if (id === undefined) plant.set(name as SettingName, value as number);
      else if (value !== undefined) want[id] = value;
    }
    for (let id = 0; id < want.length; id++) {
      if (id === MODEL_VARIANT_ID) continue;
      // Object.is: a -0 asked for is set, as a fresh plant would hold it. The values are
      // re-read each time: a set may grow wasm memory and move the view.
      if (!Object.is(plant.settingValues[id], want[id])) plant.set(SETTINGS[id].name as SettingName, want[id]);
    }
    // As applyRoad: the route's end lowers max_distance_m (the tables are this road's already).
    if (road.length_m !== undefined) plant.set('max_distance_m', Math.min(road.length_m, plant.get('max_distance_m')));
    plant.reset();
  }
}
