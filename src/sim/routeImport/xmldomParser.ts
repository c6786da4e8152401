/**
 * @xmldom/xmldom as an XmlParse: pure JavaScript, so it serves Node, workers and
 * tests alike. Errors and fatal errors stop the parse with xmldom's own message;
 * warnings (e.g. a missing XML declaration) do not.
 */
import { DOMParser } from '@xmldom/xmldom';
import type { XmlParse } from './xmlParser.ts';

export const xmldomParser: XmlParse = (text) => {
  let first: string | undefined;
  const parser = new DOMParser({
    onError: (level, message) => {
      if (level === 'warning') return;
      first ??= message;
      throw new Error(message);
    },
  });
  try {
    return parser.parseFromString(text, 'text/xml');
  } catch (e) {
    throw new Error(first ?? (e instanceof Error ? e.message : String(e)));
  }
};
