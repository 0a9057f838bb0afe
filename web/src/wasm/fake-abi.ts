/**
 * A stand-in implementation of the chahan.h ABI in TypeScript, over a real WebAssembly.Memory.
 *
 * Why it exists: the bridge's memory handling (pointer views, growth detaching views, error
 * strings) is tested against it without a Rust toolchain, and the scene can be developed with
 * `?fake=1` when no chahan.wasm was built. It is NOT the thesis model: a crude sand-pile
 * relaxation that conserves volume exactly and spills over the rim. The app only loads it on
 * explicit request and labels the page when it does.
 */
import type { ChahanExports } from './abi';

const G = 9.81;
const PAN_R = 0.1625;
const PAN_WALL = 0.064;
const PLATE_R = 0.13;
const PLATE_WALL = 0.018;
const PLATE_POS: [number, number, number] = [0.3, 0.008, 0.02];
const GRAIN_D = 0.005;
const FF_PARCEL = 2e-6; // m³ of rice per free-fall particle
const FF_CAP = 8192;

interface BodyState {
  n: number;
  xz: Float32Array;
  h: Float32Array; // mesh height = thickness in the fake, body-local m
  vol: Float64Array; // per-point volume, m³ (the conserved quantity)
  area: number; // per-point area, m²
  tris: Uint32Array;
  nbr: Int32Array[]; // neighbour lists
  rim: Uint8Array;
  outline: Float32Array;
  wall: number;
  spacing: number;
  pose: Float64Array;
  ep: Float32Array;
  epCount: number;
  ptrs: { xz: number; h: number; tris: number; outline: number; pose: number; ep: number };
}

interface FakeSim {
  bodies: BodyState[];
  volumes: Float64Array;
  volPtr: number;
  ff: Float32Array;
  ffVel: Float32Array;
  ffCount: number;
  ffPtr: number;
  time: number;
  params: number[];
  seed: number;
  error: string;
  errPtr: number;
  errLen: number;
  initial: number;
  container: number;
}

function hexLattice(rings: number, radius: number) {
  const index = new Map<string, number>();
  const pts: number[] = [];
  const spacing = radius / rings;
  for (let q = -rings; q <= rings; q++) {
    for (let r = -rings; r <= rings; r++) {
      if (Math.abs(q + r) > rings) continue;
      index.set(`${q},${r}`, pts.length / 2);
      // Scale by 0.98 so the hexagon's corners stay inside the circular wall.
      pts.push(0.98 * spacing * (q + r / 2), 0.98 * spacing * ((r * Math.sqrt(3)) / 2));
    }
  }
  const tris: number[] = [];
  const at = (q: number, r: number) => index.get(`${q},${r}`);
  for (let q = -rings; q <= rings; q++) {
    for (let r = -rings; r <= rings; r++) {
      const a = at(q, r);
      const b = at(q + 1, r);
      const c = at(q, r + 1);
      const d = at(q + 1, r - 1);
      if (a !== undefined && b !== undefined && c !== undefined) tris.push(a, c, b);
      if (a !== undefined && b !== undefined && d !== undefined) tris.push(a, b, d);
    }
  }
  return { xz: new Float32Array(pts), tris: new Uint32Array(tris), spacing };
}

function squareLattice(x0: number, x1: number, z0: number, z1: number, s: number) {
  const nx = Math.floor((x1 - x0) / s) + 1;
  const nz = Math.floor((z1 - z0) / s) + 1;
  const xz = new Float32Array(nx * nz * 2);
  for (let j = 0; j < nz; j++) {
    for (let i = 0; i < nx; i++) {
      xz[2 * (j * nx + i)] = x0 + i * s;
      xz[2 * (j * nx + i) + 1] = z0 + j * s;
    }
  }
  const tris: number[] = [];
  for (let j = 0; j + 1 < nz; j++) {
    for (let i = 0; i + 1 < nx; i++) {
      const a = j * nx + i;
      tris.push(a, a + nx, a + 1, a + 1, a + nx, a + nx + 1);
    }
  }
  return { xz, tris: new Uint32Array(tris), spacing: s };
}

