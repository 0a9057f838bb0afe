/**
 * WebGL context loss: the GPU reset or the browser reclaimed the context. The page says so,
 * stops drawing, and carries on when the browser restores it (three.js re-uploads geometry and
 * textures; the simulation's state is kept).
 */
import { showFatal, toast } from '../ui/messages';

export function watchContextLoss(canvas: HTMLCanvasElement, on: { lost(): void; restored(): void }): void {
  canvas.addEventListener('webglcontextlost', (e) => {
    e.preventDefault(); // allows the browser to restore the context
    on.lost();
    showFatal('The graphics context was lost', 'The GPU reset or the browser reclaimed it. Chahan will continue when it comes back; if it does not, reload the page.', [{ label: 'Reload', run: () => location.reload() }]);
  });
  canvas.addEventListener('webglcontextrestored', () => {
    on.restored();
    document.getElementById('fatal')?.remove();
    toast('Graphics restored.');
  });
}
