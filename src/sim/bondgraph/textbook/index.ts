/**
 * Textbook bond graphs beside the thesis's figures (public/bondgraphs): small, standard systems a
 * student meets first, each with its closed form in its notes and a test against it
 * (tests/bondgraphSimulate*.test.ts). Files in the graph format (docs/bondgraph.md), with the
 * simulation fields where a graph needs them (a nonlinear law, a source signal, initial states).
 */
import coulombMass from './coulomb-mass.json';
import dcMotorGear from './dc-motor-gear.json';
import hydraulicLine from './hydraulic-line.json';
import quarterCar from './quarter-car.json';
import { TEXTBOOK_CATALOGUE, type TextbookId } from './catalogue.ts';

export interface TextbookGraph {
  id: string;
  label: string;
  /** The file's JSON, to be parsed with parseBondGraph. */
  json: unknown;
}

const FILES: Record<TextbookId, unknown> = { 'quarter-car': quarterCar, 'dc-motor-gear': dcMotorGear, 'hydraulic-line': hydraulicLine, 'coulomb-mass': coulombMass };

export const TEXTBOOK_GRAPHS: readonly TextbookGraph[] = TEXTBOOK_CATALOGUE.map((g) => ({ ...g, json: FILES[g.id] }));

export function textbookGraph(id: string): TextbookGraph | undefined {
  return TEXTBOOK_GRAPHS.find((g) => g.id === id);
}
