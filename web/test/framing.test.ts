import { describe, expect, it } from 'vitest';
import { applyFit, clearRect, FitEase, fitView, MAX_ZOOM, overlaps, type Rect } from '../src/scene/framing';

const view: Rect = { l: 0, t: 0, r: 960, b: 600 };
const hud: Rect = { l: 10, t: 10, r: 254, b: 190 };
const buttons: Rect = { l: 358, t: 508, r: 950, b: 590 };
const gui: Rect = { l: 650, t: 8, r: 950, b: 500 };

describe('framing: the food fills the largest clear rectangle', () => {
  it('with no panel the clear rectangle is the view less its margin', () => {
    expect(clearRect(view, [], 2)).toEqual({ l: 8, t: 8, r: 952, b: 592 });
  });

  it('the clear rectangle meets no panel (with its margin) for boxes of any aspect', () => {
    for (const aspect of [0.5, 1, 2, 3]) {
      const r = clearRect(view, [hud, buttons, gui], aspect);
      for (const p of [hud, buttons, gui]) expect(overlaps(r, { l: p.l - 7.9, t: p.t - 7.9, r: p.r + 7.9, b: p.b + 7.9 })).toBe(false);
      expect(r.r - r.l).toBeGreaterThan(0);
      expect(r.b - r.t).toBeGreaterThan(0);
    }
  });

  it('a wide food takes the band below the HUD, not the strip beside it', () => {
    const r = clearRect(view, [hud, buttons], 2.5);
    expect(r.t).toBeGreaterThanOrEqual(hud.b + 8);
    expect(r.r - r.l).toBeGreaterThan(900);
  });

  it('fitView maps the food inside the target, centred, within the zoom limits', () => {
    const food: Rect = { l: -160, t: 85, r: 733, b: 439 };
    const target: Rect = { l: 8, t: 198, r: 952, b: 500 };
    const f = fitView(food, target);
    const drawn = applyFit(food, f);
    expect(drawn.l).toBeGreaterThanOrEqual(target.l - 1e-9);
    expect(drawn.r).toBeLessThanOrEqual(target.r + 1e-9);
    expect(drawn.t).toBeGreaterThanOrEqual(target.t - 1e-9);
    expect(drawn.b).toBeLessThanOrEqual(target.b + 1e-9);
    expect((drawn.l + drawn.r) / 2).toBeCloseTo((target.l + target.r) / 2, 6);
    expect(fitView({ l: 400, t: 300, r: 410, b: 310 }, view).k).toBe(MAX_ZOOM);
  });

  it('the ease arrives at the fit and reports when it has', () => {
    const food: Rect = { l: 100, t: 100, r: 500, b: 300 };
    const e = new FitEase();
    e.aim(food, fitView(food, view));
    e.step(0.016);
    expect(e.settled).toBe(true);
    const target = fitView(food, { l: 300, t: 200, r: 900, b: 580 });
    e.aim(food, target);
    expect(e.settled).toBe(false);
    for (let i = 0; i < 200; i++) e.step(0.016);
    expect(e.settled).toBe(true);
    const f = e.step(0.016);
    expect(f.k).toBeCloseTo(target.k, 6);
    expect(f.x).toBeCloseTo(target.x, 3);
  });
});
