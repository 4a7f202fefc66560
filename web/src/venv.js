// .venv reader (docs/formats/venv.md), the checks of formats/src/venv.cpp in the same order.
// 1.2 adds ENVX (min_face_size, level texel meaning, the DFGL table's geometry term); 1.0 and 1.1
// files read as footprint_mean texels with a Smith-Schlick table.
import {checkChunkRules, parseContainer} from './container.js';
import {fail} from './errors.js';
import {HALF_MAX, halfIsFinite} from './half.js';
import {alignedBytes} from './vmesh.js';

export const VENV_VERSION = {
  major: 1,
  minor: 2
};
/** ENVX enums (venv.md, "ENVX record"). */
export const LEVEL_TEXELS = {
  footprintMean: 0,
  centreValue: 1
};
export const DFG_GEOMETRY = {
  smithSchlick: 1,
  heightCorrelatedSmith: 2
};
const RULES =
    [['ENVH', true], ['ENVX', false], ['LVLS', true], ['SPEC', true], ['SHIR', true], ['DFGL', false]].map(([type, required]) => ({type, required}));
const MAX_FACE = 8192;
const maxLevels = (face) => {
  let n = 1;
  for (; face > 1; face >>>= 1) ++n;
  return n;
};

/**
 * @param {ArrayBuffer | Uint8Array} input
 * @returns {{faceSize: number, levels: {size: number, roughness: number, samples: number, texels: Uint16Array}[],
 *   sh: number[][], dfg: {size: number, texels: Uint16Array}, radianceScale: number, fast: boolean, minor: number,
 *   levelTexels: number, dfgGeometry: number}}
 */
export function readVenv(input) {
  const bytes = alignedBytes(input);
  const file = parseContainer(bytes, 'VENV', VENV_VERSION.major);
  checkChunkRules(file, RULES, VENV_VERSION.minor);
  const [envh, lvls, spec, shir, dfgl] = ['ENVH', 'LVLS', 'SPEC', 'SHIR', 'DFGL'].map(file.find);
  if (envh.size !== 64) fail('BadLayout', envh.offset, 'ENVH must be 64 bytes');
  const envx = file.find('ENVX');
  if (file.minor >= 2 && !envx) fail('MissingChunk', 8, 'required chunk ENVX is missing (a 1.2 file)');
  if (file.minor < 2 && envx) fail('BadLayout', envx.offset, 'ENVX in a 1.0 or 1.1 file');
  if (envx && envx.size !== 16) fail('BadLayout', envx.offset, 'ENVX must be 16 bytes');
  const h = envh.view, u = (o) => h.getUint32(o, true), f = (o) => h.getFloat32(o, true);
  const env = {
    faceSize: u(0),
    mapping: u(12),
    shConvention: u(16),
    shWindow: f(20),
    source: {
      width: u(24),
      height: u(28),
      nanCount: u(32),
      infCount: u(36),
      negativeCount: u(40),
      maxLuminance: f(44),
      meanLuminance: f(48),
      clampLuminance: f(52)
    },
    dfg: {size: u(56), texels: new Uint16Array(0)},
    minor: file.minor,
    levels: [],
    sh: [],
  };
  const levelCount = u(4), flags = u(8), scaleBits = u(60), scale = f(60);
  if (env.minor === 0 && scaleBits !== 0) fail('BadValue', envh.offset + 60, 'ENVH reserved field is not zero (a 1.0 file)');
  if (scaleBits !== 0 && scale === 1) fail('BadValue', envh.offset + 60, 'radiance scale 1 must be stored as 0');
  env.radianceScale = scaleBits === 0 ? 1 : scale;
  let storedMinFace = 0;
  if (envx) {
    storedMinFace = envx.view.getUint32(0, true);
    env.levelTexels = envx.view.getUint32(4, true);
    env.dfgGeometry = envx.view.getUint32(8, true);
    if (envx.view.getUint32(12, true) !== 0) fail('BadValue', envx.offset + 12, 'ENVX reserved field is not zero');
  } else {
    env.levelTexels = LEVEL_TEXELS.footprintMean;
    env.dfgGeometry = DFG_GEOMETRY.smithSchlick;
  }
  if ((flags & ~1) !== 0) fail('BadValue', envh.offset + 8, 'unknown ENVH flags');
  env.fast = (flags & 1) !== 0;
  if (env.faceSize === 0 || env.faceSize > MAX_FACE || levelCount === 0 || levelCount > maxLevels(env.faceSize))
    fail('BadValue', envh.offset, `face size ${env.faceSize} with ${levelCount} levels`);
  if (lvls.size !== levelCount * 16) fail('BadLayout', lvls.offset, 'LVLS does not hold one record per level');
  let specHalves = 0;
  for (let i = 0; i < levelCount; ++i) {
    const v = lvls.view, at = 16 * i;
    const level = {size: v.getUint32(at, true), roughness: v.getFloat32(at + 4, true), samples: v.getUint32(at + 8, true), texels: null};
    if (v.getUint32(at + 12, true) !== 0) fail('BadValue', lvls.offset + at + 12, 'level reserved field is not zero');
    if (level.size !== Math.max(1, env.faceSize >>> i)) fail('BadValue', lvls.offset + at, `level ${i} has size ${level.size}`);
    specHalves += 6 * level.size * level.size * 4;
    env.levels.push(level);
  }
  if (envx && storedMinFace !== minFaceSize(env))
    fail(
        'BadValue', envx.offset,
        `min_face_size ${storedMinFace} does not match the ${levelCount} levels of a ${env.faceSize}^2 chain (${minFaceSize(env)})`);
  if (spec.size !== specHalves * 2) fail('BadLayout', spec.offset, `SPEC is ${spec.size} bytes, the levels need ${specHalves * 2}`);
  let cursor = spec.offset;
  for (const level of env.levels) {
    const n = 6 * level.size * level.size * 4;
    level.texels = new Uint16Array(bytes.buffer, bytes.byteOffset + cursor, n);
    cursor += n * 2;
  }
  if (shir.size !== 108) fail('BadLayout', shir.offset, 'SHIR must be 108 bytes');
  for (let i = 0; i < 9; ++i) env.sh.push([0, 1, 2].map((c) => shir.view.getFloat32(12 * i + 4 * c, true)));
  if ((env.dfg.size === 0) !== !dfgl) fail('MissingChunk', envh.offset + 56, 'DFG size and the DFGL chunk disagree');
  if (dfgl) {
    if (env.dfg.size > 1024 || dfgl.size !== env.dfg.size * env.dfg.size * 4)
      fail('BadLayout', dfgl.offset, 'DFGL size does not match the DFG table size');
    env.dfg.texels = new Uint16Array(bytes.buffer, bytes.byteOffset + dfgl.offset, env.dfg.size * env.dfg.size * 2);
  }
  validateVenv(
      env,
      {header: envh.offset, extension: envx ? envx.offset : 0, levels: lvls.offset, spec: spec.offset, sh: shir.offset, dfg: dfgl ? dfgl.offset : 0});
  return env;
}

