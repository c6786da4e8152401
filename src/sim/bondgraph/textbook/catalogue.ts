/**
 * The textbook graphs' ids and labels without their files, for what must know them before the
 * files are loaded (the panel's selector, a stored selection): index.ts adds the JSON.
 */
export const TEXTBOOK_CATALOGUE = [
  { id: 'quarter-car', label: 'Quarter-car suspension' },
  { id: 'dc-motor-gear', label: 'DC motor with a gear train' },
  { id: 'hydraulic-line', label: 'Hydraulic line with an orifice' },
  { id: 'coulomb-mass', label: 'Mass with Coulomb friction' },
] as const;

export type TextbookId = (typeof TEXTBOOK_CATALOGUE)[number]['id'];
