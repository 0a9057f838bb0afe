/**
 * A text panel inside VR (HTML overlays are not visible in immersive-vr): the study's current
 * instruction or question, drawn on a canvas texture on a plane behind the counter.
 */
import * as THREE from 'three';
import type { StudyMirror } from './panel';
import { UI_FONT_STACK } from '../ui/fonts';

export class VrPanel {
  readonly mesh: THREE.Mesh;
  private readonly canvas = document.createElement('canvas');
  private readonly texture: THREE.CanvasTexture;

  constructor() {
    this.canvas.width = 1024;
    this.canvas.height = 512;
    this.texture = new THREE.CanvasTexture(this.canvas);
    this.texture.colorSpace = THREE.SRGBColorSpace;
    this.mesh = new THREE.Mesh(
      new THREE.PlaneGeometry(0.8, 0.4),
      new THREE.MeshBasicMaterial({ map: this.texture, transparent: true, toneMapped: false }),
    );
    this.mesh.visible = false;
  }

  show(view: StudyMirror | null): void {
    this.mesh.visible = view !== null;
    if (!view) return;
    const g = this.canvas.getContext('2d');
    if (!g) return;
    g.clearRect(0, 0, 1024, 512);
    g.fillStyle = 'rgba(20,18,16,0.88)';
    g.beginPath();
    g.roundRect(0, 0, 1024, 512, 28);
    g.fill();
    g.fillStyle = '#ffe7b0';
    g.font = `bold 34px ${UI_FONT_STACK}`;
    let y = 60;
    for (const line of view.title.split('\n')) {
      y = wrap(g, line, 40, y, 944, 42);
    }
    g.fillStyle = '#f4f1ea';
    g.font = `26px ${UI_FONT_STACK}`;
    y += 16;
    for (const line of view.body.split('\n')) {
      y = wrap(g, line, 40, y, 944, 34);
    }
    this.texture.needsUpdate = true;
  }
}

function wrap(g: CanvasRenderingContext2D, text: string, x: number, y: number, width: number, lh: number): number {
  let line = '';
  // Split on spaces, and between CJK characters (which have no spaces).
  const tokens = text.match(/[\u3000-\u9fff\uff00-\uffef]|[^\s\u3000-\u9fff\uff00-\uffef]+\s*|\s+/g) ?? [];
  for (const t of tokens) {
    if (g.measureText(line + t).width > width && line) {
      g.fillText(line, x, y);
      y += lh;
      line = t.trimStart();
    } else line += t;
  }
  g.fillText(line, x, y);
  return y + lh;
}
