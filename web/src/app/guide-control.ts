/**
 * The first-run guide (issue 22) and the panel inside VR: what the guide reads of the model to
 * know a step is done (`probe`), the most rice a toss had in the air between its looks
 * (`noteTossed`, after every step), and the panel inside the room, which shows the study's view
 * when it has one, else (in a VR session) the guide's step (HTML is not drawn in immersive-vr).
 */
import type * as THREE from 'three';
import type { ChahanModule } from '../wasm/chahan';
import type { PanControl } from '../input/pan-control';
import type { PanDriver } from '../input/pan-driver';
import type { ToolControl } from '../input/tool-control';
import { SIM_ROOT_IN_ROOM } from '../scene/stage';
import type { StudyMirror } from '../study/panel';
import { VrPanel } from '../study/vr-panel';
import { Guide, pouredAndTossed, type GuideProbe } from '../ui/guide';
import type { World } from './world';

/** Where the panel stands in the room, from the pan's rest (m): a little right, up and behind. */
const VR_PANEL_OFFSET_M: [number, number, number] = [0.1, 0.55, -0.4];

/** What the guide looks at besides the model: the devices, and whether another panel is open. */
export interface GuideHost {
  readonly primary: World;
  readonly driver: PanDriver;
  readonly control: PanControl;
  readonly toolControl: ToolControl;
  /** The study, the toss lesson or the fried-rice lesson is open (the guide steps back). */
  othersOpen(): boolean;
}

export class GuideControl {
  readonly guide: Guide;
  private readonly vrPanel = new VrPanel();
  /** What the study shows inside VR (it has the panel first), and what the panel shows now. */
  private studyMirror: StudyMirror | null = null;
  private panelKey = '';
  /** See noteTossed, m³. */
  private tossedPeakM3 = 0;

  constructor(
    parent: HTMLElement,
    private readonly module: ChahanModule,
    private readonly renderer: THREE.WebGLRenderer,
  ) {
    this.guide = new Guide(parent);
  }

  /** New worlds: the panel stands in the primary's room. */
  worldsBuilt(primary: World): void {
    primary.scene.add(this.vrPanel.mesh);
    const p = SIM_ROOT_IN_ROOM.p;
    this.vrPanel.mesh.position.set(p[0] + VR_PANEL_OFFSET_M[0], p[1] + VR_PANEL_OFFSET_M[1], p[2] + VR_PANEL_OFFSET_M[2]);
  }

  /** The study's view for the panel inside VR (null: none). */
  mirrorStudy(view: StudyMirror | null): void {
    this.studyMirror = view;
    this.showInVr();
  }

  /**
   * After every step: the most rice a toss had in the air since the guide last looked (it looks
   * a few times a second, and a slow frame can step a whole short flight between two looks).
   */
  noteTossed(primary: World): void {
    if (!this.guide.open) return;
    const t = pouredAndTossed(primary.sim, this.module.ingredientPresets).tossedM3;
    if (t > this.tossedPeakM3) this.tossedPeakM3 = t;
  }

  /** Once a frame: the guide's look, and the panel inside VR while presenting (or until it is hidden). */
  update(time: number, host: GuideHost): void {
    this.guide.update(time, () => this.probe(host));
    if (this.renderer.xr.isPresenting || this.panelKey !== '') this.showInVr();
  }

  private probe(host: GuideHost): GuideProbe {
    const sim = host.primary.sim;
    const q = host.driver.current().q;
    const poured = pouredAndTossed(sim, this.module.ingredientPresets);
    const tool = host.toolControl;
    const tossedPeakM3 = this.tossedPeakM3;
    this.tossedPeakM3 = 0;
    return {
      device: host.control.lastDevice,
      tiltDeg: (2 * Math.acos(Math.min(1, Math.abs(q[3]))) * 180) / Math.PI,
      ingredientM3: poured.ingredientM3,
      airM3: Math.max(poured.tossedM3, tossedPeakM3),
      toolKind: tool.kind,
      toolHeightM: tool.offset[1],
      toolTracked: tool.absolute !== null,
      plateM3: sim.volumes().plate ?? 0,
      othersOpen: host.othersOpen(),
      presenting: this.renderer.xr.isPresenting,
    };
  }

  /** The panel inside VR, redrawn only when what it shows changes. */
  private showInVr(): void {
    const guide = this.renderer.xr.isPresenting ? this.guide.mirror() : null;
    const view = this.studyMirror ?? guide;
    const key = view ? `${view.title}\n${view.body}\n${view.question}` : '';
    if (key === this.panelKey) return;
    this.panelKey = key;
    this.vrPanel.show(view);
  }

  /** The text the panel inside VR shows ('' when hidden): for tests. */
  panelText(): string {
    return this.vrPanel.mesh.visible ? this.panelKey : '';
  }
}
