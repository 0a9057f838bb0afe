/**
 * Full-page messages for conditions where the app cannot run (no WebGL2, no WebAssembly,
 * a failed model load, a lost GPU context): the page must say so, never stay blank.
 */
import { h } from './dom';

export function showFatal(title: string, detail: string, actions: { label: string; run: () => void }[] = []): HTMLElement {
  document.getElementById('fatal')?.remove();
  const box = h(
    'div',
    { id: 'fatal', role: 'alert', 'data-testid': 'fatal' },
    h('h1', {}, title),
    h('p', {}, detail),
    ...actions.map((a) => h('button', { type: 'button', onclick: a.run }, a.label)),
  );
  document.body.append(box);
  return box;
}

export function hideFatal(): void {
  document.getElementById('fatal')?.remove();
}

export function toast(text: string, ms = 4000): void {
  const t = h('div', { class: 'toast', role: 'status' }, text);
  document.body.append(t);
  setTimeout(() => t.remove(), ms);
}
