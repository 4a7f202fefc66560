// Direct lights (runtime/include/verve/runtime/lights.h): kinds, the default key light.
import {normalize} from './math.js';

export const MAX_PUNCTUAL_LIGHTS = 4;

/**
 * @typedef {{kind: 'directional'|'point'|'spot'|'rect', color: number[], intensity: number, position: number[],
 *   direction: number[], range: number, innerDeg: number, outerDeg: number, ex: number[], ey: number[]}} Light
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
    ...fields
  };
}

/** The lights used when none is given: a key light from the upper left casting the shadow. */
export const defaultLights = () => [makeLight({kind: 'directional', direction: normalize([0.4, -1, -0.5]), intensity: 2.5})];

export const hasAreaLight = (lights) => lights.some((l) => l.kind === 'rect');
