/**
 * Boot: check the browser can run Chahan at all, optionally install the WebXR emulator, load the
 * model, start the app. Every failure ends in a readable message on the page, never a blank one.
 *
 * Query flags: ?quality=low (small shadow maps, pixel ratio 1: tests and weak GPUs),
 * ?iwer=1 (emulate a Meta Quest 3 with iwer, for development and tests),
 * ?lattice=ring-10|ring-16|ring-21|ring-26|square-5k|…|square-100k, ?model=thesis|thesis-strict|
 * lattice-only, ?compare=1 (side by side: thesis | lattice-only), ?cam=x,y,z,tx,ty,tz (camera position and target in the sim frame, m), ?substeps=N (more
 * simulation steps per frame, 1..40: software-rendered tests draw few frames per second),
 * ?budget=ms (wall-clock budget for one frame's steps, default 40), ?level=0..4 (pin a rung of
 * adaptive quality: 0 high … 4 lowest; without it the drawing adapts to the frame rate),
 * ?lesson=fried-rice (open the fried-rice lesson), &replay=fried-rice (replay
 * recordings/fried-rice.jsonl through it), ?speed=N (a replay runs N simulation steps a frame).
 */
import './style.css';
import { ChahanModule } from 'chahan';
import { showFatal } from './ui/messages';
import { webgl2Problem } from './scene/stage';
import { appOptionsFromUrl } from './app/options';
import { loadCjkFont } from './ui/fonts';

declare global {
  interface Window {
    __chahan?: unknown;
    __chahanXR?: unknown;
  }
}

async function boot(): Promise<void> {
  const params = new URLSearchParams(location.search);
  if (typeof WebAssembly !== 'object' || typeof WebAssembly.instantiate !== 'function') {
    showFatal('WebAssembly is not available', 'Chahan’s granular model runs as WebAssembly, which this browser does not support or has disabled. Please use a current Chrome, Edge, Firefox or Safari.');
    return;
  }
  const glProblem = webgl2Problem();
  if (glProblem) {
    showFatal('WebGL2 is not available', `${glProblem} Please use a current browser with hardware acceleration enabled.`);
    return;
  }
  if (params.get('iwer') === '1') {
    // Installed before the app asks navigator.xr anything. forceInstall: Chromium ships its own
    // navigator.xr, which would otherwise win.
    const { XRDevice, metaQuest3 } = await import('iwer');
    const device = new XRDevice(metaQuest3);
    device.installRuntime({ forceInstall: true });
    window.__chahanXR = device;
  }
  const loading = document.getElementById('loading');
  let module: ChahanModule;
  try {
    module = await ChahanModule.load(new URL('chahan.wasm', document.baseURI));
  } catch (e) {
    loading?.remove();
    showFatal('The rice model could not be loaded', `${(e as Error).message}. If you are running from source, build it first with “npm run build:wasm” (needs the Rust wasm32 target).`, [
      { label: 'Retry', run: () => location.reload() },
    ]);
    return;
  }
  // The Japanese subset is small and local (precached): waited for, briefly, so that the first
  // Japanese line and the VR panel's canvas draw with it rather than in boxes.
  await Promise.race([loadCjkFont(), new Promise((r) => setTimeout(r, 1500))]);
  const { App } = await import('./app');
  const app = new App(module, appOptionsFromUrl(params), document.getElementById('app')!);
  window.__chahan = app;
  loading?.remove();
  document.body.dataset.ready = '1';
}

/**
 * Offline and installable: the service worker (public/sw.js) caches the app, the model and the
 * shipped recordings once loaded. Built app only: the dev server's modules change on every edit.
 */
function registerServiceWorker(): void {
  if (!import.meta.env.PROD || !('serviceWorker' in navigator) || !window.isSecureContext) return;
  navigator.serviceWorker.register(new URL('sw.js', document.baseURI), { scope: './' }).catch((e: unknown) => {
    console.warn(`Offline use is not available: ${(e as Error).message}`);
  });
}
registerServiceWorker();

boot().catch((e: unknown) => {
  console.error(e);
  document.getElementById('loading')?.remove();
  showFatal('Chahan failed to start', e instanceof Error ? e.message : String(e), [{ label: 'Reload', run: () => location.reload() }]);
});
