/**
 * Ingredients in the app (issue 18): the pour keys hand a pour to the frame (never pour from the
 * event), and grains are drawn as the kind the model says, in its colours.
 */
import * as THREE from 'three';
import { describe, expect, it } from 'vitest';
import { KeyboardInput, KEY_HELP, type PourName } from '../src/input/keyboard';
import { PanControl } from '../src/input/pan-control';
import { GrainInstances, kindStyles } from '../src/scene/grains';

const key = (code: string, repeat = false) => ({ code, shiftKey: false, target: null, preventDefault() {}, repeat, timeStamp: 0 });
const PRESETS = [
  { kind: 0, colour: 0xf4f0e6, shape: 'grain' },
  { kind: 1, colour: 0xf2c230, shape: 'bits' },
  { kind: 2, colour: 0x4f9a2a, shape: 'ring' },
  { kind: 3, colour: 0xd9828a, shape: 'cube' },
];

describe('pour keys', () => {
  it('Y / O / P ask for egg / scallion / ham once per press, handed over by poll()', () => {
    const k = new KeyboardInput(() => 0);
    const poured: PourName[] = [];
    k.onPour = (name) => poured.push(name);
    const c = new PanControl();
    k.onKeyDown(key('KeyY'));
    k.onKeyDown(key('KeyY', true)); // auto-repeat: not another pour
    k.onKeyDown(key('KeyO'));
    k.onKeyDown(key('KeyP'));
    expect(poured).toEqual([]); // the event only sets state
    k.poll(c, 16);
    expect(poured).toEqual(['egg', 'scallion', 'ham']);
    k.poll(c, 32);
    expect(poured.length).toBe(3);
    expect(c.lastDevice).toBe('keyboard');
    expect(KEY_HELP.some(([keys, what]) => keys.includes('Y / O / P') && /egg/.test(what))).toBe(true);
  });
});

describe('grains by kind', () => {
  for (const nominal of [0.012, 0.002]) {
    it(`draws each particle as its kind in the preset colour (${nominal > 0.004 ? 'clumps' : 'single grains'})`, () => {
      const parent = new THREE.Group();
      const g = new GrainInstances(parent, { nominalDiameter: nominal, orientation: 'rest', salt: 3, castShadow: false, lowPoly: true, kinds: kindStyles(PRESETS) });
      const n = 8;
      const data = new Float32Array(4 * n);
      for (let i = 0; i < n; i++) data.set([i * 0.02, 0.01, 0, nominal], 4 * i);
      const kinds = new Uint8Array([0, 1, 2, 3, 1, 1, 0, 9]); // 9: unknown, drawn as rice
      g.update(data, n, 'index', 0, null, kinds);
      expect(g.drawnByKind).toEqual([3, 3, 1, 1]);
      expect(g.count).toBe(n);
      const egg = new THREE.Color(0xf2c230);
      const c = new THREE.Color();
      const mesh = nominal > 0.004 ? g.meshes[1]! : g.meshes[0]!;
      const slot = nominal > 0.004 ? 0 : 1; // the egg variant's first instance, or particle 1
      mesh.getColorAt(slot, c);
      // The preset colour times a light shade (0.6 … 1).
      expect(c.r / egg.r).toBeGreaterThan(0.55);
      expect(Math.abs(c.r / egg.r - c.g / egg.g)).toBeLessThan(0.2);
      g.dispose();
    });
  }
});
