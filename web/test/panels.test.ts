/** Escape closes the panel opened last (src/ui/panels.ts). */
import { describe, expect, it } from 'vitest';
import { Panels } from '../src/ui/panels';

function target() {
  const listeners: ((e: Event) => void)[] = [];
  return {
    addEventListener: (_type: string, f: (e: Event) => void) => listeners.push(f),
    escape: () => {
      let prevented = false;
      const e = { key: 'Escape', code: 'Escape', preventDefault: () => (prevented = true) } as unknown as Event;
      for (const f of listeners) f(e);
      return prevented;
    },
  };
}

describe('Panels', () => {
  it('Escape closes the open panel opened last, one per press; nothing open: the key is left alone', () => {
    const t = target();
    const ps = new Panels(t as unknown as Window);
    const panel = () => ({ open: false, close() { this.open = false; } });
    const help = { ...panel(), open: true }; // open from the start, never "opened"
    const lesson = panel();
    const study = panel();
    ps.add(help);
    ps.add(lesson);
    ps.add(study);
    study.open = true;
    ps.opened(study);
    lesson.open = true;
    ps.opened(lesson);
    expect(t.escape()).toBe(true);
    expect([lesson.open, study.open, help.open]).toEqual([false, true, true]);
    expect(t.escape()).toBe(true);
    expect([study.open, help.open]).toEqual([false, true]);
    expect(t.escape()).toBe(true);
    expect(help.open).toBe(false);
    expect(t.escape()).toBe(false);
  });
});