/** Face size of the roughest level (venv.cpp's min_face_size). */
export function minFaceSize(env) {
  if (env.levels.length === 0) return env.faceSize;
  const shift = env.levels.length - 1;
  return shift >= 32 ? 1 : Math.max(1, env.faceSize >>> shift);
}

/** The largest lod the shader samples, lod = roughness * maxLod (venv::max_lod; 0 for one level). */
export function maxLod(env) { return env.levels.length > 1 ? env.levels.length - 1 : 0; }

/**
 * Whether the runtime uploads the file's DFGL table (gl_scene.cpp): only a 1.2 table of the
 * height-correlated Smith term, the one formats/dfg.h defines; 1.0/1.1 tables are Smith-Schlick,
 * and the renderer integrates dfg.h's table instead, so a scene looks the same whichever file.
 */
export function usesStoredDfg(env) { return env.dfg.size > 0 && env.dfgGeometry === DFG_GEOMETRY.heightCorrelatedSmith; }

function validateVenv(env, at) {
  if (env.faceSize === 0 || env.faceSize > MAX_FACE) fail('BadValue', at.header, `face size ${env.faceSize} is outside 1..${MAX_FACE}`);
  if (env.mapping !== 1) fail('BadValue', at.header + 12, 'unknown roughness mapping');
  if (env.levelTexels !== LEVEL_TEXELS.footprintMean && env.levelTexels !== LEVEL_TEXELS.centreValue)
    fail('BadValue', at.extension + 4, 'unknown level texel meaning');
  if (env.dfgGeometry !== DFG_GEOMETRY.smithSchlick && env.dfgGeometry !== DFG_GEOMETRY.heightCorrelatedSmith)
    fail('BadValue', at.extension + 8, 'unknown DFG geometry term');
  if (env.shConvention !== 1) fail('BadValue', at.header + 16, 'unknown SH convention');
  if (!Number.isFinite(env.shWindow) || env.shWindow < 0) fail('BadValue', at.header + 20, 'SH window is negative or not finite');
  if (!(env.radianceScale > 0) || !Number.isFinite(Math.fround(env.radianceScale * HALF_MAX)))
    fail('BadValue', at.header + 60, `radiance scale ${env.radianceScale} is not positive, or 65504 times it is not a finite float`);
  const s = env.source;
  if (![s.maxLuminance, s.meanLuminance, s.clampLuminance].every((v) => Number.isFinite(v) && v >= 0))
    fail('BadValue', at.header + 44, 'source statistics are negative or not finite');
  const n = env.levels.length;
  if (n === 0 || n > maxLevels(env.faceSize)) fail('BadValue', at.header + 4, `${n} levels for face size ${env.faceSize}`);
  let texelAt = at.spec;
  env.levels.forEach((level, i) => {
    const rec = at.levels + 16 * i, who = `level ${i}`;
    if (level.size !== Math.max(1, env.faceSize >>> i))
      fail('BadValue', rec, `${who} has size ${level.size}, expected ${Math.max(1, env.faceSize >>> i)}`);
    const want = n === 1 ? 0 : Math.fround(i / (n - 1));
    if (!(Math.abs(Math.fround(level.roughness - want)) <= Math.fround(1e-6)))
      fail('BadValue', rec + 4, `${who} roughness ${level.roughness} does not follow the linear mapping (${want})`);
    const t = level.texels;
    for (let k = 0; k < t.length; ++k) {
      const h = t[k];
      // finite and non-negative (-0 allowed)
      if (!halfIsFinite(h) || h > 0x8000) fail('BadValue', texelAt + 2 * k, `${who} holds a negative, infinite or NaN texel`);
    }
    texelAt += t.length * 2;
  });
  env.sh.forEach((c, i) => {
    if (!c.every(Number.isFinite)) fail('BadValue', at.sh + 12 * i, `SH coefficient ${i} is not finite`);
  });
  if (env.dfg.size > 1024) fail('BadValue', at.header, 'DFG table size is larger than 1024');
  for (let k = 0; k < env.dfg.texels.length; ++k)
    if (!halfIsFinite(env.dfg.texels[k])) fail('BadValue', at.dfg + 2 * k, 'DFG table holds Inf or NaN');
}
