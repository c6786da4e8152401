/** XML character and entity references, decoded the way a DOM's textContent and getAttribute do. */
const NAMED: Record<string, string> = { amp: '&', lt: '<', gt: '>', quot: '"', apos: "'" };
const REF = /&(?:(amp|lt|gt|quot|apos)|#([0-9]+)|#x([0-9a-fA-F]+));/g;
/** Only the references XML itself defines; anything else makes a document the fast path declines. */
export const VALID_REF = /&(?:amp|lt|gt|quot|apos|#[0-9]+|#x[0-9a-fA-F]+);/y;

export function decodeXmlText(s: string): string {
  if (!s.includes('&')) return s;
  return s.replace(REF, (_, named: string | undefined, dec: string | undefined, hex: string | undefined) =>
    named ? NAMED[named] : String.fromCodePoint(dec ? Number(dec) : Number.parseInt(hex as string, 16)),
  );
}

/** Every '&' starts a reference XML defines (no DTD entities). */
export function onlyXmlRefs(text: string): boolean {
  for (let at = text.indexOf('&'); at >= 0; at = text.indexOf('&', at + 1)) {
    VALID_REF.lastIndex = at;
    if (!VALID_REF.test(text)) return false;
  }
  return true;
}

export function escapeXml(s: string): string {
  return s.replace(/[<>&"']/g, (c) => `&${({ '<': 'lt', '>': 'gt', '&': 'amp', '"': 'quot', "'": 'apos' } as const)[c as '<']};`);
}
