/**
 * What the fried-rice lesson (issue 21) reads of the primary world, once a frame: the heat
 * report, the volumes, the egg's and the scallion's volume and Lacey index in the pan and on
 * the plate, and the plate's rice by browning bin for the score card.
 */
import { Body, HeatField, type ChahanModule, type ChahanSim } from '../wasm/chahan';
import { readHeat } from '../heat/report';
import { browningHistogram, type FriedRiceSnapshot } from '../study/fried-rice';

/** The lesson's snapshot of `sim` (an ingredient never registered reads 0 m³ and a NaN index). */
export function friedRiceSnapshot(sim: ChahanSim, module: ChahanModule): FriedRiceSnapshot {
  const egg = module.ingredientKind('egg');
  const scallion = module.ingredientKind('scallion');
  const vol = (k: number) => (sim.ingredientField(k) >= 0 ? sim.ingredientVolume(k, 3) : 0);
  const lacey = (k: number, b: Body) => (sim.ingredientField(k) >= 0 ? sim.ingredientLacey(k, b) : Number.NaN);
  return {
    timeS: sim.time(),
    heat: readHeat(sim.heatReport()),
    volumes: sim.volumes(),
    eggM3: vol(egg),
    scallionM3: vol(scallion),
    eggLacey: lacey(egg, Body.Pan),
    scallionLacey: lacey(scallion, Body.Pan),
    eggLaceyPlate: lacey(egg, Body.Plate),
    scallionLaceyPlate: lacey(scallion, Body.Plate),
  };
}

/** The plate's rice by browning bin, from its browning content per point ([] with heat off). */
export function plateBrowning(sim: ChahanSim): number[] {
  const heat = readHeat(sim.heatReport());
  const browning = sim.heatField(HeatField.Browning);
  if (!heat || browning < 0) return [];
  const content = sim.fieldContent(Body.Plate, browning);
  const height = sim.body(Body.Plate).height;
  return browningHistogram(content, height, heat.goldenIndex, heat.burntIndex);
}
