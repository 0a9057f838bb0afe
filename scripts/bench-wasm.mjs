#!/usr/bin/env node
// The `chahan bench` workload in WebAssembly, through the C ABI of
// crates/chahan-capi/include/chahan.h: the built module
// target/wasm32-unknown-unknown/release-wasm/chahan.wasm (build it with
//   RUSTFLAGS="-C target-feature=+simd128" cargo build -p chahan-capi --target wasm32-unknown-unknown --profile release-wasm
// ) replays recordings/tilt-to-spill.jsonl at 120 Hz, seed 1, and times the same two windows
// as the native bench (crates/chahan/benches/common/workload.rs): `spill` (0.5 s from 0.25 s
// after the first step that leaves rice in the air) and `rest` (the last second). It also
// replays slide-wall-to-wall whole (Table 4.1) and searches the largest square lattice under
// 2 ms per step at 90 Hz. Runs in Node and, with --browser, in headless Chromium
// (/usr/bin/chromium driven by playwright-core from web/node_modules).
//
//   node scripts/bench-wasm.mjs [--json] [--quick] [--no-budget] [--browser]
//        [--wasm PATH] [--lattices ring:10,ring:16,square:0.0028802375077214637]
//        [--volume M3]
//
// `chahan bench` runs it with --json and the native run's exact lattices and serving, so
// the WebAssembly replay computes the same bits as the native one (its final volumes are
// compared). Timing: each window's steps are timed together (per-step times too where the
// clock allows: Chromium coarsens performance.now()).
import { readFileSync, existsSync } from 'node:fs';
import { createRequire } from 'node:module';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';

const root = join(dirname(fileURLToPath(import.meta.url)), '..');

function parseArgs(argv) {
  const o = { json: false, quick: false, budget: true, browser: false, wasm: null, lattices: null, volume: null };
  for (let i = 0; i < argv.length; i++) {
    const a = argv[i];
    const value = () => {
      const v = argv[++i];
      if (v === undefined) throw new Error(`${a} needs a value`);
      return v;
    };
    if (a === '--json') o.json = true;
    else if (a === '--quick') o.quick = true;
    else if (a === '--no-budget') o.budget = false;
    else if (a === '--browser') o.browser = true;
    else if (a === '--wasm') o.wasm = value();
    else if (a === '--lattices') o.lattices = value().split(',').filter(Boolean);
    else if (a === '--volume') o.volume = Number(value());
    else if (a === '--help') {
      console.log('node scripts/bench-wasm.mjs [--json] [--quick] [--no-budget] [--browser] [--wasm PATH] [--lattices L1,L2] [--volume M3]');
      process.exit(0);
    } else throw new Error(`unknown option ${a}`);
  }
  return o;
}

