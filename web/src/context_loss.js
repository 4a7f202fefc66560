// WebGL context loss and restore (the seed's "each recorded for context-restore replay"): the
// renderer's GPU objects are all made from the parsed scene it keeps, so on
// webglcontextrestored it rebuilds programs, buffers and textures from that record and the next
// frame is the same frame. preventDefault on webglcontextlost is what allows the restore.

/**
 * @param {HTMLCanvasElement} canvas the canvas of the renderer's context
 * @param {() => import('./renderer.js').Renderer} getRenderer
 * @param {{onLost?: () => void, onRestored?: () => void}} hooks e.g. redraw after the restore
 * @returns {() => void} removes the listeners
 */
export function handleContextLoss(canvas, getRenderer, hooks = {}) {
  const lost = (event) => {
    event.preventDefault();
    hooks.onLost?.();
  };
  const restored = () => {
    getRenderer()?.restore();
    hooks.onRestored?.();
  };
  canvas.addEventListener('webglcontextlost', lost);
  canvas.addEventListener('webglcontextrestored', restored);
  return () => {
    canvas.removeEventListener('webglcontextlost', lost);
    canvas.removeEventListener('webglcontextrestored', restored);
  };
}
