/**
 * Text of any length in a line of the page: a route name can be 5 MB. Over `max`
 * characters it is shown cut, with a button that shows the whole text in a box that
 * scrolls instead of stretching the controls, and one that folds it again.
 */
export const SHORT_TEXT = 120;

export const shortText = (text: string, max = SHORT_TEXT): string => (text.length <= max ? text : `${text.slice(0, max - 1)}…`);

/** Shows text (cut over max characters) followed by rest, which is never cut. */
export function setLongText(el: HTMLElement, text: string, rest = '', max = SHORT_TEXT): void {
  el.replaceChildren();
  if (text.length <= max) {
    el.textContent = text + rest;
    return;
  }
  const short = document.createElement('span');
  short.textContent = shortText(text, max);
  const more = document.createElement('button');
  more.type = 'button';
  more.className = 'link-button';
  more.dataset.testid = 'long-text-more';
  more.textContent = `show all ${text.length.toLocaleString('en-US')} characters`;
  more.addEventListener('click', () => {
    const whole = document.createElement('div');
    whole.className = 'long-text';
    whole.dataset.testid = 'long-text-whole';
    whole.textContent = text;
    const less = document.createElement('button');
    less.type = 'button';
    less.className = 'link-button';
    less.textContent = 'show less';
    less.addEventListener('click', () => setLongText(el, text, rest, max));
    el.replaceChildren(whole, less, rest);
  });
  el.replaceChildren(short, ' ', more, rest);
}
