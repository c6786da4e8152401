/** A refused scheduler command or input; field names what was wrong (a setting, "warp", "grade", …). */
export class SchedulerInputError extends Error {
  override name = 'SchedulerInputError';
  constructor(
    readonly field: string,
    message: string,
  ) {
    super(message);
  }
}
