/**
 * One EB1/EB2 message as a short line of plain text for the log view ("L1 'OFF   G3 y 100  '").
 * The result is shown with textContent; quoting keeps the spaces of an LCD row visible.
 */
import type { BoardMessage } from '../../serial/messages.ts';

const hex2 = (v: number) => v.toString(16).toUpperCase().padStart(2, '0');

export function describeMessage(m: BoardMessage): string {
  switch (m.type) {
    case 'hello':
      return `hello: protocol ${m.version}, board '${m.board}', ${m.adc_bits}-bit ADC, ${m.period_ms} ms pass`;
    case 'lcd':
      return `LCD row ${m.row}: '${m.text}'`;
    case 'key':
      return `key ${m.key}${m.source === 'L' ? ' (board keypad)' : m.source === 'R' ? ' (from the page)' : ''}`;
    case 'mode':
      return `mode ${m.mode}${m.wait ? ' (relay dead time)' : ''}, PORTB ${hex2(m.portb)}, screen ${m.screen}`;
    case 'gear':
      return `gear ${m.gear}, set point ${m.setpoint_adc}, position ${m.position_adc}`;
    case 'telemetry':
      return `telemetry #${m.seq} t ${m.t_ms} ms: vbat ${m.vbat_adc}, ibat ${m.ibat_adc}, hall ${m.hall_period_us} µs, pot ${m.pot_adc}, rx_bad ${m.rx_bad}`;
    case 'query':
      return 'query';
    case 'pid':
      return `PID gains: kp ${m.kp}, ki ${m.ki_milli / 1000}, kd ${m.kd}`;
    case 'versions':
      return `offers protocol up to ${m.max_version} (EB2: CRC-16)`;
  }
}
