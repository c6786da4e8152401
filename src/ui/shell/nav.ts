/**
 * The view tabs. Each is a real link (?view=…, so a new tab or a copied address opens that
 * view); a plain click switches in place and adds a history entry, and Back and Forward
 * switch back. The one shown carries aria-current="page".
 */
import { h } from '../dom.ts';
import { VIEWS, type ViewName } from './context.ts';
import { urlForView, viewFromUrl } from './viewUrl.ts';

export interface Nav {
  el: HTMLElement;
  mark(view: ViewName): void;
  dispose(): void;
}

export function mountNav(onShow: (view: ViewName) => void): Nav {
  const links = new Map<ViewName, HTMLAnchorElement>();
  const el = h('nav', { class: 'views', 'aria-label': 'Views', 'data-testid': 'nav' });
  for (const v of VIEWS) {
    const a = h('a', { href: urlForView(location.href, v.name), 'data-testid': `nav-${v.name}`, 'data-view': v.name, text: v.label });
    a.addEventListener('click', (e) => {
      if (e.button !== 0 || e.metaKey || e.ctrlKey || e.shiftKey || e.altKey) return;
      e.preventDefault();
      if (viewFromUrl(location.href) !== v.name) history.pushState(null, '', urlForView(location.href, v.name));
      onShow(v.name);
    });
    links.set(v.name, a);
    el.append(a);
  }
  const onPop = () => onShow(viewFromUrl(location.href));
  addEventListener('popstate', onPop);
  return {
    el,
    mark(view) {
      for (const [name, a] of links) {
        if (name === view) a.setAttribute('aria-current', 'page');
        else a.removeAttribute('aria-current');
        // The other parameters may have changed since (a share link, a sweep): keep them.
        a.href = urlForView(location.href, name);
      }
    },
    dispose() {
      removeEventListener('popstate', onPop);
      el.remove();
    },
  };
}
