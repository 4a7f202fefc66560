// Morph-target weights per draw (runtime/src/morph.cpp): at most 8 active influences, the given
// weight else the target's default, zeros dropped, the largest |weight| kept (ties: lower index).
export const MAX_MORPH_INFLUENCES = 8;

/** @returns {{target: number, weight: number}[]} target: index within the submesh's range */
export function activeInfluences(mesh, s, weights) {
  const active = [];
  for (let t = 0; t < s.morphTargetCount; ++t) {
    const g = s.morphFirstTarget + t;
    const w = g < weights.length ? Math.fround(weights[g]) : mesh.morph.targets[g].defaultWeight;
    if (w !== 0) active.push({target: t, weight: w});
  }
  active.sort((a, b) => Math.abs(b.weight) - Math.abs(a.weight));
  return active.slice(0, MAX_MORPH_INFLUENCES);
}

/**
 * `--morph NAME=W,INDEX=W`: weights by target name or record index, defaults elsewhere.
 * @param {[string, number][]} named
 * @returns {number[]} one weight per target record
 * @throws {Error} naming the key no target matches
 */
export function namedMorphWeights(mesh, named) {
  const targets = mesh.morph.targets;
  const weights = targets.map((t) => t.defaultWeight);
  for (const [key, w] of named) {
    let found = false;
    targets.forEach((t, i) => {
      if (t.name === key) {
        weights[i] = w;
        found = true;
      }
    });
    if (!found && /^[0-9]{1,9}$/.test(key) && Number(key) < targets.length) {
      weights[Number(key)] = w;
      found = true;
    }
    if (!found) throw new Error(`no morph target is named or numbered '${key}' (the mesh has ${targets.length} targets)`);
  }
  return weights;
}
