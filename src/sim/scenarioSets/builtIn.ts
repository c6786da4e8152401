/** Sets the page starts with: the thesis's own with-and-without comparisons (chapter V). */
import type { ScenarioSet } from './schema.ts';

export const BUILT_IN_SETS: readonly ScenarioSet[] = [
  {
    name: 'Thesis scenario 2 with and without regeneration',
    description: '§5.2.2, figures 5.14–5.19, Table 5.3: the same profile in battery mode and in regeneration mode (thesis model).',
    runs: [
      { label: 'battery mode', scenario: 'thesis-s2-battery', model: 'thesis' },
      { label: 'regeneration', scenario: 'thesis-s2-regen', model: 'thesis' },
    ],
  },
  {
    name: 'Thesis scenario 3 with and without regeneration',
    description: '§5.2.3, figures 5.20–5.26 (thesis model).',
    runs: [
      { label: 'battery mode', scenario: 'thesis-s3-battery', model: 'thesis' },
      { label: 'regeneration', scenario: 'thesis-s3-regen', model: 'thesis' },
    ],
  },
  {
    name: 'Thesis scenario 1: 700 N against 800 N rider',
    description: '§5.2.1, Table 5.1: a heavier rider on the flat road (thesis model).',
    runs: [
      { label: '700 N rider', scenario: 'thesis-s1-battery-70', model: 'thesis' },
      { label: '800 N rider', scenario: 'thesis-s1-battery-80', model: 'thesis' },
    ],
  },
];
