/**
 * Container meshes built from the model's own description of each body (outline polygon and wall
 * height from the ABI), so what is drawn is exactly where the model keeps the rice.
 *
 * Body-local frame: origin at the floor centre, y up along the floor normal. The floor surface
 * is y = 0; everything solid lies below it or outside the outline.
 */
import * as THREE from 'three';
import type { BodyShape } from 'chahan';

export interface OutlineInfo {
  /** Mean distance of the outline vertices from the origin, m. */
  radius: number;
  /** True when the outline is a circle (within 2 %). */
  round: boolean;
}

export function outlineInfo(xz: Float32Array): OutlineInfo {
  const n = xz.length / 2;
  if (n === 0) return { radius: 0, round: false };
  let sum = 0;
  let min = Infinity;
  let max = 0;
  for (let i = 0; i < n; i++) {
    const r = Math.hypot(xz[2 * i]!, xz[2 * i + 1]!);
    sum += r;
    min = Math.min(min, r);
    max = Math.max(max, r);
  }
  const radius = sum / n;
  return { radius, round: n >= 12 && (max - min) / radius < 0.02 };
}

/** Materials of the frying pan: brushed aluminium/steel outside, dark non-stick inside. */
export function panMaterials() {
  return {
    // Brushed stainless: anisotropic highlights along the circumference.
    outside: new THREE.MeshPhysicalMaterial({ color: 0xd9dbe0, metalness: 1, roughness: 0.26, anisotropy: 0.6, envMapIntensity: 1.6, side: THREE.DoubleSide }),
    inside: new THREE.MeshPhysicalMaterial({ color: 0x1e1f22, metalness: 0.35, roughness: 0.42, clearcoat: 0.6, clearcoatRoughness: 0.35, side: THREE.DoubleSide }),
    handle: new THREE.MeshStandardMaterial({ color: 0x1a1512, metalness: 0.1, roughness: 0.55 }),
    rivet: new THREE.MeshStandardMaterial({ color: 0xd0d2d6, metalness: 1, roughness: 0.25 }),
  };
}

function lathe(points: [number, number][], segments = 96): THREE.LatheGeometry {
  return new THREE.LatheGeometry(points.map(([r, y]) => new THREE.Vector2(r, y)), segments);
}

/** Vertical walls and a floor for any outline (square tray, baking dish). */
function outlineContainer(xz: Float32Array, wall: number, thickness: number, inside: THREE.Material, outside: THREE.Material): THREE.Group {
  const g = new THREE.Group();
  const shape = new THREE.Shape();
  const n = xz.length / 2;
  // Shape lives in the xy plane; rotating −90° about x maps its y to −z, so use y = −z.
  for (let i = 0; i < n; i++) {
    const x = xz[2 * i]!;
    const y = -xz[2 * i + 1]!;
    if (i === 0) shape.moveTo(x, y);
    else shape.lineTo(x, y);
  }
  const floor = new THREE.Mesh(new THREE.ShapeGeometry(shape), inside);
  floor.rotation.x = -Math.PI / 2;
  floor.receiveShadow = true;
  g.add(floor);
  const pos: number[] = [];
  for (let i = 0; i < n; i++) {
    const j = (i + 1) % n;
    const ax = xz[2 * i]!;
    const az = xz[2 * i + 1]!;
    const bx = xz[2 * j]!;
    const bz = xz[2 * j + 1]!;
    pos.push(ax, 0, az, bx, 0, bz, bx, wall, bz, ax, 0, az, bx, wall, bz, ax, wall, az);
  }
  const wg = new THREE.BufferGeometry();
  wg.setAttribute('position', new THREE.Float32BufferAttribute(pos, 3));
  wg.computeVertexNormals();
  const walls = new THREE.Mesh(wg, inside);
  walls.castShadow = walls.receiveShadow = true;
  g.add(walls);
  const under = new THREE.Mesh(new THREE.ShapeGeometry(shape), outside);
  under.rotation.x = Math.PI / 2;
  under.position.y = -thickness;
  g.add(under);
  return g;
}

/**
 * The frying pan: floor + vertical inner wall to the model's wall height, a rolled rim, the
 * outside shell, and a handle on the −x side (the side away from the plate, so pouring over the
 * far rim is the natural motion).
 */
