/**
 * Sets the page starts with. Each compares set-ups where the compared thing acts: a regeneration
 * set brakes where the bike can regenerate, so its runs differ in regenerated and net energy
 * (tests/builtInSets.test.ts rides every run and checks it). The thesis scenarios themselves are
 * the thesis's and stay as they are (scenarios.ts); where one needs a change to show anything
 * (scenario 2, unpedalled, crawls up its first climb until the pack's cut-off, before the descent), the set states it.
 */
import type { ScenarioSet } from './schema.ts';

const MPS_PER_MPH = 0.44704;

export const BUILT_IN_SETS: readonly ScenarioSet[] = [
  {
    name: 'Scenario 3 on the road model: battery mode against regeneration mode, braking to 12 mph downhill',
    description:
      'The prototype (road model, passive rectifier–boost chain) on scenario 3\'s profile, the rider braking to 12 mph on the −2 % descent, as in the README\'s screenshot. ' +
      'The chain only charges while braking, so both runs brake the same; without braking the two runs are identical. The pack reaches the 43.6 V cut-off long after the profile\'s 8 mi of hills.',
    runs: [
      { label: 'battery mode', scenario: 'thesis-s3-battery', model: 'road', preset: 'prototype', settings: { rider_speed_limit_mps: 12 * MPS_PER_MPH } },
      { label: 'regeneration mode', scenario: 'thesis-s3-regen', model: 'road', preset: 'prototype', settings: { rider_speed_limit_mps: 12 * MPS_PER_MPH } },
    ],
  },
  {
    name: 'Test drive 2 on a 500 W direct-drive bike: controller regeneration off and on',
    description:
      'The reconstructed 14.2 mi test drive 2 (15 stop signs, 1424 ft of descent) on the direct-drive preset, the rider braking at every stop sign and to 15 mph on descents (as docs/validation.md\'s test 2); ' +
      'only ctrl_regen_on differs. Both reach the route\'s end: the difference is in net battery energy and energy regenerated.',
    runs: [
      { label: 'regeneration off', route: 'reconstructed-test-drive-2', model: 'road', preset: 'dd-500w-48v-regen', settings: { ctrl_regen_on: 0, rider_speed_limit_mps: 15 * MPS_PER_MPH } },
      { label: 'regeneration on', route: 'reconstructed-test-drive-2', model: 'road', preset: 'dd-500w-48v-regen', settings: { ctrl_regen_on: 1, rider_speed_limit_mps: 15 * MPS_PER_MPH } },
    ],
  },
  {
    name: 'Thesis scenario 3 (thesis model): battery mode against regeneration mode',
    description:
      '§5.2.3, figures 5.20–5.26, as the thesis defines it. Regeneration charges the pack on the −2 % descent, yet the range falls: the thesis model has no air drag, ' +
      'so in battery mode the bike runs away downhill (26 mph) and carries that speed up the next climb, while regeneration holds it near 10 mph (docs/validation.md).',
    runs: [
      { label: 'battery mode', scenario: 'thesis-s3-battery', model: 'thesis' },
      { label: 'regeneration mode', scenario: 'thesis-s3-regen', model: 'thesis' },
    ],
  },
  {
    name: 'Thesis scenario 2 pedalled at 1.162 N·m (thesis model): battery mode against regeneration mode',
    description:
      '§5.2.2, Table 5.3. As the thesis scenarios are defined here (no pedalling, its pedal torque is not given) the bike crawls up the first +2 % climb (0.07 mph at the end) until its pack reaches the 40 V cut-off at 2.98 mi, ' +
      'before the descent at 3 mi, so the two modes ride identically. 1.162 N·m of pedalling, the constant torque that gives Table 5.3\'s 17 mi with regeneration ' +
      '(docs/validation.md), carries both over the climb, and regeneration acts on the descent.',
    runs: [
      { label: 'battery mode', scenario: 'thesis-s2-battery', model: 'thesis', settings: { pedal_torque_nm: 1.162 } },
      { label: 'regeneration mode', scenario: 'thesis-s2-regen', model: 'thesis', settings: { pedal_torque_nm: 1.162 } },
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
