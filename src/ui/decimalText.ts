/**
 * A number as a person types it, in their locale. A number input would not do: Chromium drops a comma it
 * does not expect ("70,5" arrives as 705) and hands "abc" over as "", so the field would show one value
 * and the ride use another. Here the text is read whole: the locale's decimal mark is accepted (a point
 * always is), a group mark is refused rather than guessed at, and anything else is refused by name.
 */
export type DecimalResult = { ok: true; value: number } | { ok: false; reason: string };

/** The decimal mark of a locale ("." for en-US, "," for de-DE). */
export function decimalMark(locale: string | undefined): string {
  try {
    return new Intl.NumberFormat(locale).formatToParts(1.5).find((p) => p.type === 'decimal')?.value ?? '.';
  } catch {
    return '.';
  }
}

const PLAIN = /^[-+]?(\d+\.?\d*|\.\d+)(e[-+]?\d+)?$/i;

export function parseDecimal(text: string, locale: string | undefined): DecimalResult {
  const t = text.trim();
  if (t === '') return { ok: false, reason: 'empty' };
  if (PLAIN.test(t)) return { ok: true, value: Number(t) };
  const mark = decimalMark(locale);
  if (mark === ',' && /^[-+]?(\d+,?\d*|,\d+)(e[-+]?\d+)?$/i.test(t)) return { ok: true, value: Number(t.replace(',', '.')) };
  if (/^[-+]?\d*[.,]\d*[.,]/.test(t) || (mark !== ',' && /^[-+]?\d+,\d+$/.test(t))) {
    return {
      ok: false,
      reason: mark === ','
        ? `"${t}" is not a number: use one decimal mark (a comma or a point) and no thousands separator`
        : `"${t}" is not a number: use a point for decimals, e.g. ${t.replace(/,/g, '.')}, and no thousands separator`,
    };
  }
  return { ok: false, reason: `"${t}" is not a number` };
}