function circle(r: number, n = 64): Float32Array {
  const o = new Float32Array(2 * n);
  for (let i = 0; i < n; i++) {
    // CCW seen from +y: x = cos, z = -sin.
    o[2 * i] = r * Math.cos((2 * Math.PI * i) / n);
    o[2 * i + 1] = -r * Math.sin((2 * Math.PI * i) / n);
  }
  return o;
}

function neighbours(n: number, tris: Uint32Array): Int32Array[] {
  const sets = Array.from({ length: n }, () => new Set<number>());
  for (let t = 0; t < tris.length; t += 3) {
    const a = tris[t]!;
    const b = tris[t + 1]!;
    const c = tris[t + 2]!;
    sets[a]!.add(b).add(c);
    sets[b]!.add(a).add(c);
    sets[c]!.add(a).add(b);
  }
  return sets.map((s) => Int32Array.from(s));
}

/** Rotates v by the inverse of unit quaternion q (world → local). */
function invRotate(q: ArrayLike<number>, v: [number, number, number]): [number, number, number] {
  const x = -q[0]!;
  const y = -q[1]!;
  const z = -q[2]!;
  const w = q[3]!;
  const tx = 2 * (y * v[2] - z * v[1]);
  const ty = 2 * (z * v[0] - x * v[2]);
  const tz = 2 * (x * v[1] - y * v[0]);
  return [v[0] + w * tx + (y * tz - z * ty), v[1] + w * ty + (z * tx - x * tz), v[2] + w * tz + (x * ty - y * tx)];
}

function rotate(q: ArrayLike<number>, v: [number, number, number]): [number, number, number] {
  return invRotate([-q[0]!, -q[1]!, -q[2]!, q[3]!], v);
}

export interface FakeAbi extends ChahanExports {
  /** Test hook: grow memory so that existing views detach. */
  __grow(pages: number): void;
}

