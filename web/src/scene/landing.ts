/**
 * Where a pour lands (issue 22, item 10), as drawn. The model lands the stream's whole
 * particles at the lattice point under each and its collapse flows them out over the next
 * steps: while a pour lands at a few points a second, those points stand as thin columns 15 to
 * 40 cm tall for about a second (the model's rice heights; nothing here changes them). Drawn
 * as they are they read as vertical streaks standing on the plate, above the pan's lip. Rice
 * poured onto a plate heaps at its angle of repose as it lands, so the drawn mesh of the plate
 * and the counter is the model's, relaxed: any edge steeper than the drawn slope passes rice
 * downhill (volume kept: the bodies' cells are of equal area) until none is, or for a bounded
 * number of passes. At rest the model's pile is under that slope and is drawn unchanged.
 */

/** The steepest drawn slope (tan 40°). */
export const DRAWN_SLOPE = Math.tan((40 * Math.PI) / 180);
const MAX_PASSES = 80;

export class LandingRelax {
  private edges = new Uint32Array(0);
  private lengths = new Float32Array(0);
  private triKey = -1;
  private out = new Float32Array(0);
  /** Passes the last relax took (0: nothing was steeper than the slope). */
  passes = 0;

  private build(tris: Uint32Array, xz: Float32Array): void {
    const seen = new Set<number>();
    const e: number[] = [];
    const n = xz.length / 2;
    for (let t = 0; t + 2 < tris.length; t += 3) {
      for (let k = 0; k < 3; k++) {
        const a = tris[t + k]!;
        const b = tris[t + ((k + 1) % 3)]!;
        const lo = Math.min(a, b);
        const hi = Math.max(a, b);
        const key = lo * n + hi;
        if (seen.has(key)) continue;
        seen.add(key);
        e.push(lo, hi);
      }
    }
    this.edges = Uint32Array.from(e);
    this.lengths = new Float32Array(e.length / 2);
    for (let k = 0; k < this.lengths.length; k++) {
      const a = this.edges[2 * k]!;
      const b = this.edges[2 * k + 1]!;
      this.lengths[k] = Math.hypot(xz[2 * a]! - xz[2 * b]!, xz[2 * a + 1]! - xz[2 * b + 1]!);
    }
    this.triKey = tris.length;
  }

  /** The drawn heights: `heights` (one per point) relaxed to DRAWN_SLOPE over the mesh's edges. */
  relax(heights: Float32Array, xz: Float32Array, tris: Uint32Array, slope = DRAWN_SLOPE): Float32Array {
    const n = heights.length;
    if (tris.length !== this.triKey) this.build(tris, xz);
    if (this.out.length !== n) this.out = new Float32Array(n);
    const h = this.out;
    h.set(heights);
    const e = this.edges;
    const len = this.lengths;
    this.passes = 0;
    for (let pass = 0; pass < MAX_PASSES; pass++) {
      let moved = false;
      for (let k = 0; k < len.length; k++) {
        const a = e[2 * k]!;
        const b = e[2 * k + 1]!;
        const ha = h[a]! > 0 ? h[a]! : 0;
        const hb = h[b]! > 0 ? h[b]! : 0;
        const over = Math.abs(ha - hb) - slope * len[k]!;
        if (over <= 1e-5) continue;
        // Half the excess moves downhill (the two then differ by exactly the slope).
        const d = 0.5 * over;
        if (ha > hb) {
          h[a] = ha - d;
          h[b] = hb + d;
        } else {
          h[a] = ha + d;
          h[b] = hb - d;
        }
        moved = true;
      }
      if (!moved) break;
      this.passes = pass + 1;
    }
    return h;
  }
}
