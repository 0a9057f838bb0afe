/**
 * The renderer, camera and room. The sim world (counter top at y = 0, pan at the origin) is the
 * group `simRoot`, placed in the room so that in VR ("local-floor": y = 0 is the real floor,
 * the user starts at the origin) the counter is at table height just in front of the user. The
 * desktop camera looks at the same place from where the user would stand.
 */
import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import type { Pose } from 'chahan';
import { NO_FIT, type ViewFit } from './framing';

export const COUNTER_HEIGHT = 0.9;
/** Sim world origin in the room, m: counter top at table height, 0.4 m in front of the user. */
export const SIM_ROOT_IN_ROOM: Pose = { p: [-0.05, COUNTER_HEIGHT, -0.42], q: [0, 0, 0, 1] };

export type Quality = 'high' | 'low';

/** The desktop camera's vertical field of view, degrees. */
export const CAMERA_FOV = 45;

export interface StageOptions {
  quality: Quality;
  canvasParent: HTMLElement;
  /** Camera position and target in the sim frame (x, y, z, tx, ty, tz), e.g. from ?cam=. */
  camera?: number[];
}

export class Stage {
  readonly renderer: THREE.WebGLRenderer;
  readonly camera: THREE.PerspectiveCamera;
  readonly controls: OrbitControls;
  readonly shadowMapSize: number;
  /** Where the camera starts (its pose never changes): the layout frames the food from here. */
  readonly home: THREE.PerspectiveCamera;
  /** Each view's fit (app/layout.ts: the food clear of the panels); absent: the plain view. */
  fits: ViewFit[] = [];

  constructor(readonly opts: StageOptions) {
    const low = opts.quality === 'low';
    this.renderer = new THREE.WebGLRenderer({ antialias: !low, powerPreference: 'high-performance', preserveDrawingBuffer: false });
    // The pixel ratio is adaptive quality's (App.applyQuality); low starts at half resolution.
    this.renderer.setPixelRatio(low ? 0.5 : Math.min(window.devicePixelRatio || 1, 2));
    this.renderer.setSize(window.innerWidth, window.innerHeight);
    this.renderer.outputColorSpace = THREE.SRGBColorSpace;
    this.renderer.toneMapping = THREE.ACESFilmicToneMapping;
    this.renderer.toneMappingExposure = 0.9;
    this.renderer.shadowMap.enabled = true;
    // three r187 removed PCFSoftShadowMap: PCFShadowMap is now the soft (Vogel-disk) filter,
    // its softness set per light by shadow.radius.
    this.renderer.shadowMap.type = THREE.PCFShadowMap;
    this.renderer.xr.enabled = true;
    this.renderer.xr.setReferenceSpaceType('local-floor');
    this.shadowMapSize = low ? 512 : 2048;
    const canvas = this.renderer.domElement;
    canvas.style.touchAction = 'none'; // pointer drags tilt the pan; the page must not scroll
    canvas.setAttribute('data-testid', 'canvas');
    opts.canvasParent.appendChild(canvas);

    this.camera = new THREE.PerspectiveCamera(CAMERA_FOV, window.innerWidth / window.innerHeight, 0.02, 30);
    const [rx, ry, rz] = SIM_ROOT_IN_ROOM.p;
    // The user's side: in front of the counter, looking down into the pan and over to the plate.
    this.camera.position.set(rx + 0.1, ry + 0.6, rz + 0.74);
    this.controls = new OrbitControls(this.camera, canvas);
    this.controls.target.set(rx + 0.13, ry + 0.08, rz);
    const c = opts.camera;
    if (c && c.length === 6 && c.every(Number.isFinite)) {
      this.camera.position.set(rx + c[0]!, ry + c[1]!, rz + c[2]!);
      this.controls.target.set(rx + c[3]!, ry + c[4]!, rz + c[5]!);
    }
    // Left button/one finger tilt the pan (PointerInput); the camera uses the others.
    this.controls.mouseButtons = { LEFT: null, MIDDLE: THREE.MOUSE.DOLLY, RIGHT: THREE.MOUSE.ROTATE };
    this.controls.touches = { ONE: null, TWO: THREE.TOUCH.DOLLY_ROTATE };
    this.controls.enableDamping = true;
    this.controls.minDistance = 0.25;
    this.controls.maxDistance = 2.5;
    this.controls.maxPolarAngle = Math.PI * 0.49;
    this.controls.update();
    this.home = this.camera.clone();
    window.addEventListener('resize', () => this.resize());
  }

