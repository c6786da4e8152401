/** The routes shipped in public/routes, in the order the route picker shows them. */
export const LIBRARY_ROUTES = [
  { id: 'thesis-s1-flat', label: 'Thesis scenario 1: flat road' },
  { id: 'thesis-s2', label: 'Thesis scenario 2: +2 %, −2 %, +1.5 %' },
  { id: 'thesis-s3', label: 'Thesis scenario 3: −2 %, +2 % (App. B.3)' },
  { id: 'reconstructed-shaker-to-downtown', label: 'Shaker Heights → downtown Cleveland (reconstructed, ch. I)' },
  { id: 'reconstructed-test-drive-1', label: 'Test drive 1, 12 mi (reconstructed, ch. VII)' },
  { id: 'reconstructed-test-drive-2', label: 'Test drive 2, 14.2 mi, regeneration (reconstructed, ch. VII)' },
  { id: 'reconstructed-test-drive-3', label: 'Test drive 3, 12 mi, pedal charging (reconstructed, ch. VII)' },
] as const;
