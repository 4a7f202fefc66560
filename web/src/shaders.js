// The one boundary through which the renderer gets GLSL: the texts and variant defines the C++
// runtime exports (runtime/shader_export_main.cpp -> <build>/web/shaders.json). A program is
// "#version 300 es", the variant's "#define X 1" lines, then the shared text, exactly as
// runtime/src/shader_variant.cpp assembles it; nothing else edits shader text.
// (The texts move to shared .glsl files in the repository next: docs/web.md, "Shaders".)

/**
 * @typedef {{vertex: string, pbr_fragment: string, shadow_fragment: string, pick_fragment: string,
 *   point_distance_fragment: string, prepass_fragment: string, background_vertex: string, background_fragment: string,
 *   pbr_defines: Object<string, string[]>, shadow_defines: Object<string, string[]>,
 *   pick_defines: Object<string, string[]>, point_distance_defines: Object<string, string[]>,
 *   prepass_defines: Object<string, string[]>}} ShaderTexts
 */

/** @returns {Promise<ShaderTexts>} */
export async function loadShaders(url) {
  const response = await fetch(url);
  if (!response.ok) throw new Error(`cannot fetch the shaders ${url}: HTTP ${response.status}`);
  const texts = await response.json();
  if (texts.format !== 'verve-shaders/1') throw new Error(`${url} is not a verve-shaders/1 file`);
  return texts;
}

const assemble = (defines, body) => '#version 300 es\n' + defines.map((d) => `#define ${d} 1\n`).join('') + body;
// renderer.cpp's program key: the depth atlas, the LTC tables, the point atlas, fog.
const featureBits = (f) => (f.shadow ? 1 : 0) | (f.areaLight ? 2 : 0) | (f.pointShadow ? 4 : 0) | (f.fog ? 8 : 0);

/** @param {'pbr'|'shadow'|'pick'|'point_distance'|'prepass'|'background'} kind */
export function programSource(texts, kind, bits = 0, features = {}) {
  if (kind === 'background')
    return {vertex: assemble([], texts.background_vertex), fragment: assemble([], texts.background_fragment), key: 'background'};
  const defines = kind === 'pbr' ? texts.pbr_defines[`${bits}/${featureBits(features)}`] : texts[`${kind}_defines`][String(bits)];
  if (!defines) throw new Error(`the shaders define no ${kind} variant ${bits}`);
  const fragment = texts[`${kind}_fragment`];
  if (!fragment) throw new Error(`the shaders have no ${kind} fragment stage`);
  return {vertex: assemble(defines, texts.vertex), fragment: assemble(defines, fragment), key: `${kind}:${bits}/${featureBits(features)}`};
}
