/**
 * The "Enter VR" button and the immersive-vr session's start and end.
 *
 * Why not three's VRButton: it styles itself inline at the bottom centre of the page (outside
 * the HUD's button row), writes its own labels ("ENTER VR", "VR NOT SUPPORTED"), turns into a
 * link where the page is not HTTPS and is never `disabled`; the HUD needs a button in its row
 * that is disabled with a title saying why there is no VR (no headset, or WebXR needs HTTPS),
 * which e2e/03-xr, 12-xr-tool and 10-a11y check. The session handling VRButton would save is
 * the dozen lines of `toggle` below.
 */
import type * as THREE from 'three';
import type { PanControl } from '../input/pan-control';
import type { PanDriver } from '../input/pan-driver';
import type { ToolControl } from '../input/tool-control';
import type { XRInput } from '../input/xr';
import { toast } from '../ui/messages';

/** What a session hands over: the controllers' input, the pan's control and the tool's. */
export interface XrSessionHost {
  readonly xr: XRInput;
  readonly control: PanControl;
  readonly driver: PanDriver;
  readonly toolControl: ToolControl;
  /** The desktop view is back: restart the frame clock, fit the canvas. */
  backToDesktop(): void;
}

export class XrSession {
  constructor(
    private readonly renderer: THREE.WebGLRenderer,
    private readonly button: HTMLButtonElement,
    private readonly host: XrSessionHost,
  ) {
    button.disabled = true;
    button.title = 'Checking for a VR headset…';
    void this.check();
  }

  private async check(): Promise<void> {
    const xr = navigator.xr;
    let ok = false;
    try {
      ok = !!xr && (await xr.isSessionSupported('immersive-vr'));
    } catch {
      ok = false;
    }
    this.button.disabled = !ok;
    this.button.title = ok ? 'Hold a controller as the pan handle' : window.isSecureContext ? 'No VR headset found' : 'WebXR needs HTTPS (try npm run serve -- --lan)';
    if (!ok) this.button.textContent = 'VR not available';
  }

  /** Enters VR, or leaves the session in progress. */
  async toggle(): Promise<void> {
    const current = this.renderer.xr.getSession();
    if (current) {
      await current.end();
      return;
    }
    try {
      const session = await navigator.xr!.requestSession('immersive-vr', { optionalFeatures: ['local-floor', 'bounded-floor'] });
      session.addEventListener('end', () => {
        document.body.classList.remove('in-xr');
        this.button.textContent = 'Enter VR';
        this.ended();
      });
      await this.renderer.xr.setSession(session);
      this.host.xr.reset();
      this.host.driver.easeIn(1.5); // the pan eases into the hand from where it is
      this.button.textContent = 'Exit VR';
      document.body.classList.add('in-xr');
    } catch (e) {
      toast(`Could not enter VR: ${(e as Error).message}`);
    }
  }

  /** The session ended (user, headset removed, tracking or system loss): back to the desktop. */
  private ended(): void {
    const h = this.host;
    h.xr.reset();
    h.toolControl.absolute = null; // the tool goes back to the keys
    // Hand the pan back to the smoothed desktop control from where it is now (no jump).
    h.control.setAbsolute(null, 'none');
    h.driver.snapTo(h.driver.current());
    h.control.level();
    h.backToDesktop();
  }
}
