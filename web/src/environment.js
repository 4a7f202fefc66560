// The environment a preview lights with when no .venv is given (runtime/src/scene.cpp's
// constant_environment): uniform radiance in every level of a small cube, its SH with only the
// constant band, no DFG table (the renderer integrates one, dfg.js).
import {floatToHalf} from './half.js';

export function constantEnvironment(radiance = 0.5, faceSize = 4) {
  let levels = 1;
  while (faceSize >>> levels > 0) ++levels;
  const value = floatToHalf(radiance), one = floatToHalf(1);
  const env = {
    faceSize,
    levels: [],
    sh: Array.from({length: 9}, () => [0, 0, 0]),
    dfg: {size: 0, texels: new Uint16Array(0)},
    radianceScale: 1,
    fromFile: false
  };
  for (let i = 0; i < levels; ++i) {
    const size = Math.max(1, faceSize >>> i);
    const texels = new Uint16Array(6 * size * size * 4);
    for (let t = 0; t < texels.length; t += 4) texels.set([value, value, value, one], t);
    env.levels.push({size, roughness: levels > 1 ? i / (levels - 1) : 0, samples: 0, texels});
  }
  // lambert_radiance: radiance L everywhere gives L = sh[0] * Y0 with Y0 = 0.282095.
  const dc = Math.fround(radiance / Math.fround(0.2820948));
  env.sh[0] = [dc, dc, dc];
  return env;
}
