/**
 * Leaflet-Geoman is a script that extends the global L, and maps get its tools
 * only if it ran before they were created. Importing this module first puts
 * Leaflet on globalThis so that the plugin import that follows can find it.
 */
import L from 'leaflet';

(globalThis as unknown as { L: typeof L }).L = L;

export default L;
