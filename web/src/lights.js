// Direct lights (runtime/include/verve/runtime/lights.h): kinds, the default key light.
import {normalize} from './math.js';

export const MAX_PUNCTUAL_LIGHTS = 4;

/**
 * @typedef {{kind: 'directional'|'point'|'spot'|'rect', color: number[], intensity: number, position: number[],
 *   direction: number[], range: number, innerDeg: number, outerDeg: number, ex: number[], ey: number[],
 *   castsShadow: boolean}} Light
 */
export function makeLight(fields) {
  return {
    kind: 'directional',
    color: [1, 1, 1],
    intensity: 1,
    position: [0, 0, 0],
    direction: [0, -1, 0],
    range: 0,
    innerDeg: 20,
    outerDeg: 30,
    ex: [0.5, 0, 0],
    ey: [0, 0.5, 0],
    castsShadow: false,
    ...fields
  };
}

/** The lights used when none is given: a key light from the upper left casting the shadow. */
export const defaultLights = () => [makeLight({kind: 'directional', direction: normalize([0.4, -1, -0.5]), intensity: 2.5})];

export const hasAreaLight = (lights) => lights.some((l) => l.kind === 'rect');

/**
 * Which lights cast (lights.cpp's shadow_casters): those marked `,shadow`; with none marked, the
 * first directional and the first spot light.
 */
export function shadowCasters(lights) {
  const any = lights.some((l) => l.castsShadow);
  let dir = false, spot = false;
  return lights.map((l) => {
    if (any) return !!l.castsShadow;
    if (l.kind === 'directional' && !dir) return (dir = true);
    if (l.kind === 'spot' && !spot) return (spot = true);
    return false;
  });
}
