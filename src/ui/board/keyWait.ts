/**
 * The keypad's note for keys sent to the virtual board while the ride stands still. The board
 * runs on the ride's clock (native/rig.c steps it with the plant, one 50 ms pass at a time), so
 * a key sent while the ride is paused waits in the board's receiver and its key queue until the
 * ride plays; stepping the board alone would let its clock and telemetry run ahead of the ride.
 * Saying so at the moment of the press, beside the keys, is the choice documented in
 * docs/serial-protocol.md ("The virtual board's clock").
 */
import type { BoardKey } from '../../serial/messages.ts';

/** The board's queue for keys from the page (native/board.h BOARD_KEYQ_CAP); more are refused and counted in rx_bad. */
const BOARD_KEY_QUEUE = 16;

/** What the keypad says of keys sent to the virtual board while its clock stands. */
export function keyWaitText(keys: readonly BoardKey[], rideOver: boolean): string {
  const shown = keys.slice(0, BOARD_KEY_QUEUE).join(' ');
  const list = keys.length === 1 ? `Key ${shown}` : `Keys ${shown}${keys.length > BOARD_KEY_QUEUE ? ` and ${keys.length - BOARD_KEY_QUEUE} more` : ''}`;
  const [them, they] = keys.length === 1 ? ['it', 'it does'] : ['them', 'they do'];
  if (rideOver) {
    return `${list} sent, but the ride has ended and the board's clock stopped with it, so ${they} nothing. Reset the ride (Ride view), then press Play.`;
  }
  const full = keys.length > BOARD_KEY_QUEUE ? ` The board's key queue holds ${BOARD_KEY_QUEUE}: the rest are refused (counted in rx_bad).` : '';
  return `${list} sent and waiting: the board runs on the ride's clock and reads ${them} at its next 50 ms pass once the ride plays. Press Play.${full}`;
}
