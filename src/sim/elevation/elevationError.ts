/** Every failure of the elevation client; kind says which bound or response failed, status and reason come from the API. */
export type ElevationErrorKind =
  | 'bad-input'
  | 'too-many-points'
  | 'budget'
  | 'http'
  | 'rate-limited'
  | 'timeout'
  | 'aborted'
  | 'network'
  | 'malformed'
  | 'wrong-length';

export class ElevationError extends Error {
  override name = 'ElevationError';
  constructor(
    readonly kind: ElevationErrorKind,
    message: string,
    readonly status?: number,
    readonly reason?: string,
  ) {
    super(message);
  }
}
