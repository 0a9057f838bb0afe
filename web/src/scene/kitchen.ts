/**
 * The kitchen around the simulation: a butcher-block counter whose top is the sim world's
 * y = 0, a tiled backsplash, a cabinet below, a floor (seen in VR), and the lights.
 * One directional key light casts the soft shadows; a hemisphere light and a generated room
 * environment (for the metal's reflections) fill in. All geometry is in the sim world frame.
 */
import * as THREE from 'three';
import { RoomEnvironment } from 'three/examples/jsm/environments/RoomEnvironment.js';
import { makeTileTexture, makeWoodTexture } from './textures';

export interface KitchenOptions {
  shadowMapSize: number;
  /** Counter top height above the room floor, m (only the floor below depends on it). */
  counterHeight: number;
}

export interface KitchenTextures {
  wood: THREE.Texture;
  tile: THREE.Texture;
}

export function makeKitchenTextures(): KitchenTextures {
  return { wood: makeWoodTexture(), tile: makeTileTexture() };
}

export function buildKitchen(tex: KitchenTextures, opts: KitchenOptions): { group: THREE.Group; key: THREE.DirectionalLight } {
  const group = new THREE.Group();
  group.name = 'kitchen';
  const W = 1.9;
  const D = 0.92; // covers the model's counter body (z to +0.4) with a margin
  const z0 = -0.45; // back edge (wall)
  const T = 0.04;
  const wood = tex.wood.clone();
  wood.repeat.set(W / 0.6, D / 0.6);
  wood.needsUpdate = true;
  const top = new THREE.Mesh(
    new THREE.BoxGeometry(W, T, D),
    new THREE.MeshStandardMaterial({ map: wood, roughness: 0.62, metalness: 0 }),
  );
  top.position.set(0.1, -T / 2, z0 + D / 2);
  top.receiveShadow = true;
  group.add(top);

  const tile = tex.tile.clone();
  tile.repeat.set(W / 0.3, 0.7 / 0.3);
  tile.needsUpdate = true;
  const wall = new THREE.Mesh(new THREE.PlaneGeometry(W + 2, 1.4), new THREE.MeshStandardMaterial({ map: tile, roughness: 0.35 }));
  wall.position.set(0.1, 0.7, z0);
  wall.receiveShadow = true;
  group.add(wall);

  const h = opts.counterHeight;
  const cabinet = new THREE.Mesh(
    new THREE.BoxGeometry(W - 0.02, h - T - 0.1, D - 0.06),
    new THREE.MeshStandardMaterial({ color: 0x4d5a57, roughness: 0.7 }),
  );
  cabinet.position.set(0.1, -T - (h - T - 0.1) / 2, z0 + (D - 0.06) / 2);
  group.add(cabinet);
  const floor = new THREE.Mesh(new THREE.PlaneGeometry(6, 6), new THREE.MeshStandardMaterial({ color: 0x8a7e70, roughness: 0.9 }));
  floor.rotation.x = -Math.PI / 2;
  floor.position.y = -h;
  group.add(floor);

  const hemi = new THREE.HemisphereLight(0xfff4e6, 0x6b5440, 0.9);
  group.add(hemi);
  const key = new THREE.DirectionalLight(0xfff1de, 2.6);
  key.position.set(-0.35, 1.3, 0.55);
  key.target.position.set(0.15, 0, 0);
  key.castShadow = true;
  key.shadow.mapSize.set(opts.shadowMapSize, opts.shadowMapSize);
  const cam = key.shadow.camera;
  cam.left = -0.6;
  cam.right = 0.75;
  cam.top = 0.6;
  cam.bottom = -0.6;
  cam.near = 0.3;
  cam.far = 2.5;
  // PCF radius in texels: a soft penumbra like a large kitchen window.
  key.shadow.radius = opts.shadowMapSize >= 1024 ? 5 : 2.5;
  key.shadow.bias = -0.0004;
  key.shadow.normalBias = 0.0015;
  group.add(key, key.target);
  return { group, key };
}

/** A prefiltered environment map generated in code (no HDR download) for metal reflections. */
export function makeEnvironment(renderer: THREE.WebGLRenderer): THREE.Texture {
  const pmrem = new THREE.PMREMGenerator(renderer);
  const env = pmrem.fromScene(new RoomEnvironment(), 0.04).texture;
  pmrem.dispose();
  return env;
}
