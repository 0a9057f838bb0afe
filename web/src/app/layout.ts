/**
 * The pan and the plate clear of every panel (issue 22, item 1). A few times a second the frame
 * measures the visible panels and, for each view, where the food (the pan at rest with a margin
 * for its motion, and the plate) falls as the home camera sees it; scene/framing.ts turns that
 * into the view's fit, eased from frame to frame. screenBounds() is the test's side: where the
 * pan and the plate are drawn now, through the camera as it renders.
 */
import * as THREE from 'three';
import { PAN_REST_POSITION } from '../input/pan-control';
import { clearRect, FitEase, fitView, type Rect, type ViewFit } from '../scene/framing';
import type { Stage } from '../scene/stage';
import type { World } from './world';

/** The page's panels: whatever of these is visible, the food is framed clear of it. */
export const PANEL_SELECTOR = '#hud, #help, #buttons, .lil-gui.lil-root, #guide, #study, #toss-lesson, #fried-rice, #heat-legend, #labels .label';
/** How often the page and the food are measured, ms (the DOM is slow; a panel's change is eased anyway). */
const MEASURE_MS = 200;
/** Room around the pan at rest for its tilt and a toss, m. */
const PAN_MOTION_M = 0.03;

/** The visible panels' rectangles (CSS px). */
export function panelRects(selector = PANEL_SELECTOR): Rect[] {
  const out: Rect[] = [];
  for (const el of document.querySelectorAll<HTMLElement>(selector)) {
    const b = el.getBoundingClientRect();
    if (b.width > 0 && b.height > 0 && getComputedStyle(el).visibility !== 'hidden') out.push({ l: b.left, t: b.top, r: b.right, b: b.bottom });
  }
  return out;
}

/** `obj`'s bounding box in the frame of `frame` (its meshes' geometry boxes, exactly transformed). */
function boxIn(obj: THREE.Object3D, frame: THREE.Object3D): THREE.Box3 {
  obj.updateWorldMatrix(true, true);
  const inv = frame.matrixWorld.clone().invert();
  const box = new THREE.Box3();
  obj.traverse((o) => {
    const m = o as THREE.Mesh;
    if (!m.isMesh || !m.geometry) return;
    m.geometry.boundingBox ?? m.geometry.computeBoundingBox();
    box.union(m.geometry.boundingBox!.clone().applyMatrix4(inv.clone().multiply(m.matrixWorld)));
  });
  return box;
}

/** The screen rectangle (CSS px, relative to the view) of a world-space box through `cam`. */
export function project(box: THREE.Box3, cam: THREE.Camera, w: number, h: number): Rect {
  const r: Rect = { l: Infinity, t: Infinity, r: -Infinity, b: -Infinity };
  const v = new THREE.Vector3();
  for (let c = 0; c < 8; c++) {
    v.set(c & 1 ? box.max.x : box.min.x, c & 2 ? box.max.y : box.min.y, c & 4 ? box.max.z : box.min.z).project(cam);
    const x = ((v.x + 1) / 2) * w;
    const y = ((1 - v.y) / 2) * h;
    r.l = Math.min(r.l, x);
    r.r = Math.max(r.r, x);
    r.t = Math.min(r.t, y);
    r.b = Math.max(r.b, y);
  }
  return r;
}

/** The food of a world at rest, world space: the pan at its rest pose (with room to move) and the plate. */
function restFood(w: World): THREE.Box3[] {
  const rig = w.view.panRig;
  const pan = boxIn(w.view.panMesh, rig).expandByScalar(PAN_MOTION_M);
  w.simRoot.updateWorldMatrix(true, false);
  const rest = new THREE.Matrix4().makeTranslation(...PAN_REST_POSITION);
  pan.applyMatrix4(w.simRoot.matrixWorld.clone().multiply(rest));
  // setFromObject updates the object's own matrix, not its parents' (still unset in the first frame).
  w.view.plateMesh.updateWorldMatrix(true, true);
  return [pan, new THREE.Box3().setFromObject(w.view.plateMesh)];
}

const union = (rs: Rect[]): Rect => ({ l: Math.min(...rs.map((r) => r.l)), t: Math.min(...rs.map((r) => r.t)), r: Math.max(...rs.map((r) => r.r)), b: Math.max(...rs.map((r) => r.b)) });

export class Layout {
  private eases: FitEase[] = [];
  private foods = new WeakMap<World, THREE.Box3[]>();
  private measuredAt = -Infinity;
  private size = '';
  /** The last measurement of each view (the food's plain bounds, the clear rectangle, the fit): for the console. */
  last: { plain: Rect; target: Rect; fit: ViewFit }[] = [];

  /** Once a frame (desktop): re-measures every MEASURE_MS or on a resize, then eases each view's fit. */
  update(now: number, dt: number, worlds: readonly World[], stage: Stage): void {
    const n = worlds.length;
    if (this.eases.length !== n) this.eases = worlds.map(() => new FitEase());
    const size = `${window.innerWidth}x${window.innerHeight}x${n}`;
    if (now - this.measuredAt >= MEASURE_MS || size !== this.size) {
      this.measuredAt = now;
      this.size = size;
      const panels = panelRects();
      stage.viewports(n).forEach((vp, i) => {
        let food = this.foods.get(worlds[i]!);
        if (!food) this.foods.set(worlds[i]!, (food = restFood(worlds[i]!)));
        stage.setView(stage.home, i, n, null);
        stage.home.updateMatrixWorld();
        const plain = union(food.map((b) => project(b, stage.home, vp.w, vp.h)));
        // The view's own coordinates: the panels shifted by its left edge.
        const local = panels.map((p) => ({ l: p.l - vp.x, t: p.t, r: p.r - vp.x, b: p.b }));
        const target = clearRect({ l: 0, t: 0, r: vp.w, b: vp.h }, local, (plain.r - plain.l) / (plain.b - plain.t));
        const fit = fitView(plain, target);
        this.last[i] = { plain, target, fit };
        this.eases[i]!.aim(plain, fit);
      });
    }
    stage.fits = this.eases.map((e) => e.step(dt));
  }

  /** Every view's fit has arrived (tests wait for it after opening a panel). */
  get settled(): boolean {
    return this.eases.every((e) => e.settled);
  }

  /** Where the pan and the plate of each world are drawn now (CSS px, page coordinates). */
  screenBounds(worlds: readonly World[], stage: Stage): { label: string; view: Rect; pan: Rect; plate: Rect }[] {
    const n = worlds.length;
    const cam = stage.camera.clone();
    return stage.viewports(n).map((vp, i) => {
      stage.setView(cam, i, n, stage.fits[i] ?? null);
      const w = worlds[i]!;
      const at = (r: Rect): Rect => ({ l: r.l + vp.x, t: r.t, r: r.r + vp.x, b: r.b });
      const of = (o: THREE.Object3D) => (o.updateWorldMatrix(true, true), at(project(new THREE.Box3().setFromObject(o), cam, vp.w, vp.h)));
      return { label: w.label, view: { l: vp.x, t: 0, r: vp.x + vp.w, b: vp.h }, pan: of(w.view.panMesh), plate: of(w.view.plateMesh) };
    });
  }
}
