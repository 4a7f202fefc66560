// The depth + normal prepass behind vpreview --debug depth|normals (runtime/src/prepass.cpp): the
// stream's opaque and masked draws into two RGBA8 targets, the world normal (* 0.5 + 0.5, facing
// the viewer) and the view depth / far packed in four 8-bit channels
// (runtime/shaders/prepass.frag.glsl); one of them is read back, the depth unpacked to grey.
import {checkComplete, checkGl, GEOMETRY_BITS} from './gpu_scene.js';


export class Prepass {
  constructor(gl) {
    this.gl = gl;
    this.clear();
  }

  /**
   * Draws the stream's opaque and masked submeshes. `view` {viewProjection, eye, forward, far};
   * `draw(program, submesh)` sets the submesh's morph, default attributes and stream decode and draws.
   */
  render(stream, mesh, w, h, view, programs, draw) {
    const gl = this.gl;
    if (!this.fbo) {
      this.fbo = gl.createFramebuffer();
      this.normal = gl.createRenderbuffer();
      this.depthColor = gl.createRenderbuffer();
      this.depth = gl.createRenderbuffer();
    }
    gl.bindFramebuffer(gl.FRAMEBUFFER, this.fbo);
    if (w !== this.w || h !== this.h) {
      for (const [rb, format] of [[this.normal, gl.RGBA8], [this.depthColor, gl.RGBA8], [this.depth, gl.DEPTH_COMPONENT24]]) {
        gl.bindRenderbuffer(gl.RENDERBUFFER, rb);
        gl.renderbufferStorage(gl.RENDERBUFFER, format, w, h);
      }
      gl.framebufferRenderbuffer(gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT0, gl.RENDERBUFFER, this.normal);
      gl.framebufferRenderbuffer(gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT1, gl.RENDERBUFFER, this.depthColor);
      gl.framebufferRenderbuffer(gl.FRAMEBUFFER, gl.DEPTH_ATTACHMENT, gl.RENDERBUFFER, this.depth);
      checkComplete(gl, 'prepass');
      this.w = w;
      this.h = h;
    }
    gl.drawBuffers([gl.COLOR_ATTACHMENT0, gl.COLOR_ATTACHMENT1]);
    gl.viewport(0, 0, w, h);
    gl.depthMask(true);
    gl.clearBufferfv(gl.COLOR, 0, [0, 0, 0, 1]);
    gl.clearBufferfv(gl.COLOR, 1, [1, 1, 1, 1]);
    gl.clear(gl.DEPTH_BUFFER_BIT);
    gl.enable(gl.DEPTH_TEST);
    gl.depthFunc(gl.LEQUAL);
    gl.disable(gl.BLEND);
    gl.disable(gl.CULL_FACE);
    for (const c of stream.commands) {
      if (c.op !== 'DRAW_PBR' && c.op !== 'DRAW_PBR_INSTANCED') continue;
      const sub = mesh.submeshes[c.submesh];
      if (mesh.materials[sub.material].alphaMode === 2) continue;
      const p = programs.get('prepass', sub.variantBits & GEOMETRY_BITS);
      gl.useProgram(p.id);
      gl.uniformMatrix4fv(p.uniform('u_view_proj'), false, view.viewProjection);
      gl.uniform3fv(p.uniform('u_camera_pos'), view.eye);
      gl.uniform3fv(p.uniform('u_view_forward'), view.forward);
      gl.uniform1f(p.uniform('u_far'), view.far);
      gl.uniform1i(p.uniform('u_has_normals'), sub.attributes[1] ? 1 : 0);
      draw(p, c.submesh);
    }
    checkGl(gl, 'prepass');
  }

  /** Makes the depth (or normal) target the one readPixels reads. */
  select(depth) {
    const gl = this.gl;
    gl.bindFramebuffer(gl.FRAMEBUFFER, this.fbo);
    gl.readBuffer(depth ? gl.COLOR_ATTACHMENT1 : gl.COLOR_ATTACHMENT0);
  }

  /** Forgets the GL objects (after a context loss they belong to the dead context). */
  clear() {
    this.fbo = this.normal = this.depthColor = this.depth = null;
    this.w = this.h = 0;
  }
}

/** The packed depth to grey, in place (prepass.cpp's unpack_depth_image, in double). */
export function unpackDepthImage(rgba) {
  for (let i = 0; i + 3 < rgba.length; i += 4) {
    const v = rgba[i] / 255 + rgba[i + 1] / 65025 + rgba[i + 2] / 16581375 + rgba[i + 3] / 4228250625;
    // lround: half away from zero; v >= 0 after the clamp.
    rgba[i] = rgba[i + 1] = rgba[i + 2] = Math.round(Math.min(Math.max(v, 0), 1) * 255);
    rgba[i + 3] = 255;
  }
  return rgba;
}
