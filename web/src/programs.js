// Compiled programs by variant, with their uniform locations cached (runtime/src/gl_program.cpp).
import {programSource} from './shaders.js';

export class ProgramCache {
  constructor(gl, texts) {
    this.gl = gl;
    this.texts = texts;
    this.programs = new Map();
    this.compileMs = 0;
  }

  /** @returns {{id: WebGLProgram, uniform: (name: string) => WebGLUniformLocation | null}} */
  get(kind, bits = 0, features = {}) {
    const src = programSource(this.texts, kind, bits, features);
    let p = this.programs.get(src.key);
    if (!p) {
      const t0 = performance.now();
      p = this.build(src);
      this.compileMs += performance.now() - t0;
      this.programs.set(src.key, p);
    }
    return p;
  }

  build(src) {
    const gl = this.gl;
    const compile = (stage, text) => {
      const s = gl.createShader(stage);
      gl.shaderSource(s, text);
      gl.compileShader(s);
      if (!gl.getShaderParameter(s, gl.COMPILE_STATUS) && !gl.isContextLost()) {
        const log = gl.getShaderInfoLog(s);
        gl.deleteShader(s);
        throw Object.assign(new Error(`${stage === gl.VERTEX_SHADER ? 'vertex' : 'fragment'} shader: ${log}`), {code: 'ShaderCompile'});
      }
      return s;
    };
    const vs = compile(gl.VERTEX_SHADER, src.vertex), fs = compile(gl.FRAGMENT_SHADER, src.fragment);
    const id = gl.createProgram();
    gl.attachShader(id, vs);
    gl.attachShader(id, fs);
    gl.linkProgram(id);
    gl.deleteShader(vs);
    gl.deleteShader(fs);
    if (!gl.getProgramParameter(id, gl.LINK_STATUS) && !gl.isContextLost())
      throw Object.assign(new Error(gl.getProgramInfoLog(id)), {code: 'ShaderLink'});
    const locations = new Map();
    return {
      id,
      uniform: (name) => {
        if (!locations.has(name)) locations.set(name, gl.getUniformLocation(id, name));
        return locations.get(name);
      },
    };
  }

  /** Forgets every program (after a context loss they belong to the dead context). */
  clear() { this.programs.clear(); }
}
