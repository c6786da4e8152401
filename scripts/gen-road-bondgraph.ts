/**
 * Writes public/bondgraphs/road-all-on.json: the road model's bond graph with every element on
 * (a headwind, a pedalling rider, the passive chain), so the CLI and the editor's import can
 * take it as a file. tests/bondgraphRoad.test.ts keeps the file equal to the builder's output.
 */
import { writeFileSync } from 'node:fs';
import { docFromGraph, docToJson } from '../src/sim/bondgraph/editableGraph.ts';
import { ALL_ON, buildRoadGraph } from '../src/sim/bondgraph/roadGraph.ts';

writeFileSync(new URL('../public/bondgraphs/road-all-on.json', import.meta.url), docToJson(docFromGraph(buildRoadGraph(ALL_ON))));
