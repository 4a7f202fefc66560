// The shadow atlases (runtime/src/shadow_atlases.cpp): one DEPTH_COMPONENT24 texture of square
// tiles holding the sun's cascades, then one tile per other casting directional, spot or rect
// light, and the point lights' RGBA8 distance atlas (3 columns of 512^2 tiles, caster c's face f
// in tile 6 c + f, each texel the packed distance / far: runtime/shaders/point_distance.frag.glsl),
// both laid out by shadow_plan.js. Each pass draws only its visible nodes' opaque and masked
// submeshes, and `bind` sets the PBR program's lookup uniforms exactly as the C++ runtime does.
import {checkComplete, checkGl, GEOMETRY_BITS, setSampling} from './gpu_scene.js';
import {cross, multiply, normalize} from './math.js';
import {CUBE_FACES, MAX_CASCADES, MAX_POINT_CASTERS, POINT_TILE_SIZE} from './shadow_plan.js';

const f = Math.fround;
export const MAX_DEPTH_TILES = MAX_CASCADES + 4 + 1;  // cascades, punctual slots, rect

// Clip space [-1, 1] to [0, 1], then into tile (col, row) of a cols x cols atlas.
function tileMatrix(viewProjection, tile, cols) {
  const inv = f(1 / cols), col = tile % cols, row = Math.floor(tile / cols);
  const bias = new Float32Array([0.5, 0, 0, 0, 0, 0.5, 0, 0, 0, 0, 0.5, 0, 0.5, 0.5, 0.5, 1]);
  const place = new Float32Array([inv, 0, 0, 0, 0, inv, 0, 0, 0, 0, 1, 0, f(col * inv), f(row * inv), 0, 1]);
  return multiply(place, multiply(bias, viewProjection));
}

export class DepthAtlas {
  constructor(gl) {
    this.gl = gl;
    this.fbo = null;
    this.tex = null;
    this.side = 0;
    this.draws = 0;
    this.pointFbo = null;
    this.pointTex = null;
    this.pointDepth = null;
    this.pointHeight = 0;
  }

