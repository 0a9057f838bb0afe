/**
 * The App's options, and how the page's URL sets them (?lattice=ring-21&model=lattice-only,
 * ?quality=low, ?level=N, ?substeps=N, ?budget=MS, ?cam=x,y,z, ?lesson=fried-rice, ?replay=NAME,
 * ?speed=N). A value out of range is clamped; one that names nothing is ignored.
 */
import { findModel } from 'chahan';
import { isSoftwareRenderer, QUALITY_LEVELS } from '../scene/quality';
import { rendererName, type Quality } from '../scene/stage';
import { LATTICE_PRESETS } from '../sim/presets';
import type { Settings } from '../ui/gui';

/** ?substeps is bounded: a large cap would let one slow frame simulate (and cost) too much. */
const MAX_URL_SUBSTEPS = 40;
/** ?budget, ms: at least, at most, and when it does not parse. */
const URL_BUDGET_MS = { min: 5, max: 1000, unparsed: 40 };
/** ?speed, steps a frame, at most. */
const MAX_URL_SPEED = 5000;

export interface AppOptions {
  quality: Quality;
  camera?: number[];
  /** Cap on simulation steps per rendered frame (default MAX_SUBSTEPS). */
  maxSubsteps?: number;
  /** Wall-clock budget for one frame's steps, ms (default STEP_BUDGET_MS). */
  stepBudgetMs?: number;
  /** Adaptive quality's first level (0 = best), and whether it stays there (?level=N pins). */
  qualityStart?: number;
  qualityPinned?: boolean;
  /** Initial settings from the URL (?lattice=ring-21&model=lattice-only&compare=1). */
  initial?: Partial<Settings>;
  /** ?lesson=fried-rice opens the fried-rice lesson; with ?replay=NAME it replays recordings/NAME.jsonl through it. */
  lesson?: string;
  replay?: string;
  /** ?speed=N: simulation steps per frame while a replay runs (0 or absent: real time). */
  replaySpeed?: number;
}


/** The options the page's URL asks for. */
export function appOptionsFromUrl(params: URLSearchParams): AppOptions {
  const camera = params.get('cam')?.split(',').map(Number);
  const substeps = Math.min(MAX_URL_SUBSTEPS, Math.max(1, Number(params.get('substeps')) || 0)) || undefined;
  const initial: Partial<Settings> = {};
  const lattice = params.get('lattice');
  if (lattice && LATTICE_PRESETS.some((p) => p.key === lattice)) initial.lattice = lattice;
  const model = params.get('model');
  const modelEntry = model ? findModel({ name: model, label: model }) : undefined;
  if (modelEntry) initial.model = modelEntry.label;
  if (params.get('compare') === '1') initial.compare = true;
  // No ?quality: a software rasteriser (no GPU) starts low (no MSAA, coarse grains, a low rung
  // of adaptive quality); anything else starts high and adapts from there.
  const q = params.get('quality');
  const software = q === null && isSoftwareRenderer(rendererName());
  const level = Number(params.get('level'));
  const pinned = params.has('level') && Number.isInteger(level) && level >= 0 && level < QUALITY_LEVELS.length;
  const b = URL_BUDGET_MS;
  return {
    quality: q === 'low' || software ? 'low' : 'high',
    qualityStart: pinned ? level : software ? 3 : undefined,
    qualityPinned: pinned,
    camera,
    maxSubsteps: params.has('substeps') ? substeps : undefined,
    stepBudgetMs: params.has('budget') ? Math.min(b.max, Math.max(b.min, Number(params.get('budget')) || b.unparsed)) : undefined,
    initial,
    lesson: params.get('lesson') ?? undefined,
    replay: params.get('replay') ?? undefined,
    replaySpeed: params.has('speed') ? Math.min(MAX_URL_SPEED, Math.max(0, Number(params.get('speed')) || 0)) : undefined,
  };
}
