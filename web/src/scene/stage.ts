/**
 * The renderer, camera and room. The sim world (counter top at y = 0, pan at the origin) is the
 * group `simRoot`, placed in the room so that in VR ("local-floor": y = 0 is the real floor,
 * the user starts at the origin) the counter is at table height just in front of the user. The
 * desktop camera looks at the same place from where the user would stand.
 */
import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import type { Pose } from 'chahan';

export const COUNTER_HEIGHT = 0.9;
/** Sim world origin in the room, m: counter top at table height, 0.4 m in front of the user. */
export const SIM_ROOT_IN_ROOM: Pose = { p: [-0.05, COUNTER_HEIGHT, -0.42], q: [0, 0, 0, 1] };

export type Quality = 'high' | 'low';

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

    this.camera = new THREE.PerspectiveCamera(45, window.innerWidth / window.innerHeight, 0.02, 30);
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
    window.addEventListener('resize', () => this.resize());
  }

  resize(): void {
    if (this.renderer.xr.isPresenting) return; // the XR compositor owns the size then
    this.renderer.setSize(window.innerWidth, window.innerHeight);
    this.camera.aspect = window.innerWidth / window.innerHeight;
    this.camera.updateProjectionMatrix();
  }

  /** Renders one scene full-screen, or several side by side (thesis Figs 4.2/4.3 comparison). */
  render(scenes: THREE.Scene[]): void {
    const r = this.renderer;
    if (r.xr.isPresenting || scenes.length === 1) {
      r.setScissorTest(false);
      r.render(scenes[0]!, this.camera);
      return;
    }
    const size = r.getSize(new THREE.Vector2());
    const w = Math.floor(size.x / scenes.length);
    const aspect = this.camera.aspect;
    const fov = this.camera.fov;
    // A half-width view would cut off the pan and plate: widen the vertical field of view so
    // that most of the full view's horizontal extent stays visible.
    const tanHalf = Math.tan(THREE.MathUtils.degToRad(fov / 2)) * Math.min(1.6, aspect / (w / size.y));
    this.camera.fov = THREE.MathUtils.radToDeg(2 * Math.atan(tanHalf));
    this.camera.aspect = w / size.y;
    this.camera.updateProjectionMatrix();
    r.setScissorTest(true);
    scenes.forEach((s, i) => {
      r.setViewport(i * w, 0, w, size.y);
      r.setScissor(i * w, 0, w, size.y);
      r.render(s, this.camera);
    });
    r.setScissorTest(false);
    r.setViewport(0, 0, size.x, size.y);
    this.camera.fov = fov;
    this.camera.aspect = aspect;
    this.camera.updateProjectionMatrix();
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