  target(side) {
    const gl = this.gl;
    if (this.fbo && this.side === side) {
      gl.bindFramebuffer(gl.FRAMEBUFFER, this.fbo);
      return;
    }
    if (!this.fbo) {
      this.fbo = gl.createFramebuffer();
      this.tex = gl.createTexture();
    }
    gl.bindTexture(gl.TEXTURE_2D, this.tex);
    gl.texImage2D(gl.TEXTURE_2D, 0, gl.DEPTH_COMPONENT24, side, side, 0, gl.DEPTH_COMPONENT, gl.UNSIGNED_INT, null);
    setSampling(gl, gl.TEXTURE_2D, gl.LINEAR, gl.LINEAR, gl.CLAMP_TO_EDGE, gl.CLAMP_TO_EDGE);
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_COMPARE_MODE, gl.COMPARE_REF_TO_TEXTURE);
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_COMPARE_FUNC, gl.LEQUAL);
    gl.bindFramebuffer(gl.FRAMEBUFFER, this.fbo);
    gl.framebufferTexture2D(gl.FRAMEBUFFER, gl.DEPTH_ATTACHMENT, gl.TEXTURE_2D, this.tex, 0);
    gl.drawBuffers([gl.NONE]);
    gl.readBuffer(gl.NONE);
    checkComplete(gl, 'shadow depth atlas');
    this.side = side;
  }

  pointTarget(casters) {
    const gl = this.gl, width = 3 * POINT_TILE_SIZE, height = 2 * POINT_TILE_SIZE * casters;
    if (this.pointFbo && this.pointHeight === height) {
      gl.bindFramebuffer(gl.FRAMEBUFFER, this.pointFbo);
      return;
    }
    if (!this.pointFbo) {
      this.pointFbo = gl.createFramebuffer();
      this.pointTex = gl.createTexture();
      this.pointDepth = gl.createRenderbuffer();
    }
    gl.bindTexture(gl.TEXTURE_2D, this.pointTex);
    gl.texImage2D(gl.TEXTURE_2D, 0, gl.RGBA8, width, height, 0, gl.RGBA, gl.UNSIGNED_BYTE, null);
    // Packed distances must not be filtered: nearest, PCF in the shader.
    setSampling(gl, gl.TEXTURE_2D, gl.NEAREST, gl.NEAREST, gl.CLAMP_TO_EDGE, gl.CLAMP_TO_EDGE);
    gl.bindRenderbuffer(gl.RENDERBUFFER, this.pointDepth);
    gl.renderbufferStorage(gl.RENDERBUFFER, gl.DEPTH_COMPONENT24, width, height);
    gl.bindFramebuffer(gl.FRAMEBUFFER, this.pointFbo);
    gl.framebufferTexture2D(gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT0, gl.TEXTURE_2D, this.pointTex, 0);
    gl.framebufferRenderbuffer(gl.FRAMEBUFFER, gl.DEPTH_ATTACHMENT, gl.RENDERBUFFER, this.pointDepth);
    gl.drawBuffers([gl.COLOR_ATTACHMENT0]);
    checkComplete(gl, 'point shadow atlas');
    this.pointHeight = height;
  }

  /**
   * Renders every depth pass of the plan into its tile. `draw(program, submesh)` sets the
   * submesh's morph and default attributes and draws it; `programs.get('shadow', bits)` compiles.
   */
  render(plan, mesh, programs, draw) {
    const gl = this.gl;
    this.draws = 0;
    if (plan.passes.length === 0) return;
    gl.enable(gl.DEPTH_TEST);
    gl.depthFunc(gl.LEQUAL);
    gl.depthMask(true);
    gl.disable(gl.BLEND);
    gl.disable(gl.CULL_FACE);
    gl.disable(gl.SCISSOR_TEST);
    if (plan.depthTiles > 0) {
      this.target(plan.depthColumns * plan.depthTileSize);
      gl.clear(gl.DEPTH_BUFFER_BIT);
    }
    if (plan.pointCasters > 0) {
      this.pointTarget(plan.pointCasters);
      gl.clearColor(1, 1, 1, 1);  // unpacks to >= 1: nothing closer than the far distance
      gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT);
    }
    const size = plan.depthTileSize, cols = plan.depthColumns;
    for (const pass of plan.passes) {
      const point = pass.kind === 'point';
      if (point) {
        gl.bindFramebuffer(gl.FRAMEBUFFER, this.pointFbo);
        gl.viewport((pass.tile % 3) * POINT_TILE_SIZE, Math.floor(pass.tile / 3) * POINT_TILE_SIZE, POINT_TILE_SIZE, POINT_TILE_SIZE);
        gl.disable(gl.POLYGON_OFFSET_FILL);
      } else {
        gl.bindFramebuffer(gl.FRAMEBUFFER, this.fbo);
        gl.viewport((pass.tile % cols) * size, Math.floor(pass.tile / cols) * size, size, size);
        gl.enable(gl.POLYGON_OFFSET_FILL);
        gl.polygonOffset(1.5, 2.0);
      }
      mesh.submeshes.forEach((s, i) => {
        if (mesh.materials[s.material].alphaMode === 2) return;
        if (s.node >= pass.visible.length || !pass.visible[s.node]) return;
        const p = programs.get(point ? 'point_distance' : 'shadow', s.variantBits & GEOMETRY_BITS);
        gl.useProgram(p.id);
        gl.uniformMatrix4fv(p.uniform('u_view_proj'), false, pass.viewProjection);
        if (point) gl.uniform4f(p.uniform('u_point_light'), pass.eye[0], pass.eye[1], pass.eye[2], pass.far);
        draw(p, i);
        ++this.draws;
      });
    }
    gl.disable(gl.POLYGON_OFFSET_FILL);
    checkGl(gl, 'shadow passes');
  }

  /**
   * Binds the depth atlas to `unit` and the point atlas to `pointUnit` and sets a PBR program's
   * lookup uniforms; `forward` is the camera's view direction.
   */
  bind(p, plan, forward, unit, pointUnit) {
    this.bindPoint(p, plan, pointUnit);
    const gl = this.gl;
    if (plan.depthTiles === 0) return;
    const matrices = new Float32Array(16 * MAX_DEPTH_TILES), rects = new Float32Array(4 * MAX_DEPTH_TILES);
    const bias = new Float32Array(2 * MAX_DEPTH_TILES), cascadeFar = new Float32Array(MAX_CASCADES);
    const cols = plan.depthColumns, inv = f(1 / cols);
    for (const pass of plan.passes) {
      if (pass.kind === 'point' || pass.tile >= MAX_DEPTH_TILES) continue;
      const t = pass.tile, col = t % cols, row = Math.floor(t / cols);
      matrices.set(tileMatrix(pass.viewProjection, t, cols), 16 * t);
      rects.set([f(col * inv), f(row * inv), f((col + 1) * inv), f((row + 1) * inv)], 4 * t);
      if (pass.kind === 'directional') {
        // Orthographic: a quarter texel along the normal, 1.2 texels of depth.
        bias[2 * t] = f(f(0.25) * pass.texelWorld);
        bias[2 * t + 1] = f(f(f(1.2) * pass.texelWorld) / f(pass.far - pass.near));
      } else {
        // Perspective (spot, rect): 1 cm along the normal, 0.0005 of window depth.
        bias[2 * t] = 0.01;
        bias[2 * t + 1] = 0.0005;
      }
      if (pass.cascade >= 0) cascadeFar[pass.cascade] = pass.splitFar;
    }
    gl.activeTexture(gl.TEXTURE0 + unit);
    gl.bindTexture(gl.TEXTURE_2D, this.tex);
    gl.uniform1i(p.uniform('u_shadow_atlas'), unit);
    gl.uniformMatrix4fv(p.uniform('u_tile_matrix'), false, matrices);
    gl.uniform4fv(p.uniform('u_tile_rect'), rects);
    gl.uniform2fv(p.uniform('u_tile_bias'), bias);
    gl.uniform1f(p.uniform('u_atlas_texel'), 1 / this.side);
    gl.uniform1i(p.uniform('u_sun_cascades'), plan.sunCascades);
    gl.uniform1fv(p.uniform('u_cascade_far'), cascadeFar);
    gl.uniform3fv(p.uniform('u_view_forward'), forward);
    gl.uniform1iv(p.uniform('u_slot_tile'), new Int32Array(plan.slotTile));
    gl.uniform1i(p.uniform('u_rect_tile'), plan.rectTile);
  }

  bindPoint(p, plan, unit) {
    const gl = this.gl;
    if (plan.pointCasters === 0) return;
    const lights = new Float32Array(4 * MAX_POINT_CASTERS), right = new Float32Array(18), up = new Float32Array(18);
    for (const pass of plan.passes) {
      if (pass.kind !== 'point') continue;
      lights.set([...pass.eye, pass.far], 4 * Math.floor(pass.tile / 6));
    }
    CUBE_FACES.forEach((cf, face) => {
      // look_at's side and up vectors, so the lookup inverts exactly what the pass drew.
      const side = normalize(cross(cf.forward, cf.up));
      right.set(side, 3 * face);
      up.set(cross(side, cf.forward), 3 * face);
    });
    gl.activeTexture(gl.TEXTURE0 + unit);
    gl.bindTexture(gl.TEXTURE_2D, this.pointTex);
    gl.uniform1i(p.uniform('u_point_atlas'), unit);
    gl.uniform4fv(p.uniform('u_point_light'), lights);
    gl.uniform3fv(p.uniform('u_face_right'), right);
    gl.uniform3fv(p.uniform('u_face_up'), up);
    gl.uniform1iv(p.uniform('u_slot_point'), new Int32Array(plan.slotPoint));
  }

  /** Forgets the GL objects (after a context loss they belong to the dead context). */
  clear() {
    this.fbo = null;
    this.tex = null;
    this.side = 0;
    this.pointFbo = null;
    this.pointTex = null;
    this.pointDepth = null;
    this.pointHeight = 0;
  }
}
