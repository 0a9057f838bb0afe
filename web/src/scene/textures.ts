/**
 * Procedural textures drawn on 2D canvases: no downloaded assets. Each generator is seeded so
 * screenshots are reproducible. Items near an edge are drawn again on the opposite edge so the
 * textures tile seamlessly (they repeat across the rice and the counter).
 */
import * as THREE from 'three';

export function mulberry32(seed: number): () => number {
  let a = seed >>> 0;
  return () => {
    a = (a + 0x6d2b79f5) >>> 0;
    let t = a;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
}

function canvas(size: number): [HTMLCanvasElement, CanvasRenderingContext2D] {
  const c = document.createElement('canvas');
  c.width = c.height = size;
  const g = c.getContext('2d');
  if (!g) throw new Error('2D canvas is unavailable');
  return [c, g];
}

/** Calls draw at (x, y) and at the wrapped copies needed for a seamless tile. */
function wrapDraw(size: number, x: number, y: number, r: number, draw: (x: number, y: number) => void): void {
  for (const dx of [-size, 0, size]) {
    for (const dy of [-size, 0, size]) {
      const xx = x + dx;
      const yy = y + dy;
      if (xx + r < 0 || xx - r > size || yy + r < 0 || yy - r > size) continue;
      draw(xx, yy);
    }
  }
}

function hsl(h: number, s: number, l: number): string {
  return `hsl(${h.toFixed(1)} ${s.toFixed(1)}% ${l.toFixed(1)}%)`;
}

export interface RiceTextures {
  map: THREE.CanvasTexture;
  bump: THREE.CanvasTexture;
  /** World size one texture repeat covers, m. */
  tileM: number;
}

/**
 * Rice: a pale golden base, densely packed elongated grains (white to cream, some golden where
 * the oil browned them). No painted mix-ins: egg, scallion and ham are the model's ingredients
 * (issue 18), drawn where it puts them (grains by kind, surface pieces by share). The bump map
 * makes each grain a rounded ridge.
 */
export function makeRiceTextures(size = 1024, seed = 7): RiceTextures {
  const rnd = mulberry32(seed);
  const [c, g] = canvas(size);
  const [bc, bg] = canvas(size);
  const px = size / 0.1; // pixels per metre: the tile covers 10 cm
  g.fillStyle = hsl(38, 40, 52);
  g.fillRect(0, 0, size, size);
  bg.fillStyle = '#000';
  bg.fillRect(0, 0, size, size);
  // Browned mottling under the grains.
  for (let i = 0; i < 220; i++) {
    const x = rnd() * size;
    const y = rnd() * size;
    const r = (0.004 + rnd() * 0.01) * px;
    wrapDraw(size, x, y, r, (xx, yy) => {
      const grad = g.createRadialGradient(xx, yy, 0, xx, yy, r);
      grad.addColorStop(0, hsl(28 + rnd() * 10, 55, 24 + rnd() * 12));
      grad.addColorStop(1, 'rgba(0,0,0,0)');
      g.fillStyle = grad;
      g.fillRect(xx - r, yy - r, 2 * r, 2 * r);
    });
  }
  const grain = (x: number, y: number, len: number, wid: number, ang: number, base: [number, number, number]) => {
    wrapDraw(size, x, y, len, (xx, yy) => {
      g.save();
      g.translate(xx, yy);
      g.rotate(ang);
      // Dark outline = the crevice between grains.
      g.fillStyle = 'rgba(60,30,8,0.55)';
      g.beginPath();
      g.ellipse(0, 0, len / 2 + 1.5, wid / 2 + 1.5, 0, 0, Math.PI * 2);
      g.fill();
      const grad = g.createLinearGradient(0, -wid / 2, 0, wid / 2);
      grad.addColorStop(0, hsl(base[0], base[1], base[2] + 14));
      grad.addColorStop(0.45, hsl(base[0], base[1], base[2]));
      grad.addColorStop(1, hsl(base[0] - 4, base[1] + 5, base[2] - 16));
      g.fillStyle = grad;
      g.beginPath();
      g.ellipse(0, 0, len / 2, wid / 2, 0, 0, Math.PI * 2);
      g.fill();
      // Glossy oil highlight.
      g.fillStyle = 'rgba(255,250,230,0.35)';
      g.beginPath();
      g.ellipse(-len * 0.08, -wid * 0.18, len * 0.28, wid * 0.12, 0, 0, Math.PI * 2);
      g.fill();
      g.restore();
      bg.save();
      bg.translate(xx, yy);
      bg.rotate(ang);
      const bgrad = bg.createRadialGradient(0, 0, 0, 0, 0, len / 2);
      bgrad.addColorStop(0, '#fff');
      bgrad.addColorStop(0.7, '#999');
      bgrad.addColorStop(1, '#222');
      bg.fillStyle = bgrad;
      bg.beginPath();
      bg.ellipse(0, 0, len / 2, wid / 2, 0, 0, Math.PI * 2);
      bg.fill();
      bg.restore();
    });
  };
  // Grains: ~6 mm × 2.6 mm, several layers so no base shows through in the middle.
  const nGrains = Math.round(2.6 * (0.1 * 0.1) / (0.006 * 0.0026));
  for (let i = 0; i < nGrains; i++) {
    const len = (0.0052 + rnd() * 0.0016) * px;
    const wid = (0.0023 + rnd() * 0.0007) * px;
    const browned = rnd();
    const base: [number, number, number] =
      browned < 0.6 ? [44 + rnd() * 6, 35 + rnd() * 15, 80 + rnd() * 7] : browned < 0.92 ? [40 + rnd() * 5, 50, 70 + rnd() * 8] : [34, 55, 56 + rnd() * 8];
    grain(rnd() * size, rnd() * size, len, wid, rnd() * Math.PI, base);
  }


  const map = new THREE.CanvasTexture(c);
  map.colorSpace = THREE.SRGBColorSpace;
  const bump = new THREE.CanvasTexture(bc);
  for (const t of [map, bump]) {
    t.wrapS = t.wrapT = THREE.RepeatWrapping;
    t.anisotropy = 4;
    t.generateMipmaps = true;
    t.minFilter = THREE.LinearMipmapLinearFilter;
  }
  return { map, bump, tileM: 0.1 };
}

/** Butcher-block wood: strips of varied tone with grain streaks and a few knots. */
export function makeWoodTexture(size = 1024, seed = 3): THREE.CanvasTexture {
  const rnd = mulberry32(seed);
  const [c, g] = canvas(size);
  const strips = 16;
  const w = size / strips;
  for (let s = 0; s < strips; s++) {
    const hue = 28 + rnd() * 8;
    const light = 44 + rnd() * 14;
    g.fillStyle = hsl(hue, 45 + rnd() * 10, light);
    g.fillRect(s * w, 0, w, size);
    // Grain: thin darker streaks along the strip, wavering slightly.
    for (let k = 0; k < 26; k++) {
      const x0 = s * w + rnd() * w;
      const amp = 1 + rnd() * 3;
      const freq = 0.005 + rnd() * 0.01;
      const ph = rnd() * 6;
      g.strokeStyle = `hsla(${hue - 6}, 50%, ${light - 14 - rnd() * 10}%, ${0.25 + rnd() * 0.35})`;
      g.lineWidth = 0.6 + rnd() * 1.6;
      g.beginPath();
      for (let y = 0; y <= size; y += 8) {
        const x = Math.min(s * w + w - 1, Math.max(s * w + 1, x0 + Math.sin(y * freq + ph) * amp));
        if (y === 0) g.moveTo(x, y);
        else g.lineTo(x, y);
      }
      g.stroke();
    }
    if (rnd() < 0.25) {
      const ky = rnd() * size;
      const kx = s * w + w * (0.3 + rnd() * 0.4);
      const grad = g.createRadialGradient(kx, ky, 0, kx, ky, w * 0.3);
      grad.addColorStop(0, hsl(hue - 8, 50, light - 25));
      grad.addColorStop(1, 'rgba(0,0,0,0)');
      g.fillStyle = grad;
      g.fillRect(kx - w, ky - w, 2 * w, 2 * w);
    }
    // Glue line between strips.
    g.fillStyle = 'rgba(40,20,5,0.35)';
    g.fillRect(s * w, 0, 1.5, size);
  }
  const t = new THREE.CanvasTexture(c);
  t.colorSpace = THREE.SRGBColorSpace;
  t.wrapS = t.wrapT = THREE.RepeatWrapping;
  t.anisotropy = 4;
  return t;
}

/** White subway tiles with grey grout for the backsplash. */
export function makeTileTexture(size = 512, seed = 5): THREE.CanvasTexture {
  const rnd = mulberry32(seed);
  const [c, g] = canvas(size);
  g.fillStyle = '#b9b4aa';
  g.fillRect(0, 0, size, size);
  const rows = 8;
  const th = size / rows;
  const tw = th * 2;
  for (let r = 0; r < rows; r++) {
    const off = r % 2 ? tw / 2 : 0;
    for (let x = -tw; x < size + tw; x += tw) {
      const l = 88 + rnd() * 6;
      const grad = g.createLinearGradient(0, r * th, 0, r * th + th);
      grad.addColorStop(0, hsl(40, 12, l + 3));
      grad.addColorStop(1, hsl(40, 10, l - 4));
      g.fillStyle = grad;
      g.fillRect(x + off + 3, r * th + 3, tw - 6, th - 6);
    }
  }
  const t = new THREE.CanvasTexture(c);
  t.colorSpace = THREE.SRGBColorSpace;
  t.wrapS = t.wrapT = THREE.RepeatWrapping;
  return t;
}
