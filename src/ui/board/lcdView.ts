/**
 * The board's 16×2 character LCD (an HD44780 module on the CCS board), drawn from
 * decoded EB1 `L` lines. One cell per character, filled through textContent only:
 * an LCD row is serial text and never markup. A shorter row is padded with spaces,
 * as the protocol says; a longer one shows its first 16 characters, as the module
 * would (it has no more cells on the line).
 */
import { h } from './dom.ts';

export const LCD_COLUMNS = 16;
export const LCD_ROWS = 2;

/** A byte the HD44780's ROM has no printable glyph for in this font is shown as a block. */
const printable = (ch: string): string => (ch >= ' ' && ch <= '~' ? ch : '\u2588');

export class LcdView {
  readonly el: HTMLElement;
  private readonly cells: HTMLSpanElement[][] = [];
  private readonly rowEls: HTMLElement[] = [];
  private readonly rowsText: string[] = [];

  constructor() {
    this.el = h('div', { class: 'lcd', role: 'img', 'aria-label': 'Board LCD, 16 by 2 characters', 'data-testid': 'lcd' });
    for (let r = 0; r < LCD_ROWS; r++) {
      const row = h('div', { class: 'lcd-row', 'data-testid': `lcd-row-${r}` });
      const cells: HTMLSpanElement[] = [];
      for (let c = 0; c < LCD_COLUMNS; c++) {
        const cell = h('span', { class: 'lcd-cell', text: ' ' });
        cells.push(cell);
        row.append(cell);
      }
      this.cells.push(cells);
      this.rowEls.push(row);
      this.rowsText.push(' '.repeat(LCD_COLUMNS));
      this.el.append(row);
    }
    this.setBlank(true);
  }

  /** Shows a row's text (already decoded from the wire). */
  setRow(row: number, text: string): void {
    if (row < 0 || row >= LCD_ROWS) return;
    const chars = Array.from(text).slice(0, LCD_COLUMNS).map(printable);
    while (chars.length < LCD_COLUMNS) chars.push(' ');
    const cells = this.cells[row];
    chars.forEach((ch, c) => {
      if (cells[c].textContent !== ch) cells[c].textContent = ch;
    });
    this.rowsText[row] = chars.join('');
    // The whole decoded row, for a row longer than the module can show.
    this.rowEls[row].title = text;
    this.setBlank(false);
  }

  /** No board: the module shows nothing, as with the backlight off. */
  clear(): void {
    for (let r = 0; r < LCD_ROWS; r++) {
      for (const cell of this.cells[r]) cell.textContent = ' ';
      this.rowsText[r] = ' '.repeat(LCD_COLUMNS);
      this.rowEls[r].title = '';
    }
    this.setBlank(true);
  }

  private setBlank(blank: boolean): void {
    this.el.classList.toggle('lcd-off', blank);
  }

  get rows(): readonly string[] {
    return this.rowsText;
  }
}
