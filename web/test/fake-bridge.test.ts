/** Bridge mechanics against the TypeScript stand-in (no Rust needed): growth, errors, closure. */
import { describe, expect, it } from 'vitest';
import { createFakeAbi } from '../src/wasm/fake-abi';
import { Body, ChahanModule } from '../src/wasm/chahan';
import { quatAxisAngle } from '../src/math/pose';

describe('bridge over the stand-in ABI', () => {
  it('re-creates views when memory.buffer changes identity', () => {
    const abi = createFakeAbi();
    const mod = ChahanModule.fromExports(abi);
    const sim = mod.createSim({ latticeParam: 10 });
    const a = sim.body(Body.Pan).latticeXZ;
    expect(sim.body(Body.Pan).latticeXZ).toBe(a); // cached while nothing changed
    abi.__grow(4);
    expect(a.length).toBe(0);
    const b = sim.body(Body.Pan).latticeXZ;
    expect(b).not.toBe(a);
    expect(b.length).toBe(2 * 331);
  });
  it('rejects modules with a missing export or another ABI version', () => {
    const abi = createFakeAbi();
    expect(() => ChahanModule.fromExports({ ...abi, chahan_abi_version: () => 2 })).toThrow(/ABI version 2/);
    const partial = { ...abi } as Partial<typeof abi>;
    delete partial.chahan_sim_step;
    expect(() => ChahanModule.fromExports(partial as typeof abi)).toThrow(/chahan_sim_step/);
  });
  it('keeps closure while spilling', () => {
    const mod = ChahanModule.fromExports(createFakeAbi());
    const sim = mod.createSim({ latticeParam: 10 });
    for (let i = 0; i < 300; i++) sim.step(1 / 120, { p: [0.1, 0.15, 0], q: quatAxisAngle([0, 0, 1], -Math.min(1.5, i / 100)) });
    const v = sim.volumes();
    expect(Math.abs(v.pan + v.air + v.plate + v.counter - v.initial) / v.initial).toBeLessThan(1e-9);
    expect(v.pan).toBeLessThan(v.initial);
  });
});
