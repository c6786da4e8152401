/** Browser/Worker loading of the wasm served from public/wasm. */
import { EbikeCore, instantiateEbike } from './ebikeCore.ts';

export async function loadEbikeBrowser(url: string = `${import.meta.env.BASE_URL}wasm/ebike.wasm`): Promise<EbikeCore> {
  const response = await fetch(url);
  if (!response.ok) throw new Error(`could not load the plant (${url}): HTTP ${response.status}`);
  return instantiateEbike(await response.arrayBuffer());
}
