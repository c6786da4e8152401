/**
 * The messages of serial protocols EB1 and EB2 (docs/serial-protocol.md) as typed values.
 * The codec (codec.ts) turns bytes into these and back; views read only these.
 * Text fields hold decoded plain text: a view must show them as text, never as markup.
 */
/** EB1: the version an EB1 board's hello says; EB2 (CRC-16 framing) is 2, the highest this page speaks. */
export const PROTOCOL_VERSION = 1;
export const PROTOCOL_VERSION_EB2 = 2;
export const PROTOCOL_VERSION_MAX = 2;
/** A line's framing, which is also the protocol version it belongs to: 1 = XOR only, 2 = XOR and CRC-16. */
export type Framing = 1 | 2;

export type BoardKey = '0' | '1' | '2' | '3' | '4' | '5' | '6' | '7' | '8' | '9' | '*' | '#';
export type BoardModeName = 'OFF' | 'POWER' | 'REGEN';
export type BoardScreenName = 'MAIN' | 'GEAR';

export interface HelloMessage { type: 'hello'; version: number; board: string; adc_bits: 8 | 10; period_ms: number }
export interface LcdMessage { type: 'lcd'; row: 0 | 1; text: string }
export interface KeyMessage { type: 'key'; key: BoardKey; source?: 'L' | 'R' }
export interface ModeMessage { type: 'mode'; mode: BoardModeName; portb: number; screen: BoardScreenName; wait: boolean }
export interface GearMessage { type: 'gear'; gear: number; setpoint_adc: number; position_adc: number }
export interface TelemetryMessage {
  type: 'telemetry';
  seq: number;
  t_ms: number;
  vbat_adc: number;
  ibat_adc: number;
  hall_period_us: number;
  pot_adc: number;
  rx_bad: number;
}
export interface QueryMessage { type: 'query' }
export interface PidMessage { type: 'pid'; kp: number; ki_milli: number; kd: number }
/** An EB2 board's offer (V), sent in EB1 framing just before its hello. */
export interface VersionsMessage { type: 'versions'; max_version: number }

export type BoardMessage = HelloMessage | LcdMessage | KeyMessage | ModeMessage | GearMessage | TelemetryMessage | QueryMessage | PidMessage | VersionsMessage;

/** Telemetry in SI units, by the scaling of docs/serial-protocol.md. */
export interface TelemetrySample {
  t_ms: number;
  battery_v: number;
  battery_a: number;
  wheel_speed_mps: number;
  pot_adc: number;
}