export function createFakeAbi(): FakeAbi {
  const memory = new WebAssembly.Memory({ initial: 32, maximum: 4096 });
  let top = 1024; // keep 0..1023 unused so that 0 is never a valid pointer
  const alloc = (bytes: number, align = 8): number => {
    top = (top + align - 1) & ~(align - 1);
    const p = top;
    top += Math.max(bytes, 1);
    const need = top - memory.buffer.byteLength;
    if (need > 0) memory.grow(Math.ceil(need / 65536));
    return p;
  };
  const sims = new Map<number, FakeSim>();
  let createError = '';
  let createErrPtr = 0;
  let createErrLen = 0;

  const writeString = (s: string): [number, number] => {
    const bytes = new TextEncoder().encode(s);
    const p = alloc(bytes.length, 1);
    new Uint8Array(memory.buffer, p, bytes.length).set(bytes);
    return [p, bytes.length];
  };
  const setCreateError = (s: string) => {
    createError = s;
    [createErrPtr, createErrLen] = writeString(s);
  };
  const setError = (sim: FakeSim, s: string): number => {
    sim.error = s;
    [sim.errPtr, sim.errLen] = writeString(s);
    return -1;
  };

  // Typed arrays over memory are re-derived on each access because growth detaches them.
  const f32 = (p: number, n: number) => new Float32Array(memory.buffer, p, n);
  const f64 = (p: number, n: number) => new Float64Array(memory.buffer, p, n);
  const u32 = (p: number, n: number) => new Uint32Array(memory.buffer, p, n);

  function makeBody(xz: Float32Array, tris: Uint32Array, spacing: number, outline: Float32Array, wall: number, pose: number[], area: number): BodyState {
    const n = xz.length / 2;
    const nbr = neighbours(n, tris);
    const rim = new Uint8Array(n);
    let maxR = 0;
    for (let i = 0; i < n; i++) maxR = Math.max(maxR, Math.hypot(xz[2 * i]!, xz[2 * i + 1]!));
    for (let i = 0; i < n; i++) if (nbr[i]!.length < 6) rim[i] = 1;
    const ptrs = {
      xz: alloc(xz.byteLength),
      h: alloc(4 * n),
      tris: alloc(tris.byteLength),
      outline: alloc(outline.byteLength),
      pose: alloc(56),
      ep: alloc(16 * n),
    };
    return {
      n, xz, h: new Float32Array(n), vol: new Float64Array(n), area, tris, nbr, rim, outline, wall, spacing,
      pose: Float64Array.from(pose), ep: new Float32Array(4 * n), epCount: 0, ptrs,
    };
  }

  function publish(sim: FakeSim) {
    for (const b of sim.bodies) {
      for (let i = 0; i < b.n; i++) b.h[i] = b.vol[i]! / b.area;
      // EP particles: one grain on the surface of each point with rice, jittered by index.
      let k = 0;
      for (let i = 0; i < b.n; i++) {
        if (b.h[i]! < 0.003) continue;
        const j1 = Math.sin(i * 12.9898 + sim.seed) * 43758.5453;
        const j2 = Math.sin(i * 78.233 + sim.seed) * 12345.6789;
        b.ep[4 * k] = b.xz[2 * i]! + (j1 - Math.floor(j1) - 0.5) * b.spacing;
        b.ep[4 * k + 1] = b.h[i]! + 0.001;
        b.ep[4 * k + 2] = b.xz[2 * i + 1]! + (j2 - Math.floor(j2) - 0.5) * b.spacing;
        b.ep[4 * k + 3] = GRAIN_D * 0.8;
        k++;
      }
      b.epCount = k;
      f32(b.ptrs.xz, b.xz.length).set(b.xz);
      f32(b.ptrs.h, b.n).set(b.h);
      u32(b.ptrs.tris, b.tris.length).set(b.tris);
      f32(b.ptrs.outline, b.outline.length).set(b.outline);
      f64(b.ptrs.pose, 7).set(b.pose);
      f32(b.ptrs.ep, 4 * k).set(b.ep.subarray(0, 4 * k));
    }
    let pan = 0;
    let plate = 0;
    let counter = 0;
    for (let i = 0; i < sim.bodies[0]!.n; i++) pan += sim.bodies[0]!.vol[i]!;
    for (let i = 0; i < sim.bodies[1]!.n; i++) plate += sim.bodies[1]!.vol[i]!;
    for (let i = 0; i < sim.bodies[2]!.n; i++) counter += sim.bodies[2]!.vol[i]!;
    const air = sim.ffCount * FF_PARCEL;
    f64(sim.volPtr, 5).set([sim.initial, pan, air, plate, counter]);
    f32(sim.ffPtr, 4 * sim.ffCount).set(sim.ff.subarray(0, 4 * sim.ffCount));
  }

  function fill(sim: FakeSim) {
    const pan = sim.bodies[0]!;
    // Whole parcels only, so that spilling in FF_PARCEL units conserves volume exactly.
    for (const b of sim.bodies) b.vol.fill(0);
    const per = sim.initial / pan.n;
    pan.vol.fill(per);
    sim.ffCount = 0;
    sim.time = 0;
  }

  /** Moves rice down slopes steeper than the angle of repose (world heights). */
  function relax(b: BodyState, up: [number, number, number], tanRepose: number, rate: number) {
    const n = b.n;
    const w = new Float64Array(n);
    for (let i = 0; i < n; i++) {
      w[i] = b.xz[2 * i]! * up[0] + (b.vol[i]! / b.area) * up[1] + b.xz[2 * i + 1]! * up[2];
    }
    const flow = new Float64Array(n);
    for (let i = 0; i < n; i++) {
      if (b.vol[i]! <= 0) continue;
      const nb = b.nbr[i]!;
      let total = 0;
      const moves: number[] = [];
      for (let k = 0; k < nb.length; k++) {
        const j = nb[k]!;
        const excess = (w[i]! - w[j]!) / b.spacing - tanRepose;
        const m = excess > 0 ? excess : 0;
        moves.push(m);
        total += m;
      }
      if (total <= 0) continue;
      const out = Math.min(b.vol[i]!, rate * total * b.area * b.spacing * 0.25);
      flow[i]! -= out;
      for (let k = 0; k < nb.length; k++) flow[nb[k]!]! += (out * moves[k]!) / total;
    }
    for (let i = 0; i < n; i++) b.vol[i] = Math.max(0, b.vol[i]! + flow[i]!);
  }

  function deposit(b: BodyState, lx: number, lz: number, v: number): boolean {
    let best = -1;
    let bd = Infinity;
    for (let i = 0; i < b.n; i++) {
      const d = (b.xz[2 * i]! - lx) ** 2 + (b.xz[2 * i + 1]! - lz) ** 2;
      if (d < bd) {
        bd = d;
        best = i;
      }
    }
    if (best < 0 || bd > (2 * b.spacing) ** 2) return false;
    b.vol[best]! += v;
    return true;
  }

  function step(sim: FakeSim, dt: number, pose: number[]) {
    const pan = sim.bodies[0]!;
    const prevPose = Array.from(pan.pose);
    pan.pose.set(pose);
    const upLocal = invRotate(pose.slice(3), [0, 1, 0]);
    const tanR = Math.tan((sim.params[0]! * Math.PI) / 180);
    relax(pan, upLocal, tanR, 30 * dt * 120);
    // Spill: rim points whose pile reaches the wall top (measured along the pan normal), or
    // any rim rice when the pan is nearly vertical.
    for (let i = 0; i < pan.n; i++) {
      if (!pan.rim[i]) continue;
      const x = pan.xz[2 * i]!;
      const z = pan.xz[2 * i + 1]!;
      const outward = (x * upLocal[0] + z * upLocal[2]) / Math.hypot(x, z);
      const lip = upLocal[1] < 0.35 && outward < 0 ? 0 : PAN_WALL * 0.5;
      while (pan.vol[i]! / pan.area > lip && pan.vol[i]! >= FF_PARCEL && sim.ffCount < FF_CAP) {
        pan.vol[i]! -= FF_PARCEL;
        const k = sim.ffCount++;
        const wp = rotate(pose.slice(3), [x * 1.04, PAN_WALL, z * 1.04]);
        sim.ff[4 * k] = wp[0] + pose[0]!;
        sim.ff[4 * k + 1] = wp[1] + pose[1]!;
        sim.ff[4 * k + 2] = wp[2] + pose[2]!;
        sim.ff[4 * k + 3] = GRAIN_D;
        const jitter = Math.sin(k * 91.7 + sim.time * 13) * 0.2;
        sim.ffVel[3 * k] = (pose[0]! - prevPose[0]!) / dt + wp[0] * 2 + jitter;
        sim.ffVel[3 * k + 1] = 0;
        sim.ffVel[3 * k + 2] = (pose[2]! - prevPose[2]!) / dt + wp[2] * 2 - jitter;
      }
    }
    // Free fall; land on the plate or the counter.
    const plate = sim.bodies[1]!;
    const counter = sim.bodies[2]!;
    for (let k = 0; k < sim.ffCount; ) {
      sim.ffVel[3 * k + 1]! -= G * dt;
      sim.ff[4 * k]! += sim.ffVel[3 * k]! * dt;
      sim.ff[4 * k + 1]! += sim.ffVel[3 * k + 1]! * dt;
      sim.ff[4 * k + 2]! += sim.ffVel[3 * k + 2]! * dt;
      const x = sim.ff[4 * k]!;
      const y = sim.ff[4 * k + 1]!;
      const z = sim.ff[4 * k + 2]!;
      const px = x - PLATE_POS[0];
      const pz = z - PLATE_POS[2];
      let landed = false;
      if (y <= PLATE_POS[1] + 0.004 && Math.hypot(px, pz) < PLATE_R) landed = deposit(plate, px, pz, FF_PARCEL);
      if (!landed && y <= 0.002) {
        // Outside the counter lattice the parcel still lands somewhere, to keep volume closure.
        if (!deposit(counter, x, z, FF_PARCEL)) counter.vol[0]! += FF_PARCEL;
        landed = true;
      }
      if (landed) {
        const last = --sim.ffCount;
        sim.ff.copyWithin(4 * k, 4 * last, 4 * last + 4);
        sim.ffVel.copyWithin(3 * k, 3 * last, 3 * last + 3);
      } else {
        k++;
      }
    }
    relax(plate, [0, 1, 0], tanR, 20);
    relax(counter, [0, 1, 0], tanR, 20);
    sim.time += dt;
  }

  let nextHandle = 1;
  const get = (h: number): FakeSim | undefined => sims.get(h);

  const abi: FakeAbi = {
    memory,
    __grow(pages: number) {
      memory.grow(pages);
    },
    chahan_abi_version: () => 1,
    chahan_sim_new(container, latticeKind, latticeParam, model, seed, volumeM3) {
      if (!(volumeM3 >= 0 && volumeM3 < 0.005) || !Number.isFinite(latticeParam) || model > 2 || container > 2) {
        setCreateError(`invalid argument: volume_m3 = ${volumeM3}, lattice_param = ${latticeParam}`);
        return 0;
      }
      let lat;
      if (latticeKind === 0) {
        if (!(latticeParam >= 1 && latticeParam <= 200)) {
          setCreateError(`invalid argument: ring count ${latticeParam} (1..=200)`);
          return 0;
        }
        lat = hexLattice(Math.round(latticeParam), PAN_R);
      } else {
        if (!(latticeParam >= 0.0008 && latticeParam <= 0.05)) {
          setCreateError(`invalid argument: spacing ${latticeParam} m (0.0008..=0.05)`);
          return 0;
        }
        const s = latticeParam;
        const sq = squareLattice(-PAN_R, PAN_R, -PAN_R, PAN_R, s);
        // Keep points inside the circle; remap triangle indices.
        const keep = new Int32Array(sq.xz.length / 2).fill(-1);
        const xz: number[] = [];
        for (let i = 0; i < keep.length; i++) {
          if (Math.hypot(sq.xz[2 * i]!, sq.xz[2 * i + 1]!) < PAN_R - s * 0.5) {
            keep[i] = xz.length / 2;
            xz.push(sq.xz[2 * i]!, sq.xz[2 * i + 1]!);
          }
        }
        const tris: number[] = [];
        for (let t = 0; t < sq.tris.length; t += 3) {
          const a = keep[sq.tris[t]!]!;
          const b = keep[sq.tris[t + 1]!]!;
          const c = keep[sq.tris[t + 2]!]!;
          if (a >= 0 && b >= 0 && c >= 0) tris.push(a, b, c);
        }
        lat = { xz: new Float32Array(xz), tris: new Uint32Array(tris), spacing: s };
      }
      const panArea = (Math.PI * PAN_R * PAN_R) / (lat.xz.length / 2);
      const pan = makeBody(lat.xz, lat.tris, lat.spacing, circle(PAN_R), PAN_WALL, [0, 0.15, 0, 0, 0, 0, 1], panArea);
      const pl = hexLattice(12, PLATE_R * 0.92);
      const plate = makeBody(pl.xz, pl.tris, pl.spacing, circle(PLATE_R), PLATE_WALL, [...PLATE_POS, 0, 0, 0, 1], (Math.PI * (PLATE_R * 0.92) ** 2) / (pl.xz.length / 2));
      const co = squareLattice(-0.5, 0.9, -0.45, 0.45, 0.012);
      const counterOutline = new Float32Array([-0.5, 0.45, 0.9, 0.45, 0.9, -0.45, -0.5, -0.45]);
      const counter = makeBody(co.xz, co.tris, co.spacing, counterOutline, 0, [0, 0, 0, 0, 0, 0, 1], 0.012 * 0.012);
      const h = nextHandle++;
      const sim: FakeSim = {
        bodies: [pan, plate, counter], volumes: new Float64Array(5), volPtr: alloc(40),
        ff: new Float32Array(4 * FF_CAP), ffVel: new Float32Array(3 * FF_CAP), ffCount: 0,
        ffPtr: alloc(16 * FF_CAP), time: 0, params: [34, 0.6, 0.5], seed, error: '', errPtr: 0, errLen: 0,
        initial: volumeM3, container,
      };
      sims.set(h, sim);
      fill(sim);
      publish(sim);
      return h;
    },
    chahan_last_create_error: () => createErrPtr,
    chahan_last_create_error_len: () => createErrLen,
    chahan_sim_free(h) {
      sims.delete(h);
    },
    chahan_sim_reset(h, seed) {
      const sim = get(h);
      if (!sim) return -2;
      sim.seed = seed;
      sim.bodies[0]!.pose.set([0, 0.15, 0, 0, 0, 0, 1]);
      fill(sim);
      publish(sim);
      return 0;
    },
    chahan_sim_set_param(h, param, value) {
      const sim = get(h);
      if (!sim) return -2;
      if (param > 2 || !Number.isFinite(value)) return setError(sim, `invalid argument: parameter ${param} = ${value}`);
      sim.params[param] = value;
      return 0;
    },
    chahan_sim_get_param(h, param) {
      return get(h)?.params[param] ?? Number.NaN;
    },
    chahan_sim_step(h, dt, px, py, pz, qx, qy, qz, qw) {
      const sim = get(h);
      if (!sim) return -2;
      const all = [dt, px, py, pz, qx, qy, qz, qw];
      if (!all.every(Number.isFinite) || !(dt > 0 && dt <= 0.1)) {
        return setError(sim, `invalid argument: step(dt = ${dt}, pose = [${all.slice(1).join(', ')}])`);
      }
      const ql = Math.hypot(qx, qy, qz, qw);
      if (ql < 1e-6) return setError(sim, 'invalid argument: zero quaternion');
      step(sim, dt, [px, py, pz, qx / ql, qy / ql, qz / ql, qw / ql]);
      publish(sim);
      return 0;
    },
    chahan_sim_last_error: (h) => get(h)?.errPtr ?? 0,
    chahan_sim_last_error_len: (h) => get(h)?.errLen ?? 0,
    chahan_sim_volumes: (h) => get(h)?.volPtr ?? 0,
    chahan_sim_step_time_s: (h) => get(h)?.time ?? 0,
    chahan_sim_lattice_len: (h, b) => get(h)?.bodies[b]?.n ?? 0,
    chahan_sim_lattice_xz: (h, b) => get(h)?.bodies[b]?.ptrs.xz ?? 0,
    chahan_sim_mesh_height: (h, b) => get(h)?.bodies[b]?.ptrs.h ?? 0,
    chahan_sim_triangle_count: (h, b) => (get(h)?.bodies[b]?.tris.length ?? 0) / 3,
    chahan_sim_triangles: (h, b) => get(h)?.bodies[b]?.ptrs.tris ?? 0,
    chahan_sim_spacing_m: (h, b) => get(h)?.bodies[b]?.spacing ?? 0,
    chahan_sim_outline_len: (h, b) => (get(h)?.bodies[b]?.outline.length ?? 0) / 2,
    chahan_sim_outline_xz: (h, b) => get(h)?.bodies[b]?.ptrs.outline ?? 0,
    chahan_sim_wall_height_m: (h, b) => get(h)?.bodies[b]?.wall ?? 0,
    chahan_sim_body_pose: (h, b) => get(h)?.bodies[b]?.ptrs.pose ?? 0,
    chahan_sim_ep_count: (h, b) => get(h)?.bodies[b]?.epCount ?? 0,
    chahan_sim_ep_particles: (h, b) => get(h)?.bodies[b]?.ptrs.ep ?? 0,
    chahan_sim_ff_count: (h) => get(h)?.ffCount ?? 0,
    chahan_sim_ff_particles: (h) => get(h)?.ffPtr ?? 0,
    chahan_alloc: (len) => alloc(len, 1),
    chahan_free: () => {},
    chahan_replay() {
      setCreateError('the fake model cannot replay recordings');
      return -3n;
    },
  };
  void createError;
  return abi;
}
