/**
 * The plating lesson (issue 10, 盛り付け): "serve the rice onto the plate". From the volumes and
 * the plate heap's rice heights (BodyFrame.height of Body.Plate: the model's f64 heights, one
 * per lattice point, not the drawn mesh's, which sits lower and leaves out thin rice) it reports the share served (plate ÷ serving), the rice lost to the counter, and the
 * served pile's height and footprint. Pure functions: no DOM, no wasm, unit-tested.
 */
import type { Volumes } from '../wasm/chahan';

/**
 * A lattice point counts as covered when its rice is deeper than this, m: about a third of a
 * grain of rice (≈ 3 mm across), so a stray grain's smear does not inflate the footprint.
 */
export const PILE_COVER_MIN_M = 0.001;

export interface PlatingReport {
  /** Plate ÷ serving, 0..1 (0 for an empty serving). */
  servedShare: number;
  servedM3: number;
  /** On the counter (missed the plate and the pan), m³. */
  counterM3: number;
  /** Highest rice on the plate, m above the plate's floor. */
  pileHeightM: number;
  /** Area of the plate covered deeper than PILE_COVER_MIN_M, m² (points × the lattice's cell area). */
  footprintM2: number;
  /** Diameter of the circle of that area, m (how wide the pile reads). */
  footprintDiameterM: number;
}

/**
 * `height` holds the plate lattice's rice heights, m (NaN/negative entries are ignored: they
 * carry no rice); `cellAreaM2` the floor each point stands for (BodyShape.cellAreaM2: the
 * plate's ring lattice has equal cells, but they are not spacing²).
 */
export function platingReport(v: Volumes, height: ArrayLike<number>, cellAreaM2: number): PlatingReport {
  let top = 0;
  let covered = 0;
  for (let i = 0; i < height.length; i++) {
    const z = height[i]!;
    if (!(z > 0)) continue;
    if (z > top) top = z;
    if (z > PILE_COVER_MIN_M) covered++;
  }
  const area = cellAreaM2 > 0 ? covered * cellAreaM2 : 0;
  return {
    servedShare: v.initial > 0 ? v.plate / v.initial : 0,
    servedM3: v.plate,
    counterM3: v.counter,
    pileHeightM: top,
    footprintM2: area,
    footprintDiameterM: 2 * Math.sqrt(area / Math.PI),
  };
}

/** One line for the panel: "62 % served (372 mL), 18 mL on the counter, pile 3.1 cm high, 11 cm across". */
export function describePlating(r: PlatingReport): string {
  return (
    `${Math.round(r.servedShare * 100)} % served (${(r.servedM3 * 1e6).toFixed(0)} mL), ` +
    `${(r.counterM3 * 1e6).toFixed(0)} mL on the counter, pile ${(r.pileHeightM * 100).toFixed(1)} cm high, ` +
    `${(r.footprintDiameterM * 100).toFixed(0)} cm across (${(r.footprintM2 * 1e4).toFixed(0)} cm²)`
  );
}

/** Rice on the counter (share of the serving) above which losing less comes first. */
export const PLATING_LOST_ADVICE_SHARE = 0.05;
/** Served share under which serving more comes next (the task: serve as much as you can). */
export const PLATING_SERVE_MORE_SHARE = 0.8;
/** A pile higher than this (m) reads as a heap: spread it. */
export const PLATING_PILE_HIGH_M = 0.06;

export interface PlatingAdvice {
  key: 'less-lost' | 'serve-more' | 'spread' | 'keep';
  text: string;
}

/**
 * One concrete piece of advice from the plate's own figures (`servingM3`: the serving): rice lost
 * to the counter first, then too little served, then a pile too high; else keep. null while
 * nothing has left the pan.
 */
export function platingAdvice(r: PlatingReport, servingM3: number): PlatingAdvice | null {
  if (!(servingM3 > 0) || r.servedM3 + r.counterM3 < 1e-6) return null;
  const ml = (m3: number) => `${(m3 * 1e6).toFixed(0)} mL`;
  const pct = (x: number) => `${Math.round(100 * x)} %`;
  if (r.counterM3 / servingM3 > PLATING_LOST_ADVICE_SHARE) {
    return { key: 'less-lost', text: `Less lost: ${ml(r.counterM3)} fell on the counter. Bring the pan over the plate first (L moves it, Q lifts it), then tilt slowly (→ without Shift).` };
  }
  if (r.servedShare < PLATING_SERVE_MORE_SHARE) {
    return { key: 'serve-more', text: `Serve more: ${pct(r.servedShare)} of the rice is on the plate. Tilt further (past 60°, Shift+→ is fast) and hold the tilt until the pan is empty.` };
  }
  if (r.pileHeightM > PLATING_PILE_HIGH_M) {
    return { key: 'spread', text: `Spread it: the pile stands ${(r.pileHeightM * 100).toFixed(1)} cm high and ${(r.footprintDiameterM * 100).toFixed(0)} cm across. Move the pan across the plate (J/L) while you pour.` };
  }
  return { key: 'keep', text: `Well served: ${pct(r.servedShare)} on the plate, ${ml(r.counterM3)} lost. Keep it so.` };
}

/** The last try beside this one: "last try 40 % served, 120 mL lost → this try 62 %, 18 mL". */
export function comparePlating(last: PlatingReport, now: PlatingReport): string {
  const ml = (m3: number) => `${(m3 * 1e6).toFixed(0)} mL`;
  const served = Math.round(100 * now.servedShare) - Math.round(100 * last.servedShare);
  const lost = now.counterM3 - last.counterM3;
  return (
    `Last try: ${Math.round(100 * last.servedShare)} % served, ${ml(last.counterM3)} lost, pile ${(last.pileHeightM * 100).toFixed(1)} cm → ` +
    `this try: ${Math.round(100 * now.servedShare)} % served (${served >= 0 ? '+' : ''}${served} points), ${ml(now.counterM3)} lost (${Math.abs(lost) < 5e-7 ? 'same' : lost < 0 ? 'less' : 'more'}), pile ${(now.pileHeightM * 100).toFixed(1)} cm`
  );
}
