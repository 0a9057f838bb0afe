/**
 * Framing the food (issue 22, item 1: no panel ever covers the pan or the plate). The panels stay
 * where the page puts them; the view makes room instead: it finds the largest clear rectangle
 * of the screen (clearRect) and shifts and scales the camera's projection (a view offset, as
 * three.js's setViewOffset) so that the pan and the plate, seen from the camera's home
 * position, fill it (fitView). From the home camera, not the orbiting one: a learner who orbits
 * or zooms keeps that view, and layout changes re-frame it the same way each time. Pure
 * arithmetic in CSS pixels; app/layout.ts measures the page and the scene.
 */

export interface Rect {
  l: number;
  t: number;
  r: number;
  b: number;
}

/** A view offset: the projection shows the window (x, y, w / k, h / k) of the plain view. */
export interface ViewFit {
  x: number;
  y: number;
  k: number;
}

export const NO_FIT: ViewFit = { x: 0, y: 0, k: 1 };

/** Pixels kept between the food and a panel or the screen's edge. */
export const FRAME_MARGIN_PX = 8;
/** The food is not zoomed beyond this (a tiny pan on a big screen stays as the camera sees it). */
export const MAX_ZOOM = 1.35;
/** Nor shrunk below this: a screen full of panels still shows a pan one can see. */
export const MIN_ZOOM = 0.12;

export const overlaps = (a: Rect, b: Rect): boolean => a.l < b.r && b.l < a.r && a.t < b.b && b.t < a.b;

/**
 * The rectangle inside `view`, clear of every obstacle by `margin`, in which a box of aspect
 * `aspect` (width / height) fits largest. Every maximal clear rectangle has its left and right
 * edges on the view's or an obstacle's edges: for each such pair, the obstacles across it block
 * bands of height, and the gaps between the bands are the candidates. Ties keep the first found
 * (the leftmost, then the topmost).
 */
export function clearRect(view: Rect, obstacles: readonly Rect[], aspect: number, margin = FRAME_MARGIN_PX): Rect {
  const inner: Rect = { l: view.l + margin, t: view.t + margin, r: view.r - margin, b: view.b - margin };
  const obs = obstacles
    .map((o) => ({ l: o.l - margin, t: o.t - margin, r: o.r + margin, b: o.b + margin }))
    .filter((o) => overlaps(o, inner));
  const clamp = (x: number) => Math.min(inner.r, Math.max(inner.l, x));
  const xs = [...new Set([inner.l, inner.r, ...obs.flatMap((o) => [clamp(o.l), clamp(o.r)])])].sort((a, b) => a - b);
  const a = aspect > 0 && Number.isFinite(aspect) ? aspect : 1;
  let best: Rect = inner;
  let bestSize = -1;
  for (let i = 0; i < xs.length; i++) {
    for (let j = i + 1; j < xs.length; j++) {
      const l = xs[i]!;
      const r = xs[j]!;
      const bands = obs.filter((o) => o.l < r && l < o.r).sort((p, q) => p.t - q.t);
      let top = inner.t;
      const gaps: [number, number][] = [];
      for (const o of bands) {
        if (o.t > top) gaps.push([top, o.t]);
        top = Math.max(top, o.b);
      }
      if (inner.b > top) gaps.push([top, inner.b]);
      for (const [t, b] of gaps) {
        // The height of the largest box of this aspect that fits.
        const size = Math.min((r - l) / a, b - t);
        if (size > bestSize + 0.5) {
          bestSize = size;
          best = { l, t, r, b };
        }
      }
    }
  }
  return best;
}

/**
 * The view offset that maps `food` (its plain-view bounds) into `target`, centred, as large as
 * fits (between MIN_ZOOM and MAX_ZOOM). A point at plain pixel v is drawn at (v − x) · k.
 */
export function fitView(food: Rect, target: Rect): ViewFit {
  const fw = food.r - food.l;
  const fh = food.b - food.t;
  if (!(fw > 0 && fh > 0)) return NO_FIT;
  const k = Math.min(MAX_ZOOM, Math.max(MIN_ZOOM, Math.min((target.r - target.l) / fw, (target.b - target.t) / fh)));
  const fx = (food.l + food.r) / 2;
  const fy = (food.t + food.b) / 2;
  return { x: fx - (target.l + target.r) / 2 / k, y: fy - (target.t + target.b) / 2 / k, k };
}

/** Where the fit draws plain-view rectangle `r` (for tests and the layout's own check). */
export function applyFit(r: Rect, f: ViewFit): Rect {
  return { l: (r.l - f.x) * f.k, t: (r.t - f.y) * f.k, r: (r.r - f.x) * f.k, b: (r.b - f.y) * f.k };
}

/**
 * Eases the view from one fit to the next (a panel opening glides the food aside rather than
 * jumping it), in the food's screen terms: its drawn centre and scale move, not the raw offset.
 */
export class FitEase {
  private cur: { cx: number; cy: number; k: number } | null = null;
  private want: { cx: number; cy: number; k: number } | null = null;
  private food: Rect | null = null;

  /** The fit to ease towards, for the food's plain bounds. */
  aim(food: Rect, fit: ViewFit): void {
    const fx = (food.l + food.r) / 2;
    const fy = (food.t + food.b) / 2;
    this.food = food;
    this.want = { cx: (fx - fit.x) * fit.k, cy: (fy - fit.y) * fit.k, k: fit.k };
    this.cur ??= { ...this.want };
  }

  /** Advances `dt` s (a time constant of 0.12 s; a stalled frame lands at once) and returns the fit. */
  step(dt: number): ViewFit {
    const c = this.cur;
    const w = this.want;
    const food = this.food;
    if (!c || !w || !food) return NO_FIT;
    const u = dt > 0 ? 1 - Math.exp(-dt / 0.12) : 0;
    c.cx += (w.cx - c.cx) * u;
    c.cy += (w.cy - c.cy) * u;
    c.k += (w.k - c.k) * u;
    if (this.settled) Object.assign(c, w);
    const fx = (food.l + food.r) / 2;
    const fy = (food.t + food.b) / 2;
    return { x: fx - c.cx / c.k, y: fy - c.cy / c.k, k: c.k };
  }

  /** Within half a pixel and 0.1 % of scale of where it is going. */
  get settled(): boolean {
    const c = this.cur;
    const w = this.want;
    return !c || !w || (Math.abs(c.cx - w.cx) < 0.5 && Math.abs(c.cy - w.cy) < 0.5 && Math.abs(c.k - w.k) < 1e-3 * w.k);
  }
}
