/**
 * chahan: real-time fried rice in a frying pan (the Chahan granular model as WebAssembly).
 *
 *   import { Simulation } from 'chahan';
 *   const sim = await Simulation.create();
 *
 * `Simulation` is the checked, framework-free API; `ChahanModule` / `ChahanSim` are the
 * low-level bridge over the C ABI (crates/chahan-capi/include/chahan.h) it is built on, and
 * `chahan/three` draws a simulation with three.js.
 */
export * from './abi.js';
export * from './bridge.js';
export * from './recording.js';
export { Recorder } from './recorder.js';
export * from './simulation.js';
