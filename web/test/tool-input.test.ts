import { describe, expect, it } from 'vitest';
import * as THREE from 'three';
import { START_GAP_M, TOOL_MOUSE, ToolControl } from '../src/input/tool-control';
import { toolBlocked, toolPoints } from '../src/input/tool-bounds';
import { ToolGamepad } from '../src/input/tool-gamepad';
import { aimOnFloor } from '../src/input/tool-pointer';
import { PAN_REST_POSITION } from '../src/input/pan-control';

const pad = (axes: number[], pressed: number[]) => ({
  connected: true,
  mapping: 'standard' as GamepadMappingType,
  axes,
  buttons: Array.from({ length: 17 }, (_, i) => ({ pressed: pressed.includes(i), touched: false, value: pressed.includes(i) ? 1 : 0 })),
});

describe('mouse tool mode', () => {
  it('the ray through the view centre of a camera straight above the pan hits the floor under it', () => {
    const cam = new THREE.PerspectiveCamera(45, 1, 0.01, 10);
    const root = new THREE.Group();
    root.position.set(1, 0.9, -0.5); // the sim frame somewhere in the room
    cam.position.set(1 + PAN_REST_POSITION[0] + 0.05, 0.9 + 1, -0.5 + PAN_REST_POSITION[2] - 0.02);
    cam.up.set(0, 0, -1); // looking straight down: any up but +y
    cam.lookAt(cam.position.x, 0, cam.position.z);
    cam.updateMatrixWorld(true);
    const aim = aimOnFloor([0, 0], cam, root)!;
    expect(aim[0]).toBeCloseTo(0.05, 9);
    expect(aim[1]).toBeCloseTo(-0.02, 9);
    cam.lookAt(cam.position.x, 5, cam.position.z); // looking up: no floor
    cam.updateMatrixWorld(true);
    expect(aimOnFloor([0, 0], cam, root)).toBeNull();
  });

  it('the tool follows the aim at bounded speed, dips while pressed and lifts on release', () => {
    const t = new ToolControl();
    t.cycle(); // spatula
    const [x0, y0] = t.offset;
    t.aim = [0.2, 0];
    t.pressed = true;
    t.poll(0.1);
    const moved = Math.hypot(t.offset[0] - x0, t.offset[2]);
    expect(moved).toBeCloseTo(TOOL_MOUSE.move * 0.1, 9); // no jump to the pointer
    expect(t.offset[1]).toBeCloseTo(y0 - TOOL_MOUSE.dip * 0.1, 9);
    for (let i = 0; i < 40; i++) t.poll(0.1);
    expect(t.offset[0]).toBeCloseTo(0.2, 9);
    expect(t.offset[1]).toBeCloseTo(TOOL_MOUSE.dipY, 9);
    t.pressed = false;
    for (let i = 0; i < 40; i++) t.poll(0.1);
    expect(t.offset[1]).toBeCloseTo(TOOL_MOUSE.hoverY, 9);
  });

  it('X lifts the tool while the button is still down', () => {
    const t = new ToolControl();
    t.cycle();
    t.aim = [0, 0];
    t.pressed = true;
    for (let i = 0; i < 40; i++) t.poll(0.1);
    t.onKey({ code: 'KeyX', repeat: false, target: null }, true);
    for (let i = 0; i < 40; i++) t.poll(0.1);
    expect(t.offset[1]).toBeCloseTo(TOOL_MOUSE.hoverY, 9);
  });
});

describe('gamepad tool', () => {
  it('X cycles the tool once per press; with LT held the sticks move the tool and not the pan', () => {
    const t = new ToolControl();
    const g = new ToolGamepad();
    g.poll([pad([0, 0, 0, 0], [2])], t, 0.1);
    g.poll([pad([0, 0, 0, 0], [2])], t, 0.1);
    expect(t.kind).toBe(1);
    const x0 = t.offset[0];
    const out = g.poll([pad([1, 0, 0, 0], [6])], t, 0.1);
    expect(t.offset[0]).toBeGreaterThan(x0);
    expect(out[0]!.axes.every((a) => a === 0)).toBe(true);
    const free = g.poll([pad([1, 0, 0, 0], [])], t, 0.1);
    expect(free[0]!.axes[0]).toBe(1); // without LT the stick is the pan's again
  });
});

