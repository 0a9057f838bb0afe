/**
 * The devices that move the pan and the tool. Event-driven ones (keys, pointer, phone) only set
 * state when their events arrive; `poll` reads the ones that must be polled once a frame
 * (held keys, gamepads, the XR controllers, the mouse tool's aim) into the same state.
 */
import type * as THREE from 'three';
import type { PanControl } from '../input/pan-control';
import { KeyboardInput } from '../input/keyboard';
import { PointerInput } from '../input/pointer';
import { GamepadInput } from '../input/gamepad';
import { PhoneInput } from '../input/phone';
import { XRInput } from '../input/xr';
import { ToolControl } from '../input/tool-control';
import { aimOnFloor, ToolPointer } from '../input/tool-pointer';
import { ToolGamepad } from '../input/tool-gamepad';
import { SIM_ROOT_IN_ROOM } from '../scene/stage';

export class Devices {
  readonly keyboard = new KeyboardInput();
  /** The second hand's tool (keys H, C/V, F/G, Z/X, B/N). */
  readonly toolControl = new ToolControl();
  /** Mouse tool mode (pointer over the rice moves the held tool) and the gamepad's tool buttons. */
  readonly toolPointer = new ToolPointer(this.toolControl);
  readonly toolGamepad = new ToolGamepad();
  readonly pointer: PointerInput;
  readonly gamepad = new GamepadInput();
  readonly phone: PhoneInput;
  readonly xr = new XRInput();
  /** The XR thumbstick's last nudge of the study's score (it must come back to centre). */
  private stickLatch = 0;

  constructor(
    private readonly control: PanControl,
    canvas: HTMLElement,
  ) {
    this.pointer = new PointerInput(control);
    this.toolPointer.attach(canvas); // before the pan's drag: it captures first
    this.pointer.attach(canvas);
    this.keyboard.attach(window);
    this.toolControl.attach(window);
    this.xr.onToolCycle = () => this.toolControl.cycle();
    this.phone = new PhoneInput(control, () => screen.orientation?.angle ?? 0);
  }

  /**
   * Reads the polled devices for a frame `dt` s long (capped by the caller). `xr` is the frame's
   * XR state while a session presents, `desktop` the camera and sim root the mouse aims through.
   */
  poll(dt: number, desktop: { camera: THREE.Camera; simRoot: THREE.Object3D } | null, xr: { frame: XRFrame; ref: XRReferenceSpace | null } | null): void {
    const tool = this.toolControl;
    this.keyboard.poll(this.control, performance.now());
    if (tool.kind !== 0 && desktop) {
      // Mouse tool mode: the pointer's ray onto the pan's floor plane is the tool's aim.
      const ndc = this.toolPointer.ndc;
      const aim = ndc ? aimOnFloor(ndc, desktop.camera, desktop.simRoot) : null;
      if (aim && this.toolPointer.takeMoved()) tool.aim = aim;
      tool.pressed = this.toolPointer.pressed;
    }
    const pads = typeof navigator.getGamepads === 'function' ? navigator.getGamepads() : [];
    const panPads = this.toolGamepad.poll(pads, tool, dt);
    tool.poll(dt);
    this.gamepad.poll(panPads, this.control, dt);
    if (xr) {
      if (xr.ref) this.xr.poll(xr.frame, xr.ref, SIM_ROOT_IN_ROOM, this.control);
      tool.absolute = this.xr.toolPose;
    }
  }

  /** One study score nudge per thumbstick deflection: -1, +1, or 0 for none this frame. */
  studyNudge(): number {
    const x = this.xr.stickX;
    if (Math.abs(x) > 0.6 && this.stickLatch === 0) {
      this.stickLatch = Math.sign(x);
      return this.stickLatch;
    }
    if (Math.abs(x) < 0.3) this.stickLatch = 0;
    return 0;
  }
}
