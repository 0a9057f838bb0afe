/**
 * Panels that behave: Escape closes the panel opened last (the study, the toss lesson, then the
 * controls help and the settings), a modal dialog keeps Tab inside itself, and a panel that
 * closes leaves no focus behind on a hidden element. Placement (none under another, none over
 * the HUD's numbers or the settings bar) is style.css's: the panels sit above lil-gui and the
 * non-modal ones in the column between the HUD and the settings (e2e/17-panels checks both).
 */

export interface Closable {
  /** Whether it is open now. */
  readonly open: boolean;
  close(): void;
}

export class Panels {
  private readonly entries: { panel: Closable; openedAt: number }[] = [];
  private clock = 0;

  /** Listens for Escape on `target` (window in the app). */
  constructor(target: Pick<Window, 'addEventListener'> = window) {
    target.addEventListener('keydown', (e: Event) => {
      const k = e as KeyboardEvent;
      if (k.key !== 'Escape' && k.code !== 'Escape') return;
      if (this.closeTop()) k.preventDefault();
    });
  }

  /** Adds a panel; `openedAt` order decides which one Escape closes first. */
  add(panel: Closable): void {
    if (!this.entries.some((e) => e.panel === panel)) this.entries.push({ panel, openedAt: 0 });
  }

  /** Call when `panel` opens: it becomes the first that Escape closes. */
  opened(panel: Closable): void {
    this.add(panel);
    this.entries.find((e) => e.panel === panel)!.openedAt = ++this.clock;
  }

  /** Closes the open panel opened last; false when none is open. */
  closeTop(): boolean {
    const open = this.entries.filter((e) => e.panel.open).sort((a, b) => b.openedAt - a.openedAt);
    const top = open[0];
    if (!top) return false;
    top.panel.close();
    return true;
  }
}

/** The app's one set of panels (Escape is handled once, on the window). */
let shared: Panels | null = null;
export function panels(): Panels {
  shared ??= new Panels();
  return shared;
}

/** The focusable controls inside `root`, in document (Tab) order. */
export function focusables(root: HTMLElement): HTMLElement[] {
  return [...root.querySelectorAll<HTMLElement>('button, input, select, textarea, a[href], summary, [tabindex]:not([tabindex="-1"])')].filter(
    (el) => !(el as HTMLButtonElement).disabled && el.getClientRects().length > 0,
  );
}

/**
 * Keeps Tab and Shift+Tab inside `root` while `active()` (a modal dialog): from the last control
 * Tab goes to the first, and back.
 */
export function trapTab(root: HTMLElement, active: () => boolean): void {
  root.addEventListener('keydown', (e) => {
    if (e.key !== 'Tab' || !active()) return;
    const list = focusables(root);
    if (list.length === 0) return;
    const first = list[0]!;
    const last = list[list.length - 1]!;
    const at = document.activeElement;
    if (e.shiftKey && (at === first || !root.contains(at))) {
      e.preventDefault();
      last.focus();
    } else if (!e.shiftKey && (at === last || !root.contains(at))) {
      e.preventDefault();
      first.focus();
    }
  });
}

/** Before hiding `root`: a focus inside it goes back to the page (keys then reach the pan). */
export function releaseFocus(root: HTMLElement): void {
  const a = document.activeElement as HTMLElement | null;
  if (a && a !== document.body && root.contains(a)) a.blur();
}
