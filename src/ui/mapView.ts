/**
 * The route on a Leaflet map: tiles (OpenStreetMap by default, any URL template),
 * start and end markers, the moving bike, hover highlighting, and drawing and
 * editing with Leaflet-Geoman. Without a network the map keeps working on a plain
 * background and says the tiles are offline.
 */
import L from './leafletGlobal.ts';
import '@geoman-io/leaflet-geoman-free';
import 'leaflet/dist/leaflet.css';
import '@geoman-io/leaflet-geoman-free/dist/leaflet-geoman.css';

export const OSM_TILES = 'https://tile.openstreetmap.org/{z}/{x}/{y}.png';
/** Vertices drawn: the route fills at most ~1 000 px, and projecting more costs the main thread for nothing. */
const MAX_DRAWN_POINTS = 2000;
const OSM_ATTRIBUTION = '&copy; <a href="https://www.openstreetmap.org/copyright">OpenStreetMap</a> contributors';

export interface LatLon {
  lat_deg: number;
  lon_deg: number;
}

export interface MapCallbacks {
  /** The pointer is near route point k (or left the route: -1). */
  onHover(k: number): void;
  /** The user drew or edited the route. */
  onRouteChanged(points: LatLon[]): void;
  /** A click on the route, at route point k (placing a stop sign or a surface). */
  onRouteClick?(k: number): void;
}

export class MapView {
  private readonly map: L.Map;
  private route?: L.Polyline;
  private ends: L.Layer[] = [];
  private readonly bike: L.CircleMarker;
  private readonly highlight: L.CircleMarker;
  private points: LatLon[] = [];
  private marks: L.Layer[] = [];
  /** Which route points the drawn polyline uses. */
  private drawnIndex: number[] = [];

  constructor(el: HTMLElement, private readonly note: HTMLElement, private readonly cb: MapCallbacks, tileUrl = OSM_TILES) {
    this.map = L.map(el, { center: [41.5, -81.6], zoom: 11, keyboard: true });
    let loaded = false;
    const tiles = L.tileLayer(tileUrl, { maxZoom: 19, attribution: OSM_ATTRIBUTION });
    tiles.on('tileload', () => {
      loaded = true;
      this.setNote('tiles', '');
    });
    tiles.on('tileerror', () => {
      if (!loaded) this.setNote('tiles', 'Map tiles are offline: the route is drawn on a plain background.');
    });
    tiles.addTo(this.map);
    this.bike = L.circleMarker([0, 0], { radius: 7, color: '#c2410c', fillOpacity: 0.9 });
    this.highlight = L.circleMarker([0, 0], { radius: 6, color: '#0b5cad', fillOpacity: 0.3 });
    this.enableDrawing();
  }

  private notes = { tiles: '', geometry: '' };

  private setNote(kind: 'tiles' | 'geometry', text: string): void {
    this.notes[kind] = text;
    this.note.textContent = [this.notes.geometry, this.notes.tiles].filter(Boolean).join(' ');
  }

  private enableDrawing(): void {
    const pm = (this.map as unknown as { pm: { addControls(o: object): void } }).pm;
    pm.addControls({
      position: 'topleft',
      drawMarker: false, drawCircleMarker: false, drawPolygon: false, drawRectangle: false, drawCircle: false,
      drawText: false, cutPolygon: false, rotateMode: false, drawPolyline: true, editMode: true, dragMode: false,
      removalMode: false,
    });
    this.map.on('pm:create', (e: L.LeafletEvent) => {
      const layer = (e as unknown as { layer: L.Polyline }).layer;
      const latlngs = layer.getLatLngs() as L.LatLng[];
      layer.remove();
      this.cb.onRouteChanged(latlngs.map((p) => ({ lat_deg: p.lat, lon_deg: p.lng })));
    });
  }

  /** Shows a route; with no geometry (a grade-by-distance profile) says so. */
  setRoute(points: LatLon[], message = ''): void {
    this.route?.remove();
    this.ends.forEach((l) => l.remove());
    this.ends = [];
    this.bike.remove();
    this.highlight.remove();
    this.points = points;
    if (points.length < 2) {
      this.setNote('geometry', message || 'This route is a grade-by-distance profile: it has no map geometry.');
      return;
    }
    this.setNote('geometry', '');
    // The screen needs no more than a few thousand vertices; the full route stays for positions.
    const step = Math.max(1, Math.ceil(points.length / MAX_DRAWN_POINTS));
    this.drawnIndex = [];
    for (let k = 0; k < points.length; k += step) this.drawnIndex.push(k);
    if (this.drawnIndex[this.drawnIndex.length - 1] !== points.length - 1) this.drawnIndex.push(points.length - 1);
    const latlngs = this.drawnIndex.map((k) => L.latLng(points[k].lat_deg, points[k].lon_deg));
    // The view first, then the line: projected once, at the zoom it is shown at.
    this.map.fitBounds(L.latLngBounds(latlngs), { padding: [16, 16], animate: false });
    this.route = L.polyline(latlngs, { color: '#0b5cad', weight: 4 }).addTo(this.map);
    this.route.on('mousemove', (e: L.LeafletMouseEvent) => this.cb.onHover(this.nearest(e.latlng)));
    this.route.on('mouseout', () => this.cb.onHover(-1));
    this.route.on('click', (e: L.LeafletMouseEvent) => this.cb.onRouteClick?.(this.nearest(e.latlng)));
    this.route.on('pm:edit', () => {
      const edited = (this.route!.getLatLngs() as L.LatLng[]).map((p) => ({ lat_deg: p.lat, lon_deg: p.lng }));
      this.cb.onRouteChanged(edited);
    });
    this.ends = [
      L.circleMarker(latlngs[0], { radius: 6, color: '#15803d', fillOpacity: 1 }).bindTooltip('start').addTo(this.map),
      L.circleMarker(latlngs[latlngs.length - 1], { radius: 6, color: '#b91c1c', fillOpacity: 1 }).bindTooltip('end').addTo(this.map),
    ];
  }

  /** The route point nearest the pointer, among the drawn ones (MAX_DRAWN_POINTS at most). */
  private nearest(p: L.LatLng): number {
    let best = -1, bestD = Infinity;
    for (const k of this.drawnIndex) {
      const d = (this.points[k].lat_deg - p.lat) ** 2 + (this.points[k].lon_deg - p.lng) ** 2;
      if (d < bestD) {
        bestD = d;
        best = k;
      }
    }
    return best;
  }

  /** Stop signs and other placed features, as labelled markers. */
  setMarks(marks: (LatLon & { label: string })[]): void {
    this.marks.forEach((m) => m.remove());
    this.marks = marks.map((m) =>
      L.circleMarker([m.lat_deg, m.lon_deg], { radius: 6, color: '#7f1d1d', fillColor: '#dc2626', fillOpacity: 1, weight: 2 }).bindTooltip(m.label).addTo(this.map),
    );
  }

  showHighlight(k: number): void {
    if (k < 0 || k >= this.points.length) {
      this.highlight.remove();
      return;
    }
    this.highlight.setLatLng([this.points[k].lat_deg, this.points[k].lon_deg]).addTo(this.map);
  }

  showBike(p: LatLon | undefined): void {
    if (!p) {
      this.bike.remove();
      return;
    }
    this.bike.setLatLng([p.lat_deg, p.lon_deg]).addTo(this.map);
  }

  invalidateSize(): void {
    this.map.invalidateSize();
  }

  /** Removes the map and its window listeners (the ride view's dispose). */
  dispose(): void {
    this.map.remove();
  }
}
