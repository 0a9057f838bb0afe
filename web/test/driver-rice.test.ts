/**
 * The pan driver's own motions against the real model (chahan.wasm): what the driver does by
 * itself — follow a key, level the pan, take over after a replay — must not throw the rice.
 * Issue 9's take-off lifts rice wherever the floor accelerates away from it faster than
 * gravity presses it down, so a velocity that jumps in one step (an unbounded acceleration)
 * tosses the serving although nobody tossed.
 */
import { readFileSync } from 'node:fs';
import { beforeAll, describe, expect, it } from 'vitest';
import type { ChahanModule, ChahanSim } from 'chahan';
import { quatAngle, tiltOf } from '../src/math/pose';
import { PanControl } from '../src/input/pan-control';
import { PanDriver } from '../src/input/pan-driver';
import { loadChahan } from './wasm-module';

const H = 1 / 120;
/** The app's serving, 0.8 L: it fits the pan at 60°, so nothing should leave it below that. */
const SERVING_M3 = 0.0008;

let mod: ChahanModule;
beforeAll(async () => {
  mod = await loadChahan();
});

/** Steps `sim` for `seconds` with the driver's poses; returns the most rice in the air at once. */
function run(sim: ChahanSim, driver: PanDriver, control: PanControl, seconds: number): number {
  let air = 0;
  for (let k = 0; k < Math.round(seconds / H); k++) {
    sim.step(H, driver.update(control, H));
    air = Math.max(air, sim.volumes().air);
  }
  return air;
}

describe('the driver does not throw the rice', () => {
  it('tilting to 30° and levelling again keeps every grain on the floor', () => {
    const sim = mod.createSim({ volumeM3: SERVING_M3 });
    try {
      const driver = new PanDriver();
      const control = new PanControl();
      control.setTilt(0, -Math.PI / 6, 'keyboard');
      expect(run(sim, driver, control, 5)).toBe(0);
      expect(tiltOf(driver.current().q).tiltZ).toBeCloseTo(-Math.PI / 6, 6); // it did tilt
      control.level();
      // With a rate limit alone (the velocity jumping to 2.5 rad/s and back) 386 mL took off.
      expect(run(sim, driver, control, 2)).toBe(0);
      expect(quatAngle(driver.current().q, [0, 0, 0, 1])).toBeLessThan(1e-6); // and is level
      expect(sim.volumes().pan).toBeCloseTo(SERVING_M3, 12);
    } finally {
      sim.free();
    }
  });

  it('a replay that ends leaves the rice where the recording left it: the pan holds its last pose', () => {
    // As the app replays (App.simStep / stopReplay): poses from the file, then the driver.
    const text = readFileSync(new URL('../../recordings/tilt-to-spill.jsonl', import.meta.url), 'utf8');
    const player = mod.openRecording(text);
    const sim = mod.createSim({ volumeM3: SERVING_M3 });
    try {
      const driver = new PanDriver();
      const control = new PanControl();
      for (let k = 1; k <= player.stepCount(1 / H); k++) {
        const pose = player.poseAt(k * H);
        driver.snapTo(pose);
        sim.step(H, pose);
      }
      const atEnd = sim.volumes();
      expect(atEnd.air).toBe(0);
      driver.snapTo(driver.current());
      driver.holdHere(control);
      // Handing over to level targets instead threw the whole serving up (0.8 L in the air).
      expect(run(sim, driver, control, 1.5)).toBe(0);
      expect(sim.volumes().pan).toBeCloseTo(atEnd.pan, 12);
    } finally {
      sim.free();
      player.free();
    }
  });
});
