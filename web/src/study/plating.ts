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
