/**
 * Elevation and grade against distance (Plotly), with hover linked to the map and
 * a marker that follows the ride.
 */
import Plotly, { type PlotlyHTMLElement } from 'plotly.js-basic-dist-min';
import type { Units } from './unitSystem.ts';

export interface Profile {
  distance_m: number[];
  elevation_m: number[];
  grade_pct: number[];
}

const CONFIG = { responsive: true, displaylogo: false };

export class ProfileView {
  private profile: Profile = { distance_m: [], elevation_m: [], grade_pct: [] };
  private ready: Promise<PlotlyHTMLElement>;

  constructor(private readonly el: HTMLElement, private units: Units, onHover: (k: number) => void) {
    this.ready = Plotly.newPlot(el, [], this.layout(), CONFIG);
    void this.ready.then((plot) => {
      plot.on('plotly_hover', (e) => onHover(e.points[0]?.pointIndex ?? -1));
      plot.on('plotly_unhover', () => onHover(-1));
    });
  }

  private layout(): object {
    const u = this.units;
    return {
      margin: { l: 50, r: 50, t: 10, b: 40 },
      showlegend: true,
      legend: { orientation: 'h', y: 1.12 },
      xaxis: { title: { text: `distance (${u.distanceLabel})` } },
      yaxis: { title: { text: `elevation (${u.elevationLabel})` } },
      yaxis2: { title: { text: 'grade (%)' }, overlaying: 'y', side: 'right', zeroline: false },
      shapes: [],
    };
  }

  async show(profile: Profile, units: Units): Promise<void> {
    this.profile = profile;
    this.units = units;
    const x = profile.distance_m.map(units.distance);
    await Plotly.react(
      this.el,
      [
        { x, y: profile.elevation_m.map(units.elevation), name: 'elevation', type: 'scatter', mode: 'lines', line: { color: '#0b5cad' } },
        { x, y: profile.grade_pct, name: 'grade', type: 'scatter', mode: 'lines', yaxis: 'y2', line: { color: '#64748b', dash: 'dot', shape: 'hv' } },
      ],
      this.layout(),
      CONFIG,
    );
  }

  /** A vertical line where the bike is. */
  async showPosition(distance_m: number | undefined): Promise<void> {
    const shapes =
      distance_m === undefined
        ? []
        : [{ type: 'line', xref: 'x', yref: 'paper', x0: this.units.distance(distance_m), x1: this.units.distance(distance_m), y0: 0, y1: 1, line: { color: '#c2410c', width: 2 } }];
    await Plotly.relayout(this.el, { shapes });
  }

  highlight(k: number): void {
    if (k < 0 || k >= this.profile.distance_m.length) Plotly.Fx.unhover(this.el);
    else Plotly.Fx.hover(this.el, [{ curveNumber: 0, pointNumber: k }]);
  }
}
