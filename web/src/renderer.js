// Replays a draw-command stream on WebGL2 with the runtime's programs, pass for pass as
// runtime/src/renderer.cpp: the shadow plan's depth passes into one atlas (shadow_atlas.js; 3x3
// PCF in the shader), the environment background, then the stream into an SRGB8_ALPHA8 target that is read
// back top row first. The GL state each draw needs is set by its command, never left over.
import {buildStream} from './draw_stream.js';
import {frameView} from './frame.js';
import {imageBitmapDecoder} from './decoders.js';
import {checkGl, decodeTextures, GEOMETRY_BITS, uploadScene} from './gpu_scene.js';
import {hasAreaLight} from './lights.js';
import {invert, normalize, sub} from './math.js';
import {activeInfluences} from './morph.js';
import {Prepass, unpackDepthImage} from './prepass.js';
import {ProgramCache} from './programs.js';
import {DepthAtlas} from './shadow_atlas.js';
import {lightSlots} from './shadow_plan.js';
import {STREAM_FORMAT} from './vmesh_geometry.js';

const UNIT = {
  base: 0,
  mr: 1,
  normal: 2,
  emissive: 3,
  occlusion: 4,
  env: 5,
  dfg: 6,
  shadow: 7,
  ltc1: 8,
  ltc2: 9,
  morph: 10,
  pointShadow: 11
};
const f = Math.fround;

export class Renderer {
  /**
   * @param {WebGL2RenderingContext} gl
   * @param {{mesh: object, environment: object, ltc: object | null}} scene kept as the record the
   *   GPU copy is rebuilt from after a context loss
   * @param {import('./shaders.js').ShaderTexts} shaders
   */
  static async create(gl, scene, shaders) {
    const r = new Renderer(gl, scene, shaders);
    const t0 = performance.now();
    r.decoded = await decodeTextures(scene.mesh, imageBitmapDecoder(gl));
    r.timings.decodeMs = performance.now() - t0;
    r.upload();
    return r;
  }

  constructor(gl, scene, shaders) {
    this.gl = gl;
    this.scene = scene;
    this.programs = new ProgramCache(gl, shaders);
    this.timings = {decodeMs: 0, uploadMs: 0};
    this.target = null;
    this.shadowAtlas = new DepthAtlas(gl);
    this.prepass = new Prepass(gl);
    this.restores = 0;
  }

  /** (Re)creates every GPU resource from the recorded scene. */
  upload() {
    const t0 = performance.now();
    this.gpu = uploadScene(this.gl, this.scene, this.decoded);
    this.gl.finish();
    this.timings.uploadMs = performance.now() - t0;
  }

  /** After webglcontextrestored: the old objects died with the context; rebuild from the record. */
  restore() {
    this.programs.clear();
    this.target = null;
    this.shadowAtlas.clear();
    this.prepass.clear();
    this.upload();
    ++this.restores;
  }

  stream(frame) {
    const view = frameView(frame);
    return buildStream({
      mesh: this.scene.mesh,
      viewProjection: view.viewProjection,
      eye: view.eye,
      lights: frame.lights,
      iblLevels: this.gpu.envLevels,
      camera: frame.camera,
      aspect: frame.aspect,
      shadowTileSize: frame.shadowMapSize,
      maxCascades: frame.maxCascades ?? 4,
      fog: !!frame.fog,
      cull: frame.cull
    });
  }

  renderTarget(w, h, format) {
    const gl = this.gl;
    const t = this.target;
    if (t && t.w === w && t.h === h && t.format === format) {
      gl.bindFramebuffer(gl.FRAMEBUFFER, t.fbo);
      return;
    }
    const n = t ?? {fbo: gl.createFramebuffer(), color: gl.createRenderbuffer(), depth: gl.createRenderbuffer()};
    gl.bindRenderbuffer(gl.RENDERBUFFER, n.color);
    gl.renderbufferStorage(gl.RENDERBUFFER, format, w, h);
    gl.bindRenderbuffer(gl.RENDERBUFFER, n.depth);
    gl.renderbufferStorage(gl.RENDERBUFFER, gl.DEPTH_COMPONENT24, w, h);
    gl.bindFramebuffer(gl.FRAMEBUFFER, n.fbo);
    gl.framebufferRenderbuffer(gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT0, gl.RENDERBUFFER, n.color);
    gl.framebufferRenderbuffer(gl.FRAMEBUFFER, gl.DEPTH_ATTACHMENT, gl.RENDERBUFFER, n.depth);
    if (gl.checkFramebufferStatus(gl.FRAMEBUFFER) !== gl.FRAMEBUFFER_COMPLETE)
      throw Object.assign(new Error('the colour framebuffer is incomplete'), {code: 'GlError'});
    this.target = Object.assign(n, {w, h, format});
  }

