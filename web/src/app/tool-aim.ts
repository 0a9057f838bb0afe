/**
 * Tools you can aim (issue 22, item 7), the frame's side: the pan and the plate as the held
 * tool's bounds see them (ToolControl refuses a move through either), where the rice's surface
 * is under a point (the tool is taken up just above it), and the contact marker below the
 * tool's lowest point on the rice (its gap, for the HUD and the tests). Raycasts against the
 * rice's heightfield meshes, the pan's and the plate's (a few thousand triangles, never the grains).
 */
import * as THREE from 'three';
import { Body } from '../wasm/chahan';
import type { Pose, Quat, Vec3 } from '../wasm/chahan';
import { PAN_REST_POSITION } from '../input/pan-control';
import { outlineRadius } from '../input/tool-bounds';
import type { ToolControl } from '../input/tool-control';
import type { ContactMarker } from '../scene/tool-mesh';
import type { World } from './world';

const DOWN = new THREE.Vector3(0, -1, 0);

function poseOf(a: ArrayLike<number>): Pose {
  return { p: [a[0]!, a[1]!, a[2]!] as Vec3, q: [a[3]!, a[4]!, a[5]!, a[6]!] as Quat };
}

export class ToolAim {
  private readonly ray = new THREE.Raycaster();
  private readonly shapes = new WeakMap<World, { pan: [number, number]; plate: [number, number] }>();
  private world: World | null = null;

  /** Before the devices poll: the bodies' poses and shapes for `tool`'s bounds, its surface probe. */
  update(w: World, tool: ToolControl): void {
    this.world = w;
    let s = this.shapes.get(w);
    if (!s) {
      const pan = w.sim.shape(Body.Pan);
      const plate = w.sim.shape(Body.Plate);
      s = { pan: [outlineRadius(pan.outlineXZ), pan.wallHeightM], plate: [outlineRadius(plate.outlineXZ), plate.wallHeightM] };
      this.shapes.set(w, s);
    }
    if (tool.kind === 0) {
      tool.world = null;
    } else {
      tool.world = {
        pan: { pose: poseOf(w.sim.body(Body.Pan).pose), radiusM: s.pan[0], wallM: s.pan[1] },
        plate: { pose: poseOf(w.sim.body(Body.Plate).pose), radiusM: s.plate[0], wallM: s.plate[1] },
      };
    }
    tool.surfaceAt ??= (x, z) => {
      const y = this.surfaceBelow(new THREE.Vector3(PAN_REST_POSITION[0] + x, PAN_REST_POSITION[1] + 0.4, PAN_REST_POSITION[2] + z));
      return y === null ? null : y - PAN_REST_POSITION[1];
    };
  }

  /** The height (sim frame) of the first rice surface straight below `from` (sim frame), or null. */
  surfaceBelow(from: THREE.Vector3): number | null {
    const hit = this.hitBelow(from);
    return hit ? hit.y : null;
  }

  private hitBelow(from: THREE.Vector3): THREE.Vector3 | null {
    const w = this.world;
    if (!w) return null;
    const meshes = w.view.riceSurfaces;
    for (const m of meshes) {
      m.updateWorldMatrix(true, false);
      m.geometry.computeBoundingSphere();
    }
    // The rice first; where there is none, the pan (its floor, its rim) or the plate.
    const solids = [w.view.panMesh, w.view.plateMesh];
    for (const o of solids) o.updateWorldMatrix(true, true);
    w.simRoot.updateWorldMatrix(true, false);
    const origin = w.simRoot.localToWorld(from.clone());
    const dir = DOWN.clone().transformDirection(w.simRoot.matrixWorld);
    this.ray.set(origin, dir);
    this.ray.far = 1;
    const hit = this.ray.intersectObjects([...meshes, ...solids], true)[0];
    return hit ? w.simRoot.worldToLocal(hit.point.clone()) : null;
  }

  /** After the views: the marker under the model's tool (its lowest point), or hidden. */
  place(marker: ContactMarker, kind: number, pose: Pose | null, carrying = false): void {
    if (kind === 0 || !pose) {
      marker.place(null, 0);
      return;
    }
    const q = new THREE.Quaternion(...pose.q);
    const p = new THREE.Vector3(...pose.p);
    // The lowest of the carrying part's points: the ladle's bowl bottom, the spatula's blade ends.
    const candidates = kind === 1 ? [new THREE.Vector3(0, 0, 0), new THREE.Vector3(0.045, 0, 0), new THREE.Vector3(-0.045, 0, 0)] : [new THREE.Vector3(0, 0, 0)];
    let low = candidates[0]!.applyQuaternion(q).add(p);
    for (const c of candidates.slice(1)) {
      const v = c.applyQuaternion(q).add(p);
      if (v.y < low.y) low = v;
    }
    const hit = this.hitBelow(new THREE.Vector3(low.x, low.y + 0.3, low.z));
    marker.place(hit, hit ? low.y - hit.y : 0, carrying);
  }
}
