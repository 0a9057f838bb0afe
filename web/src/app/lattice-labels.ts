/**
 * What the page says of this machine's speed (issue 22, item 6), from the measured step cost:
 * the settings' lattice labels ("offline (slowed) · " before those it cannot step in real time,
 * and "real time here: up to …"), and the HUD's line while the simulation runs slower than real
 * time.
 */
import type GUI from 'lil-gui';
import { latticeLabel, type StepCost } from '../sim/realtime';
import { LATTICE_PRESETS } from '../sim/presets';
import { setLatticeLabels, type Settings } from '../ui/gui';

/** How often the labels are judged again, ms. */
const RELABEL_EVERY_MS = 1000;

export class LatticeLabels {
  private at = 0;
  private shown = '';

  constructor(private readonly stepCost: StepCost) {}

  /** Once a second: the settings' lattice labels for `worlds` side by side. */
  update(gui: GUI | null, settings: Settings, worlds: number, time: number): void {
    if (time - this.at <= RELABEL_EVERY_MS) return;
    this.at = time;
    if (!gui || !this.stepCost.measured) return;
    const rt = LATTICE_PRESETS.map((p) => this.stepCost.realTime(p.points * worlds));
    const labels = LATTICE_PRESETS.map((p, i) => latticeLabel(p.label, rt[i]!));
    const key = labels.join('|');
    if (key === this.shown) return;
    this.shown = key;
    setLatticeLabels(gui, labels);
    const last = rt.lastIndexOf(true);
    settings.realTimeUpTo = last < 0 ? 'none: every lattice slowed' : last === rt.length - 1 ? 'every lattice' : `up to ${LATTICE_PRESETS[last]!.label.replace(/ \(.*$/, '')}`;
  }

  /** The HUD's line while `points` run slower than real time ('' when they keep up); `simPerReal` is the measured pace. */
  slowedLine(points: number, worlds: number, simPerReal: number): string {
    if (!this.stepCost.measured || this.stepCost.realTime(points)) return '';
    const pct = Math.round(Math.min(1, simPerReal) * 100);
    const smaller = this.stepCost.realTime(LATTICE_PRESETS[0]!.points * worlds) ? ' (a smaller lattice runs in real time)' : '';
    return `offline lattice: slowed to ${pct} % of real time${smaller}`;
  }
}