// The benchmark itself, self-contained so that it runs unchanged in Node and in a page
// (page.evaluate): it gets the module's bytes (base64) and the recordings' text.
async function benchCore(input) {
  const { wasmBase64, tiltText, slideText, opts } = input;
  const now = () => performance.now() * 1e-3; // s
  const bin = typeof Buffer !== 'undefined'
    ? Buffer.from(wasmBase64, 'base64')
    : Uint8Array.from(atob(wasmBase64), (c) => c.charCodeAt(0));
  const { instance } = await WebAssembly.instantiate(bin, {});
  const abi = instance.exports;

  // The model's own recording parser, Recording::pose_at and replay::step_count through
  // chahan.h (chahan_recording_*), so the bench feeds exactly the poses `chahan bench` does.
  const openRecording = (text) => {
    const bytes = new TextEncoder().encode(text);
    const ptr = abi.chahan_alloc(Math.max(bytes.length, 1));
    new Uint8Array(abi.memory.buffer, ptr, bytes.length).set(bytes);
    const rec = abi.chahan_recording_parse(ptr, bytes.length);
    abi.chahan_free(ptr, Math.max(bytes.length, 1));
    if (abi.chahan_recording_status(rec) !== 0) {
      const msg = new TextDecoder().decode(new Uint8Array(abi.memory.buffer, abi.chahan_recording_error(rec), abi.chahan_recording_error_len(rec)));
      throw new Error(`the model refused a bench recording: ${msg}`);
    }
    return rec;
  };
  const tilt = openRecording(tiltText);
  const slide = openRecording(slideText);
  const poseOut = (abi.chahan_alloc(7 * 8 + 8) + 7) & ~7; // 7 doubles, 8-aligned
  const poseAt = (rec, t) => {
    if (abi.chahan_recording_pose_at(rec, t, poseOut) !== 0) throw new Error(`pose_at(${t}) failed`);
    return Array.from(new Float64Array(abi.memory.buffer, poseOut, 7));
  };
  const stepCount = (rec, hz) => Number(abi.chahan_recording_step_count(rec, hz));

  // The round pan's floor area: a 64-gon whose inscribed circle has diameter 0.325 m.
  const panArea = (() => {
    const r = 0.325 / 2 / Math.cos(Math.PI / 64);
    let a2 = 0;
    for (let i = 0; i < 64; i++) {
      const t0 = (2 * Math.PI * (i + 0.5)) / 64, t1 = (2 * Math.PI * (i + 1.5)) / 64;
      a2 += r * Math.cos(t0) * r * Math.sin(t1) - r * Math.cos(t1) * r * Math.sin(t0);
    }
    return Math.abs(a2) * 0.5;
  })();
  const volume = opts.volume ?? panArea * 0.02;

  const parseLattice = (label) => {
    const [kind, v] = label.split(':');
    return kind === 'ring' ? [0, Number(v)] : [1, Number(v)];
  };
  const newSim = (label, vol) => {
    const [kind, param] = parseLattice(label);
    const sim = abi.chahan_sim_new(0, kind, param, 0, 1, vol);
    if (sim === 0) throw new Error(`chahan_sim_new(${label}) failed`);
    return sim;
  };
  const volumes = (sim) => Array.from(new Float64Array(abi.memory.buffer, abi.chahan_sim_volumes(sim), 5));

  // Windows::new / spilled_at of workload.rs.
  const windowsFor = (total, hz) => {
    const w = {
      firstSpill: null,
      spillStart: Math.trunc(12 * hz),
      spillLen: Math.round(0.5 * hz),
      restStart: Math.max(0, total - Math.round(1 * hz)),
      total,
    };
    w.spilledAt = (k) => {
      w.firstSpill = k;
      w.spillStart = Math.min(k + Math.round(0.25 * hz), Math.max(0, w.restStart - w.spillLen));
    };
    w.of = (k) => (k > w.spillStart && k <= w.spillStart + w.spillLen ? 'spill' : k > w.restStart ? 'rest' : null);
    return w;
  };

  // Replays tilt-to-spill on `label`, timing the windows' steps.
  const replayWindows = (label, hz) => {
    const sim = newSim(label, volume);
    const dt = 1 / hz;
    const total = stepCount(tilt, hz);
    const w = windowsFor(total, hz);
    // Each window is timed as one block (poses included: a few ns per step), since
    // browsers coarsen performance.now().
    const acc = { spill: 0, rest: 0 }, count = { spill: 0, rest: 0 }, began = {};
    const slowest = { spill: 0, rest: 0 }; // each step timed on its own too (issue 8)
    for (let k = 1; k <= total; k++) {
      const win = w.of(k); // the spill window is fixed once it begins (no detection past it)
      if (win && count[win] === 0 && began[win] === undefined) began[win] = now();
      const [px, py, pz, qx, qy, qz, qw] = poseAt(tilt, k * dt);
      const t0 = now();
      const rc = abi.chahan_sim_step(sim, dt, px, py, pz, qx, qy, qz, qw);
      const took = now() - t0;
      if (rc !== 0) throw new Error(`step ${k} failed (${rc})`);
      if (win) {
        count[win]++;
        if (took > slowest[win]) slowest[win] = took;
        const last = win === 'spill' ? w.spillStart + w.spillLen : total;
        if (k === last) acc[win] = now() - began[win];
      }
      if (w.firstSpill === null && k <= w.spillStart && volumes(sim)[2] > 0) w.spilledAt(k);
    }
    const points = abi.chahan_sim_lattice_len(sim, 0);
    const finalVolumes = volumes(sim);
    abi.chahan_sim_free(sim);
    const win = (name, start) => {
      const mean = acc[name] / Math.max(1, count[name]);
      return { start_step: start, steps: count[name], step_us: mean * 1e6, max_step_us: slowest[name] * 1e6, ns_per_point_step: (mean * 1e9) / points };
    };
    return { points, first_spill_step: w.firstSpill, spill: win('spill', w.spillStart), rest: win('rest', w.restStart), final_volumes_m3: finalVolumes };
  };

  // Warm the engine up (tiering) on one untimed replay before anything is timed.
  replayWindows('ring:10', 120);

  const out = [];
  const lattices = opts.lattices ?? (opts.quick ? ['ring:10'] : ['ring:10', 'ring:16', 'ring:21', 'ring:26', `square:${Math.sqrt(panArea / 1e4)}`]);
  for (const label of lattices) {
    // Small lattices: the fastest of 3 replays for each window (noise only adds time).
    const [kind, v] = label.split(':');
    const small = kind === 'ring' || Number(v) >= Math.sqrt(panArea / 5000);
    let r = null;
    for (let rep = 0; rep < (small && !opts.quick ? 3 : 1); rep++) {
      const x = replayWindows(label, 120);
      if (r === null) r = x;
      for (const name of ['spill', 'rest']) if (x[name].step_us < r[name].step_us) r[name] = x[name];
    }
    out.push({ kind: 'size', lattice: label, lattice_points: r.points, first_spill_step: r.first_spill_step, spill: r.spill, rest: r.rest, final_volumes_m3: r.final_volumes_m3 });
  }

  // Table 4.1: slide-wall-to-wall replayed whole at 120 Hz, default serving (0.8 L), the
  // step loop timed as one block (the poses included, as replay::replay does natively;
  // chahan_replay would add parsing the recording). The fastest of 3.
  const rings = opts.quick ? [10] : [10, 16, 21, 26];
  for (const n of rings) {
    let best = 0, steps = 0;
    for (let rep = 0; rep < (opts.quick ? 1 : 3); rep++) {
      const sim = newSim(`ring:${n}`, 0.0008);
      const dt = 1 / 120;
      steps = stepCount(slide, 120);
      const t0 = now();
      for (let k = 1; k <= steps; k++) {
        const [px, py, pz, qx, qy, qz, qw] = poseAt(slide, k * dt);
        abi.chahan_sim_step(sim, dt, px, py, pz, qx, qy, qz, qw);
      }
      const rate = steps / (now() - t0);
      abi.chahan_sim_free(sim);
      if (rate > best) best = rate;
    }
    out.push({ kind: 'table_4_1', lattice: `ring:${n}`, lattice_points: 1 + 3 * n * (n + 1), steps, steps_per_s: best });
  }

  // The largest square lattice under 2 ms per step at 90 Hz (geometric bisection).
  if (opts.budget && !opts.quick) {
    const budget = 0.002, hz = 90;
    const slideCost = (n) => {
      const label = `square:${Math.sqrt(panArea / n)}`;
      const sim = newSim(label, volume);
      const dt = 1 / hz;
      const total = stepCount(slide, hz);
      const times = [];
      for (let k = 1; k <= total; k++) {
        const p = poseAt(slide, k * dt);
        const t0 = now();
        abi.chahan_sim_step(sim, dt, ...p);
        times.push(now() - t0);
      }
      const points = abi.chahan_sim_lattice_len(sim, 0);
      abi.chahan_sim_free(sim);
      return [points, times.reduce((a, b) => a + b, 0) / times.length, Math.max(...times)];
    };
    const spillCost = (n) => {
      const r = replayWindows(`square:${Math.sqrt(panArea / n)}`, hz);
      return [r.points, r.spill.step_us * 1e-6, r.spill.max_step_us * 1e-6];
    };
    const rows = [];
    const criteria = [
      ['slide-wall-to-wall, whole replay, mean step', slideCost, false],
      ['tilt-to-spill, spill window, mean step', spillCost, false],
      ['tilt-to-spill, spill window, slowest step', spillCost, true],
    ];
    for (const [criterion, cost, slowestStep] of criteria) {
      const fits = (mean, max) => (slowestStep ? max : mean) <= budget;
      let lo = 200, hi = 0, n = 2000, loM = [0, NaN, NaN], hiM = [0, NaN];
      for (let i = 0; i < 12; i++) {
        const [p, mean, max] = cost(n);
        if (fits(mean, max)) {
          lo = n; loM = [p, mean, max]; n *= 2;
          if (hi > 0) break;
        } else {
          hi = n; hiM = [p, mean];
          if (lo > 200) break;
          n /= 2;
        }
        if (lo > 200 && hi > 0) break;
      }
      for (let i = 0; i < 5 && lo > 200 && hi > 0; i++) {
        const mid = Math.sqrt(lo * hi);
        const [p, mean, max] = cost(mid);
        if (fits(mean, max)) { lo = mid; loM = [p, mean, max]; } else { hi = mid; hiM = [p, mean]; }
      }
      rows.push({ criterion, lattice_points: loM[0], mean_step_ms: loM[1] * 1e3, max_step_ms: loM[2] * 1e3, next_larger_points: hiM[0], next_larger_mean_step_ms: hiM[1] * 1e3 });
    }
    out.push({ kind: 'vr_budget', budget_ms: 2, hz, rows });
  }
  return out;
}