describe('tool bounds (issue 22, item 7)', () => {
  // A pan of inner radius 0.16 m and 5 cm walls at the rest position, a plate 0.3 m to +x.
  const world = {
    pan: { pose: { p: [0, 0.15, 0] as [number, number, number], q: [0, 0, 0, 1] as [number, number, number, number] }, radiusM: 0.16, wallM: 0.05 },
    plate: { pose: { p: [0.33, 0.01, 0] as [number, number, number], q: [0, 0, 0, 1] as [number, number, number, number] }, radiusM: 0.13, wallM: 0.02 },
  };

  it('a tool held low and pushed towards the plate stops inside the pan’s wall; lifted over the rim it passes, and never sinks into the plate', () => {
    const t = new ToolControl();
    t.cycle(); // spatula, upright
    t.world = world;
    t.offset = [0, 0.05, 0];
    t.onKey({ code: 'KeyV', repeat: false, target: null }, true);
    for (let i = 0; i < 60; i++) t.poll(0.05);
    t.onKey({ code: 'KeyV', repeat: false, target: null }, false);
    for (const p of toolPoints(1, t.pose())) {
      const r = Math.hypot(p[0], p[2]);
      if (p[1] < 0.15 + 0.05) expect(r).toBeLessThan(0.16);
    }
    expect(toolBlocked(1, t.pose(), world)).toBeNull();
    // Lift above the rim, then over to the plate and down: it stops above the plate's rim.
    t.onKey({ code: 'KeyX', repeat: false, target: null }, true);
    for (let i = 0; i < 30; i++) t.poll(0.05);
    t.onKey({ code: 'KeyX', repeat: false, target: null }, false);
    t.onKey({ code: 'KeyV', repeat: false, target: null }, true);
    for (let i = 0; i < 60; i++) t.poll(0.05);
    t.onKey({ code: 'KeyV', repeat: false, target: null }, false);
    expect(t.offset[0]).toBeGreaterThan(0.25);
    t.onKey({ code: 'KeyZ', repeat: false, target: null }, true);
    for (let i = 0; i < 80; i++) t.poll(0.05);
    expect(toolBlocked(1, t.pose(), world)).toBeNull();
    expect(Math.min(...toolPoints(1, t.pose()).map((p) => p[1]))).toBeGreaterThan(0.01 + 0.02);
  });

  it('a spatula pushed against the wall and laid flat (B) gives way inwards: the tilt is never refused', () => {
    const t = new ToolControl();
    t.cycle(); // spatula, upright
    t.world = world;
    t.offset = [0, 0.02, 0];
    t.onKey({ code: 'KeyV', repeat: false, target: null }, true);
    for (let i = 0; i < 60; i++) t.poll(0.05);
    t.onKey({ code: 'KeyV', repeat: false, target: null }, false);
    const pushedX = t.offset[0];
    t.onKey({ code: 'KeyB', repeat: false, target: null }, true);
    for (let i = 0; i < 40; i++) t.poll(0.05);
    t.onKey({ code: 'KeyB', repeat: false, target: null }, false);
    expect(t.tilt).toBeLessThanOrEqual(0.05);
    expect(toolBlocked(1, t.pose(), world)).toBeNull();
    expect(t.offset[0]).toBeLessThan(pushedX); // moved in from the wall, not through it
  });

  it('a tool taken up starts just above the rice surface the app reports', () => {
    const t = new ToolControl();
    t.surfaceAt = () => 0.03;
    t.cycle(); // spatula: its tip 4.5 cm below its origin
    expect(t.offset[1]).toBeCloseTo(0.03 + START_GAP_M + 0.045, 9);
    t.cycle(); // ladle: its bowl's bottom at its origin
    expect(t.offset[1]).toBeCloseTo(0.03 + START_GAP_M, 9);
  });
});
