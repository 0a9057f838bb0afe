import { describe, expect, it } from 'vitest';
import { readFileSync } from 'node:fs';
import { resolve } from 'node:path';
import { CHEF, compareTossTries, LESSON_TOSSES, TOSS_START_FRACTION, TossLesson, airTop, tossAdvice } from '../src/study/toss-lesson';
import { PanControl } from '../src/input/pan-control';
import { PanDriver } from '../src/input/pan-driver';
import { loadChahan } from './wasm-module';

const vol = (air: number, counter = 0) => ({ initial: 1, pan: 1 - air - counter, air, plate: 0, counter });

describe('toss lesson advice (issue item 8)', () => {
  const chef = { tosses: 10, ...CHEF };
  it('says the one thing furthest from the chef, lost rice first, and keep when all are near', () => {
    expect(tossAdvice({ ...chef, fractionLost: 0.05, frequencyHz: 1 }).key).toBe('less-lost');
    const slow = tossAdvice({ ...chef, frequencyHz: 1.2 });
    expect(slow.key).toBe('faster');
    expect(slow.text).toContain('1.20 Hz');
    expect(tossAdvice({ ...chef, flightHeightM: 0.02 }).key).toBe('higher');
    expect(tossAdvice({ ...chef, flightHeightM: 0.3 }).key).toBe('lower');
    expect(tossAdvice({ ...chef, fractionTossed: 0.3 }).key).toBe('more-rice');
    expect(tossAdvice({ ...chef, fractionTossed: 0.95 }).key).toBe('keep'); // more than the chef is no fault
    expect(tossAdvice(chef).key).toBe('keep');
  });
  it('compares a try with the last: ✓ where it came closer to the chef', () => {
    const c = compareTossTries({ ...chef, frequencyHz: 1, fractionLost: 0.02 }, { ...chef, frequencyHz: 2, fractionLost: 0.03 });
    expect(c[0]).toEqual({ name: 'toss frequency', last: '1.00 Hz', now: '2.00 Hz', better: true });
    expect(c[3]!.better).toBe(false);
  });
});

describe('toss lesson', () => {
  it('counts ten tosses and reports frequency, fraction, height and loss', () => {
    const l = new TossLesson();
    // 10 tosses at 2 Hz: 40 % in the air for 0.2 s, 5 cm high, 1 % lost each.
    let lost = 0;
    for (let k = 0; k < 1200 && !l.done; k++) {
      const t = k / 120;
      const phase = t % 0.5;
      const flying = phase < 0.2;
      if (phase > 0.19 && phase < 0.2 + 1 / 240) lost += 0.01;
      l.feed(t, vol(flying ? 0.4 : 0, lost), flying ? 0.05 : null);
    }
    expect(l.tosses.length).toBe(LESSON_TOSSES);
    const s = l.summary();
    expect(s.frequencyHz).toBeCloseTo(2, 1);
    expect(s.fractionTossed).toBeCloseTo(0.4, 6);
    expect(s.flightHeightM).toBeCloseTo(0.05, 6);
    expect(s.fractionLost).toBeGreaterThan(0.05);
    const csv = l.toCSV();
    expect(csv.split('\r\n').filter(Boolean).length).toBe(1 + LESSON_TOSSES + 2);
    expect(csv).toContain('chef');
  });
  it('a small wobble of airborne rice is not a toss', () => {
    const l = new TossLesson();
    for (let k = 0; k < 240; k++) l.feed(k / 120, vol(0.01), 0.001);
    expect(l.tosses.length).toBe(0);
  });
  it('airTop is the highest grain above the floor', () => {
    expect(airTop(new Float32Array([0, 0.3, 0, 0.01, 0, 0.4, 0, 0.01]), 2, 0.15)).toBeCloseTo(0.25, 6);
    expect(airTop(new Float32Array(0), 0, 0.15)).toBeNull();
  });
});

describe('toss lesson on the real model', () => {
  it('one T press (one chef toss) counts as one toss', async () => {
    const mod = await loadChahan();
    const sim = mod.createSim({});
    const control = new PanControl();
    const driver = new PanDriver();
    const lesson = new TossLesson();
    const dt = 1 / 120;
    sim.step(dt, driver.update(control, dt));
    control.requestToss('keyboard');
    let maxAir = 0;
    for (let k = 0; k < 240; k++) {
      const pose = driver.update(control, dt);
      sim.step(dt, pose);
      const v = sim.volumes();
      maxAir = Math.max(maxAir, v.air / v.initial);
      const air = sim.airborne();
      lesson.feed(sim.time(), v, airTop(air.data, air.count, pose.p[1]));
    }
    sim.free();
    expect(maxAir).toBeGreaterThan(TOSS_START_FRACTION);
    expect(lesson.tosses.length).toBe(1);
  });
});

describe("the chef's figures", () => {
  it('are what the lesson measures on the shipped chef-toss recording', async () => {
    const mod = await loadChahan();
    const rec = mod.parseRecording(readFileSync(resolve(__dirname, '../../recordings/chef-toss.jsonl'), 'utf8'));
    const sim = mod.createSim({ latticeParam: 10 });
    const lesson = new TossLesson();
    for (const s of rec.samples.slice(1)) {
      sim.step(1 / 120, { p: s.p, q: s.q });
      const air = sim.airborne();
      lesson.feed(sim.time(), sim.volumes(), airTop(air.data, air.count, s.p[1]));
    }
    sim.free();
    const m = lesson.summary();
    expect(m.tosses).toBe(6);
    expect(Math.abs(m.frequencyHz / CHEF.frequencyHz - 1)).toBeLessThan(0.05);
    expect(Math.abs(m.fractionTossed / CHEF.fractionTossed - 1)).toBeLessThan(0.1);
    expect(Math.abs(m.flightHeightM / CHEF.flightHeightM - 1)).toBeLessThan(0.1);
    expect(m.fractionLost).toBeLessThan(0.005);
  });
});
