/**
 * The ride view's fixed markup: settings, map, elevation profile, live charts and the summary.
 * Static text only (no user data ever goes through this string). Play, Pause, the status line
 * and the readouts are not here: they are the shell's sticky bar (src/ui/shell/rideBar.ts),
 * on screen in every view. The map comes first in the document so that on a phone it sits
 * right under the bar; on a wide screen the grid puts the settings column on the left.
 */
export const RIDE_MARKUP = `
<section class="panel map-panel" aria-label="Map">
  <div id="map" data-testid="map" role="application" aria-label="Route map"></div>
  <p id="map-note" class="hint" aria-live="polite"></p>
</section>
<section class="panel live" aria-label="Live charts">
  <label class="inline">x axis <select id="x-axis"><option value="time">time</option><option value="distance">distance</option></select></label>
  <div id="plot-live" data-testid="plot-live" class="plot tall"></div>
</section>
<form id="controls" class="panel controls" aria-label="Ride settings" data-testid="controls">
  <div class="page-actions">
    <label>Units
      <select id="units" data-testid="units-select">
        <option value="imperial">imperial (mph, mi, ft)</option>
        <option value="si">SI (m/s, km, m)</option>
      </select>
    </label>
    <button id="share" type="button" class="secondary">Copy share link</button>
    <button id="defaults" type="button" class="secondary">Restore defaults</button>
  </div>
  <fieldset class="ride-buttons">
    <legend>Ride</legend>
    <button id="step" type="button" data-testid="step">Step</button>
    <button id="to-end" type="button" data-testid="to-end">To the end</button>
    <button id="reset" type="button" data-testid="reset">Reset ride</button>
    <label>Time warp
      <select id="warp" data-testid="warp">
        <option value="1">1×</option><option value="10">10×</option><option value="100" selected>100×</option><option value="1000">1000×</option>
      </select>
    </label>
    <button id="keep" type="button" class="secondary" data-testid="keep">Keep run for compare</button>
  </fieldset>
  <fieldset>
    <legend>Route</legend>
    <label>Route <select id="route" data-testid="route-select"></select></label>
    <label class="file">Import GPX, GeoJSON or KML
      <input id="import" type="file" accept=".gpx,.kml,.geojson,.json,application/gpx+xml,application/vnd.google-earth.kml+xml,application/geo+json" data-testid="route-import" />
    </label>
    <label>Grade smoothing window (m) <input id="grade-window" type="number" min="0" max="5000" step="10" data-testid="grade-window" aria-describedby="input-error" /></label>
    <p id="input-error" class="error field-error" role="alert" data-testid="error-grade-window"></p>
    <div class="export-buttons">
      <button id="export-gpx" type="button" class="secondary" data-testid="export-gpx">Route as GPX</button>
      <button id="export-geojson" type="button" class="secondary" data-testid="export-geojson">Route as GeoJSON</button>
      <button id="export-csv" type="button" class="secondary" data-testid="export-csv">Ride as CSV</button>
    </div>
    <p id="route-info" class="hint" aria-live="polite"></p>
    <details class="route-features" open>
      <summary>Stop signs, surface and wind</summary>
      <div id="route-features" data-testid="route-features"></div>
    </details>
  </fieldset>
  <fieldset class="bike" data-testid="bike-fieldset">
    <legend>Bike</legend>
    <p id="state-notes" class="error" role="alert" data-testid="state-notes"></p>
    <div id="bike-section" data-testid="bike-section"></div>
  </fieldset>
</form>
<section class="panel profile-panel" aria-label="Elevation profile">
  <label class="inline"><input id="profile-edit" type="checkbox" data-testid="profile-edit" /> Edit elevation: drag points of the profile</label>
  <div id="plot-elevation" data-testid="plot-elevation" class="plot"></div>
</section>
<section class="panel summary-panel" aria-label="Ride summary">
  <h2>Summary</h2>
  <p id="reload-notes" class="hint" aria-live="polite" data-testid="reload-notes"></p>
  <table id="summary" data-testid="summary"></table>
  <h2>Compare</h2>
  <table id="compare" data-testid="compare"></table>
</section>`;
