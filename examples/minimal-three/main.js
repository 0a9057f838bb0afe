// A pan of fried rice in a bare three.js scene: move the mouse right to tilt it over the plate.
import * as THREE from 'three';
import { Simulation } from 'chahan';
import { RiceObject } from 'chahan/three';

const renderer = new THREE.WebGLRenderer({ antialias: true });
renderer.setPixelRatio(devicePixelRatio);
renderer.setSize(innerWidth, innerHeight);
document.body.append(renderer.domElement);
const scene = new THREE.Scene();
scene.background = new THREE.Color(0xdde3ea);
const camera = new THREE.PerspectiveCamera(40, innerWidth / innerHeight, 0.01, 10);
camera.position.set(0.1, 0.7, 0.75);
camera.lookAt(0.12, 0.1, 0);
scene.add(new THREE.HemisphereLight(0xffffff, 0x667788, 2), new THREE.DirectionalLight(0xffffff, 2.5));
const counter = new THREE.Mesh(new THREE.PlaneGeometry(1.2, 0.8), new THREE.MeshStandardMaterial({ color: 0x9a7b5c }));
counter.rotation.x = -Math.PI / 2;
scene.add(counter);

const sim = await Simulation.create({ moundRadiusM: 0.09 }); // loads chahan.wasm next to the package
const rice = new RiceObject(sim); // the pan, its rice and grains, the plate, the spill
scene.add(rice);
window.__chahan = { sim, rice }; // for tests and the console

// The handle: the mouse's x tilts the pan towards the plate (level at the left, 86° at the right).
const handle = new THREE.Object3D();
const target = { x: 0, z: 0 };
addEventListener('pointermove', (e) => {
  target.z = -1.5 * Math.max(0, Math.min(1, (e.clientX / innerWidth - 0.1) / 0.8));
  target.x = 0.5 * (e.clientY / innerHeight - 0.5);
});
addEventListener('resize', () => {
  renderer.setSize(innerWidth, innerHeight);
  camera.aspect = innerWidth / innerHeight;
  camera.updateProjectionMatrix();
});
renderer.setAnimationLoop(() => {
  for (let i = 0; i < 4; i++) {
    handle.rotation.x += 0.05 * (target.x - handle.rotation.x); // eased: no sudden jerks
    handle.rotation.z += 0.05 * (target.z - handle.rotation.z);
    handle.position.set(-0.12 * handle.rotation.z, 0.15 - 0.1 * handle.rotation.z, 0); // over the plate
    sim.step(1 / 120, handle); // takes { position, quaternion } as well as { p, q }
  }
  rice.update();
  renderer.render(scene, camera);
});