async function main() {
  const opts = parseArgs(process.argv.slice(2));
  const wasmPath = opts.wasm ?? join(root, 'target/wasm32-unknown-unknown/release-wasm/chahan.wasm');
  if (!existsSync(wasmPath)) {
    console.error(`bench-wasm: ${wasmPath} is not built (RUSTFLAGS="-C target-feature=+simd128" cargo build -p chahan-capi --target wasm32-unknown-unknown --profile release-wasm)`);
    process.exit(1);
  }
  const input = {
    wasmBase64: readFileSync(wasmPath).toString('base64'),
    tiltText: readFileSync(join(root, 'recordings/tilt-to-spill.jsonl'), 'utf8'),
    slideText: readFileSync(join(root, 'recordings/slide-wall-to-wall.jsonl'), 'utf8'),
    opts: { quick: opts.quick, budget: opts.budget, lattices: opts.lattices, volume: opts.volume },
  };
  const emit = (runtime, version, rows) => {
    for (const r of rows) {
      const o = { ...r, runtime, runtime_version: version };
      if (opts.json) console.log(JSON.stringify(o));
      else if (o.kind === 'size') console.log(`${runtime} ${o.lattice} (${o.lattice_points} points): spill ${o.spill.ns_per_point_step.toFixed(1)} ns/pt/step, rest ${o.rest.ns_per_point_step.toFixed(1)} ns/pt/step`);
      else if (o.kind === 'table_4_1') console.log(`${runtime} Table 4.1 ${o.lattice}: ${o.steps_per_s.toFixed(0)} steps/s`);
      else console.log(`${runtime} ${JSON.stringify(o)}`);
    }
  };

  emit('node', process.version, await benchCore(input));

  if (opts.browser) {
    let chromium;
    try {
      const req = createRequire(join(root, 'web', 'package.json'));
      ({ chromium } = req('playwright-core'));
    } catch (e) {
      emit('chromium', null, [{ kind: 'skipped', why: `playwright-core is not installed in web/node_modules (${e.message})` }]);
      return;
    }
    const executablePath = '/usr/bin/chromium';
    if (!existsSync(executablePath)) {
      emit('chromium', null, [{ kind: 'skipped', why: `${executablePath} is missing (apt-get install -y chromium)` }]);
      return;
    }
    const browser = await chromium.launch({ executablePath, headless: true, args: ['--no-sandbox'] });
    try {
      const page = await browser.newPage();
      await page.setContent('<!doctype html><title>chahan bench</title>');
      const rows = await page.evaluate(benchCore, input);
      emit('chromium', browser.version(), rows);
    } finally {
      await browser.close();
    }
  }
}

main().catch((e) => {
  console.error(`bench-wasm: ${e.stack ?? e}`);
  process.exit(1);
});