export function buildPan(shape: BodyShape): THREE.Group {
  const mats = panMaterials();
  const group = new THREE.Group();
  group.name = 'pan';
  const info = outlineInfo(shape.outlineXZ);
  const H = shape.wallHeightM > 0 ? shape.wallHeightM : 0.064;
  const t = 0.004; // wall thickness
  let R = info.radius > 0 ? info.radius : 0.1625;
  if (info.round) {
    const f = 0.012; // fillet between floor and wall
    const inner: [number, number][] = [[0, 0], [R - f, 0]];
    for (let k = 1; k <= 6; k++) {
      const a = (k / 6) * (Math.PI / 2);
      inner.push([R - f + Math.sin(a) * f, f - Math.cos(a) * f]);
    }
    inner.push([R, H]);
    // Rolled lip.
    for (let k = 1; k <= 6; k++) {
      const a = (k / 6) * Math.PI;
      inner.push([R + t / 2 - (Math.cos(a) * t) / 2, H + (Math.sin(a) * t) / 2]);
    }
    const innerMesh = new THREE.Mesh(lathe(inner), mats.inside);
    innerMesh.receiveShadow = true;
    innerMesh.castShadow = true;
    group.add(innerMesh);
    const outer: [number, number][] = [[R + t, H]];
    outer.push([R + t, f]);
    for (let k = 1; k <= 6; k++) {
      const a = (k / 6) * (Math.PI / 2);
      outer.push([R + t - f + Math.cos(a) * f, f - t - Math.sin(a) * f]);
    }
    outer.push([0, -t]);
    const outerMesh = new THREE.Mesh(lathe(outer), mats.outside);
    outerMesh.castShadow = true;
    outerMesh.receiveShadow = true;
    group.add(outerMesh);
  } else {
    group.add(outlineContainer(shape.outlineXZ, H, t, mats.inside, mats.outside));
    let minX = 0;
    for (let i = 0; i < shape.outlineXZ.length; i += 2) minX = Math.min(minX, shape.outlineXZ[i]!);
    R = -minX;
  }
  // Handle: riveted bracket at the rim, then a tapered grip angled up ~12°.
  const handle = new THREE.Group();
  handle.position.set(-R - t, H * 0.72, 0);
  handle.rotation.z = -0.21; // raise the free end
  const bracket = new THREE.Mesh(new THREE.BoxGeometry(0.05, 0.016, 0.026), mats.outside);
  bracket.position.x = -0.022;
  handle.add(bracket);
  for (const z of [-0.007, 0.007]) {
    const rivet = new THREE.Mesh(new THREE.SphereGeometry(0.0035, 10, 6), mats.rivet);
    rivet.position.set(0.002, 0, z);
    rivet.scale.set(0.6, 1, 1);
    handle.add(rivet);
  }
  const grip = new THREE.Mesh(new THREE.CylinderGeometry(0.0115, 0.0145, 0.17, 20, 1), mats.handle);
  grip.rotation.z = Math.PI / 2;
  grip.position.x = -0.045 - 0.085;
  grip.scale.set(1, 1, 0.8);
  handle.add(grip);
  const cap = new THREE.Mesh(new THREE.SphereGeometry(0.0115, 16, 8), mats.handle);
  cap.position.x = -0.045 - 0.17;
  cap.scale.set(0.6, 1, 0.8);
  handle.add(cap);
  const hole = new THREE.Mesh(new THREE.TorusGeometry(0.006, 0.0015, 8, 16), mats.rivet);
  hole.position.x = -0.2;
  hole.rotation.x = Math.PI / 2;
  handle.add(hole);
  handle.traverse((o) => {
    o.castShadow = true;
    o.receiveShadow = true;
  });
  group.add(handle);
  return group;
}

/** The plate (body 1): a white glazed ceramic disc whose well matches the model's outline. */
export function buildPlate(shape: BodyShape, heightAboveCounter: number): THREE.Group {
  const group = new THREE.Group();
  group.name = 'plate';
  const mat = new THREE.MeshPhysicalMaterial({
    color: 0xf7f5f0,
    roughness: 0.18,
    metalness: 0,
    clearcoat: 1,
    clearcoatRoughness: 0.08,
    side: THREE.DoubleSide,
  });
  const info = outlineInfo(shape.outlineXZ);
  const R = info.radius > 0 ? info.radius : 0.13;
  const H = shape.wallHeightM > 0 ? shape.wallHeightM : 0.015;
  const base = Math.max(0.002, heightAboveCounter);
  if (info.round) {
    // As the model's plate: a flat floor to (almost) its outline, a low wall of its wall height,
    // then the glazed rim flange; underneath, a foot ring standing on the counter.
    const floorR = R * 0.9;
    const pts: [number, number][] = [[0, 0], [floorR, 0]];
    for (let k = 1; k <= 8; k++) {
      const u = k / 8;
      pts.push([floorR + (R - floorR) * Math.sin((u * Math.PI) / 2), H * (1 - Math.cos((u * Math.PI) / 2))]);
    }
    const rim = R + 0.026;
    pts.push([R + 0.01, H + 0.002]);
    pts.push([rim, H + 0.004]);
    pts.push([rim + 0.002, H + 0.0015]);
    pts.push([rim, H - 0.002]);
    pts.push([R, H * 0.45 - 0.003]);
    pts.push([floorR * 0.75, -base * 0.4]);
    pts.push([floorR * 0.7, -base]);
    pts.push([floorR * 0.66, -base]);
    pts.push([floorR * 0.64, -base * 0.5]);
    pts.push([0, -base * 0.5]);
    const mesh = new THREE.Mesh(lathe(pts, 96), mat);
    mesh.castShadow = mesh.receiveShadow = true;
    group.add(mesh);
  } else {
    group.add(outlineContainer(shape.outlineXZ, H, base, mat, mat));
  }
  return group;
}