  /** The frame-sized target of `format`, cleared to black with alpha `alpha`, blending off. */
  beginPass(frame, format, alpha) {
    const gl = this.gl;
    this.renderTarget(frame.width, frame.height, format);
    gl.viewport(0, 0, frame.width, frame.height);
    gl.clearColor(0, 0, 0, alpha);
    gl.depthMask(true);
    gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT);
    gl.disable(gl.BLEND);
  }

  setMorph(p, s, frame) {
    if (!(s.variantBits & 16)) return;
    const gl = this.gl;
    const active = activeInfluences(this.scene.mesh, s, frame.morphWeights);
    const targets = new Int32Array(8), weights = new Float32Array(8);
    const steps = new Float32Array(24).fill(1);  // the raw encodings' texels are the deltas: steps of 1
    const atlas = this.scene.mesh.morph;
    active.forEach((a, k) => {
      targets[k] = a.target;
      weights[k] = a.weight;
      // The coded atlas holds codes: the step of each delta kind of the influence's record.
      if (atlas.encoding === 3) steps.set(atlas.steps[s.morphFirstTarget + a.target], 3 * k);
    });
    gl.uniform1i(p.uniform('u_morph_count'), active.length);
    gl.uniform1iv(p.uniform('u_morph_target'), targets);
    gl.uniform1fv(p.uniform('u_morph_weight'), weights);
    gl.uniform3fv(p.uniform('u_morph_step'), steps);
    gl.uniform1i(p.uniform('u_morph_encoding'), this.gpu.morphEncoding);
    gl.uniform1i(p.uniform('u_morph_base'), s.morphBaseTexel);
    gl.uniform1i(p.uniform('u_morph_tpv'), s.morphTexelsPerVertex);
    gl.uniform1i(p.uniform('u_vertex_count'), s.vertexCount);
    gl.uniform1i(p.uniform('u_morph_atlas'), UNIT.morph);
    gl.activeTexture(gl.TEXTURE0 + UNIT.morph);
    gl.bindTexture(gl.TEXTURE_2D, this.gpu.morphAtlas);
  }

  setDefaultAttributes(s) {
    // Absent streams read the generic attribute value instead.
    const gl = this.gl;
    if (!s.attributes[5]) gl.vertexAttrib4f(5, 1, 1, 1, 1);
    if (!s.attributes[3]) gl.vertexAttrib4f(3, 0, 0, 0, 1);
    if (!s.attributes[4]) gl.vertexAttrib4f(4, 0, 0, 0, 1);
    if (!s.attributes[1]) gl.vertexAttrib4f(1, 0, 0, 1, 0);
  }

  // The vertex stage's decode of compact streams (renderer.cpp's set_stream_decode): the
  // submesh's position and uv transforms and whether its normals and tangents are octahedral;
  // identity values for float32 streams.
  setStreamDecode(p, s) {
    const gl = this.gl, g = s.geometry;
    gl.uniform4f(p.uniform('u_position_decode'), g.positionOffset[0], g.positionOffset[1], g.positionOffset[2], g.positionScale);
    gl.uniform4fv(p.uniform('u_uv_decode'), [...g.uvTransforms[0], ...g.uvTransforms[1]]);
    const oct = (a) => (g.formats[a] === STREAM_FORMAT.oct8 || g.formats[a] === STREAM_FORMAT.oct16 ? 1 : 0);
    gl.uniform1i(p.uniform('u_oct_normal'), oct(1));
    gl.uniform1i(p.uniform('u_oct_tangent'), oct(2));
  }

  drawElements(c) {
    const gl = this.gl, g = this.gpu.submeshes[c.submesh];
    gl.bindVertexArray(g.vao);
    if (c.op === 'DRAW_PBR_INSTANCED')
      gl.drawElementsInstanced(gl.TRIANGLES, c.indexCount, g.indexType, 0, c.instanceCount);
    else
      gl.drawElements(gl.TRIANGLES, c.indexCount, g.indexType, 0);
    ++this.stats.draws;
  }

  // A material map through its record's sampler object (shared data: the owner's texture); the
  // white texture through its own parameters (renderer.cpp's bind_map). Units 0..4 hold maps only.
  bindMap(p, name, unit, texture) {
    const gl = this.gl;
    gl.activeTexture(gl.TEXTURE0 + unit);
    gl.bindTexture(gl.TEXTURE_2D, texture >= 0 ? this.gpu.textures[texture] : this.gpu.white);
    gl.bindSampler(unit, texture >= 0 ? this.gpu.samplers[texture] : null);
    gl.uniform1i(p.uniform(name), unit);
  }

  setMaterial(p, s) {
    const gl = this.gl, m = this.scene.mesh.materials[s.material];
    this.bindMap(p, 'u_base_map', UNIT.base, s.textures[0]);
    this.bindMap(p, 'u_mr_map', UNIT.mr, s.textures[1]);
    this.bindMap(p, 'u_occlusion_map', UNIT.occlusion, s.textures[4]);
    if (s.variantBits & 2) {
      this.bindMap(p, 'u_normal_map', UNIT.normal, s.textures[2]);
      gl.uniform1f(p.uniform('u_normal_scale'), m.normalScale);
    }
    if (s.variantBits & 4) this.bindMap(p, 'u_emissive_map', UNIT.emissive, s.textures[3]);
    const es = m.emissiveStrength;
    gl.uniform3f(p.uniform('u_emissive'), f(m.emissiveFactor[0] * es), f(m.emissiveFactor[1] * es), f(m.emissiveFactor[2] * es));
    gl.uniform4fv(p.uniform('u_base_factor'), m.baseColorFactor);
    gl.uniform2f(p.uniform('u_metal_rough'), m.metallicFactor, m.roughnessFactor);
    gl.uniform1f(p.uniform('u_occlusion_strength'), s.textures[4] >= 0 ? m.occlusionStrength : 0);
    gl.uniform1f(p.uniform('u_alpha_cutoff'), m.alphaCutoff);
    gl.uniform1i(p.uniform('u_alpha_mode'), m.alphaMode);
    gl.uniform1i(p.uniform('u_has_normals'), s.attributes[1] ? 1 : 0);
    gl.uniformMatrix3x2fv(p.uniform('u_uv_matrix'), false, m.slots.flatMap((slot) => slot.matrix));
    gl.uniform1iv(p.uniform('u_uv_set'), m.slots.map((slot) => slot.texcoord));
    // Single-sided meshes cull back faces, except instanced draws, whose mirrored instances wind
    // clockwise (the shader flips facing by the matrix's determinant).
    if (m.doubleSided || s.variantBits & 8)
      gl.disable(gl.CULL_FACE);
    else
      gl.enable(gl.CULL_FACE);
    if (m.alphaMode === 2) {
      gl.enable(gl.BLEND);
      gl.blendFuncSeparate(gl.SRC_ALPHA, gl.ONE_MINUS_SRC_ALPHA, gl.ONE, gl.ONE_MINUS_SRC_ALPHA);
      gl.depthMask(false);
    } else {
      gl.disable(gl.BLEND);
      gl.depthMask(true);
    }
  }

  /** The sun, the rect light and the punctual slots (shadow_plan.js's lightSlots), as renderer.cpp's set_lights. */
  setLights(p, lights) {
    const gl = this.gl, slots = lightSlots(lights);
    const colorOf = (l) => l.color.map((v) => f(v * l.intensity));
    if (slots.sun >= 0) {
      const l = lights[slots.sun];
      gl.uniform3fv(p.uniform('u_sun_dir'), l.direction);
      gl.uniform3fv(p.uniform('u_sun_color'), colorOf(l));
    }
    if (slots.rect >= 0) {
      const l = lights[slots.rect];
      gl.uniform3fv(p.uniform('u_rect_pos'), l.position);
      gl.uniform3fv(p.uniform('u_rect_ex'), l.ex);
      gl.uniform3fv(p.uniform('u_rect_ey'), l.ey);
      gl.uniform3fv(p.uniform('u_rect_color'), colorOf(l));
    }
    const pos = new Float32Array(16), color = new Float32Array(16), dir = new Float32Array(12), cone = new Float32Array(8);
    const DEG = f(f(3.14159265) / 180);
    slots.punctual.forEach((li, k) => {
      const l = lights[li];
      pos.set([...l.position, l.range], 4 * k);
      color.set([...colorOf(l), l.kind === 'point' ? 0 : l.kind === 'spot' ? 1 : 2], 4 * k);
      dir.set(l.direction, 3 * k);
      cone.set([Math.cos(f(l.innerDeg * DEG)), Math.cos(f(l.outerDeg * DEG))], 2 * k);
    });
    gl.uniform1i(p.uniform('u_has_sun'), slots.sun >= 0 ? 1 : 0);
    gl.uniform1i(p.uniform('u_light_count'), slots.punctual.length);
    gl.uniform4fv(p.uniform('u_light_pos'), pos);
    gl.uniform4fv(p.uniform('u_light_color'), color);
    gl.uniform3fv(p.uniform('u_light_dir'), dir);
    gl.uniform2fv(p.uniform('u_light_cone'), cone);
  }

  bindIbl(p, stream, forward) {
    const gl = this.gl, gpu = this.gpu, env = this.scene.environment;
    gl.activeTexture(gl.TEXTURE0 + UNIT.env);
    gl.bindTexture(gl.TEXTURE_CUBE_MAP, gpu.envCube);
    gl.uniform1i(p.uniform('u_env'), UNIT.env);
    gl.uniform1f(p.uniform('u_env_max_lod'), gpu.envMaxLod);  // venv::max_lod
    gl.uniform1f(p.uniform('u_env_scale'), env.radianceScale);
    gl.uniform3fv(p.uniform('u_sh'), env.sh.flat());
    gl.activeTexture(gl.TEXTURE0 + UNIT.dfg);
    gl.bindTexture(gl.TEXTURE_2D, gpu.dfg);
    gl.uniform1i(p.uniform('u_dfg'), UNIT.dfg);
    if (stream.features.shadow || stream.features.pointShadow) this.shadowAtlas.bind(p, stream.shadows, forward, UNIT.shadow, UNIT.pointShadow);
    if (stream.features.areaLight) {
      gl.activeTexture(gl.TEXTURE0 + UNIT.ltc1);
      gl.bindTexture(gl.TEXTURE_2D, gpu.ltc1);
      gl.activeTexture(gl.TEXTURE0 + UNIT.ltc2);
      gl.bindTexture(gl.TEXTURE_2D, gpu.ltc2);
      gl.uniform1i(p.uniform('u_ltc1'), UNIT.ltc1);
      gl.uniform1i(p.uniform('u_ltc2'), UNIT.ltc2);
      gl.uniform1f(p.uniform('u_ltc_size'), gpu.ltcSize);
    }
  }

  /**
   * Renders one frame (frame.js's resolveFrame) and returns its pixels, top row first.
   * @returns {{rgba: Uint8Array, width: number, height: number, stream: object}}
   */
  render(frame) {
    const gl = this.gl;
    if (hasAreaLight(frame.lights) && !this.gpu.ltcSize)
      throw Object.assign(new Error('a rect light needs LTC tables (--ltc ltc.bin)'), {code: 'MissingLtc'});
    this.stats = {draws: 0, programs: 0};
    const s = this.stream(frame);
    const {viewProjection, eye} = frameView(frame);
    const forward = normalize(sub(frame.camera.target, eye));
    const draw = (p, i) => {
      const sub_ = this.scene.mesh.submeshes[i], node = this.scene.mesh.nodes[sub_.node];
      this.setMorph(p, sub_, frame);
      this.setDefaultAttributes(sub_);
      this.setStreamDecode(p, sub_);
      this.drawElements({
        op: node.instanceCount > 0 ? 'DRAW_PBR_INSTANCED' : 'DRAW_PBR',
        submesh: i,
        indexCount: sub_.indices.length,
        instanceCount: node.instanceCount
      });
    };
    if (frame.debug) {  // the prepass alone: no shadow is seen (renderer.cpp)
      const view = {viewProjection, eye, forward, far: frame.camera.far};
      this.prepass.render(s, this.scene.mesh, frame.width, frame.height, view, this.programs, draw);
      this.prepass.select(frame.debug === 'depth');
      const rgba = this.readBack(frame.width, frame.height);
      if (frame.debug === 'depth') unpackDepthImage(rgba);
      return {rgba, width: frame.width, height: frame.height, stream: s};
    }
    this.shadowAtlas.render(s.shadows, this.scene.mesh, this.programs, draw);
    this.stats.shadowPasses = s.shadows.passes.length;
    this.stats.shadowDraws = this.shadowAtlas.draws;
    this.stats.draws = 0;
    this.beginPass(frame, gl.SRGB8_ALPHA8, 1);
    if (frame.background) {
      const p = this.programs.get('background');
      gl.disable(gl.DEPTH_TEST);
      gl.disable(gl.CULL_FACE);
      gl.useProgram(p.id);
      gl.uniformMatrix4fv(p.uniform('u_inverse_view_proj'), false, invert(viewProjection));
      gl.activeTexture(gl.TEXTURE0 + UNIT.env);
      gl.bindTexture(gl.TEXTURE_CUBE_MAP, this.gpu.envCube);
      gl.uniform1i(p.uniform('u_env'), UNIT.env);
      gl.uniform1f(p.uniform('u_exposure'), f(frame.exposure * this.scene.environment.radianceScale));
      gl.uniform1i(p.uniform('u_tonemap'), frame.tonemap ? 1 : 0);
      gl.bindVertexArray(null);
      gl.drawArrays(gl.TRIANGLES, 0, 3);
    }
    gl.enable(gl.DEPTH_TEST);
    gl.depthFunc(gl.LEQUAL);
    let program = null;
    for (const c of s.commands) {
      if (c.op === 'SET_PIPELINE') {
        program = this.programs.get('pbr', c.variantBits, s.features);
        gl.useProgram(program.id);
        gl.uniformMatrix4fv(program.uniform('u_view_proj'), false, viewProjection);
        gl.uniform3fv(program.uniform('u_camera_pos'), eye);
        gl.uniform1f(program.uniform('u_exposure'), frame.exposure);
        gl.uniform1i(program.uniform('u_tonemap'), frame.tonemap ? 1 : 0);
        if (s.features.fog) {
          gl.uniform1i(program.uniform('u_fog_mode'), frame.fog.mode);
          gl.uniform3fv(program.uniform('u_fog_color'), frame.fog.color);
          gl.uniform3f(program.uniform('u_fog_params'), frame.fog.near, frame.fog.far, frame.fog.density);
        }
        ++this.stats.programs;
      } else if (c.op === 'SET_LIGHTS')
        this.setLights(program, s.lights);
      else if (c.op === 'BIND_IBL')
        this.bindIbl(program, s, forward);
      else {
        const sub_ = this.scene.mesh.submeshes[c.submesh];
        this.setMaterial(program, sub_);
        this.setMorph(program, sub_, frame);
        this.setDefaultAttributes(sub_);
        this.setStreamDecode(program, sub_);
        this.drawElements(c);
      }
    }
    gl.depthMask(true);
    gl.disable(gl.BLEND);
    checkGl(gl, 'main pass');
    return {rgba: this.readBack(frame.width, frame.height), width: frame.width, height: frame.height, stream: s};
  }

  readBack(w, h) {
    const gl = this.gl;
    const rows = new Uint8Array(w * h * 4), out = new Uint8Array(w * h * 4);
    gl.pixelStorei(gl.PACK_ALIGNMENT, 1);
    gl.readPixels(0, 0, w, h, gl.RGBA, gl.UNSIGNED_BYTE, rows);
    // GL's row 0 is the bottom; images are stored top first.
    for (let y = 0; y < h; ++y) out.set(rows.subarray((h - 1 - y) * w * 4, (h - y) * w * 4), y * w * 4);
    checkGl(gl, 'read back');
    return out;
  }

  /** The node under pixel (x, y) from the top left, or -1 (renderer.cpp's pick). */
  pick(frame, x, y) {
    const gl = this.gl;
    if (x >= frame.width || y >= frame.height) throw Object.assign(new Error('the pick pixel lies outside the frame'), {code: 'BadOption'});
    this.stats = {draws: 0, programs: 0};
    const s = this.stream(frame);
    const {viewProjection} = frameView(frame);
    this.beginPass(frame, gl.RGBA8, 0);
    gl.enable(gl.DEPTH_TEST);
    gl.disable(gl.CULL_FACE);
    for (const c of s.commands) {
      if (c.op !== 'DRAW_PBR' && c.op !== 'DRAW_PBR_INSTANCED') continue;
      const sub_ = this.scene.mesh.submeshes[c.submesh];
      const p = this.programs.get('pick', sub_.variantBits & GEOMETRY_BITS);
      gl.useProgram(p.id);
      gl.uniformMatrix4fv(p.uniform('u_view_proj'), false, viewProjection);
      gl.uniform1i(p.uniform('u_pick_id'), c.node + 1);
      this.setMorph(p, sub_, frame);
      this.setDefaultAttributes(sub_);
      this.setStreamDecode(p, sub_);
      this.drawElements(c);
    }
    const px = new Uint8Array(4);
    gl.pixelStorei(gl.PACK_ALIGNMENT, 1);
    gl.readPixels(x, frame.height - 1 - y, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, px);
    checkGl(gl, 'pick pass');
    return (px[0] | (px[1] << 8) | (px[2] << 16)) - 1;
  }
}