  resize(): void {
    if (this.renderer.xr.isPresenting) return; // the XR compositor owns the size then
    this.renderer.setSize(window.innerWidth, window.innerHeight);
    this.camera.aspect = window.innerWidth / window.innerHeight;
    this.camera.updateProjectionMatrix();
  }

  /** The views' rectangles (CSS px) for `n` scenes side by side. */
  viewports(n: number): { x: number; w: number; h: number }[] {
    const size = this.renderer.getSize(new THREE.Vector2());
    const w = n > 1 ? Math.floor(size.x / n) : size.x;
    return Array.from({ length: n }, (_, i) => ({ x: i * w, w, h: size.y }));
  }

  /**
   * Sets `cam` (the camera or the home camera) up for view `i` of `n` with fit `fit`: a half
   * view's field of view widened (a half-width view would cut off the pan and plate: most of the
   * full view's horizontal extent stays visible), then the fit's view offset.
   */
  setView(cam: THREE.PerspectiveCamera, i: number, n: number, fit: ViewFit | null): void {
    const vp = this.viewports(n)[i]!;
    const full = window.innerWidth / window.innerHeight;
    cam.aspect = vp.w / vp.h;
    cam.fov = CAMERA_FOV;
    if (n > 1) cam.fov = THREE.MathUtils.radToDeg(2 * Math.atan(Math.tan(THREE.MathUtils.degToRad(CAMERA_FOV / 2)) * Math.min(1.6, full / cam.aspect)));
    if (fit && fit !== NO_FIT) cam.setViewOffset(vp.w, vp.h, fit.x, fit.y, vp.w / fit.k, vp.h / fit.k);
    else cam.clearViewOffset();
    cam.updateProjectionMatrix();
  }

  /** Renders one scene full-screen, or several side by side (thesis Figs 4.2/4.3 comparison). */
  render(scenes: THREE.Scene[]): void {
    const r = this.renderer;
    if (r.xr.isPresenting) {
      r.setScissorTest(false);
      r.render(scenes[0]!, this.camera);
      return;
    }
    if (scenes.length === 1) {
      // The fit stays on the camera: the mouse tool's aim casts its ray through the same projection.
      this.setView(this.camera, 0, 1, this.fits[0] ?? null);
      r.setScissorTest(false);
      r.render(scenes[0]!, this.camera);
      return;
    }
    const size = r.getSize(new THREE.Vector2());
    r.setScissorTest(true);
    this.viewports(scenes.length).forEach((vp, i) => {
      this.setView(this.camera, i, scenes.length, this.fits[i] ?? null);
      r.setViewport(vp.x, 0, vp.w, vp.h);
      r.setScissor(vp.x, 0, vp.w, vp.h);
      r.render(scenes[i]!, this.camera);
    });
    r.setScissorTest(false);
    r.setViewport(0, 0, size.x, size.y);
    this.setView(this.camera, 0, 1, null);
  }
}

/** Why the page cannot run here, or null when WebGL2 is available. */
/** WebGL's name for the renderer (unmasked where the browser allows), '' when unknown. */
export function rendererName(): string {
  try {
    const gl = document.createElement('canvas').getContext('webgl2');
    if (!gl) return '';
    const ext = gl.getExtension('WEBGL_debug_renderer_info');
    const name = String(gl.getParameter(ext ? ext.UNMASKED_RENDERER_WEBGL : gl.RENDERER) ?? '');
    gl.getExtension('WEBGL_lose_context')?.loseContext();
    return name;
  } catch {
    return '';
  }
}

export function webgl2Problem(): string | null {
  try {
    const c = document.createElement('canvas');
    const gl = c.getContext('webgl2');
    if (!gl) return 'This browser or device does not support WebGL2, which Chahan needs to draw the pan.';
    return null;
  } catch (e) {
    return `WebGL2 could not be initialised: ${(e as Error).message}`;
  }
}
