/** Editor commands for triggers: valid documents out, clashing keys refused with what to do. */
import { describe, expect, it } from 'vitest';
import { parseCharacter } from '../../src/core/format/validate';
import { addTrigger, removeTrigger } from '../../src/editor/triggers';

const doc = () =>
  parseCharacter({
    format: 'secondary-motion/character',
    version: 1,
    size: [100, 100],
    layers: [
      { id: 'face', image: 'f.png', x: 0, y: 0, parent: null, order: 0 },
      { id: 'mouth', name: 'Mouth', image: 'm.png', x: 0, y: 0, parent: 'face', order: 1, alternatives: [{ id: 'oh', name: 'Oh', image: 'oh.png' }] },
    ],
    handles: [],
  });

describe('trigger commands', () => {
  it('adds swap and toggle triggers that validate, and removes them', () => {
    let d = addTrigger(doc(), 'mouth', { action: 'swap', alternative: 'oh' }, 'momentary', 'o');
    d = addTrigger(d, 'mouth', { action: 'toggle' }, 'latched', null);
    d = addTrigger(d, 'mouth', { action: 'swap', alternative: 'oh' }, 'latched', 'P');
    const again = parseCharacter(JSON.parse(JSON.stringify(d)));
    expect(again.triggers?.map((t) => [t.id, t.name, t.mode, t.action, t.key ?? null])).toEqual([
      ['mouth-oh-1', 'Oh', 'momentary', 'swap', 'o'],
      ['mouth-toggle-1', 'toggle Mouth', 'latched', 'toggle', null],
      ['mouth-oh-2', 'Oh', 'latched', 'swap', 'P'],
    ]);
    const fewer = removeTrigger(removeTrigger(removeTrigger(d, 'mouth-oh-1'), 'mouth-toggle-1'), 'mouth-oh-2');
    expect(fewer.triggers).toBeUndefined();
    expect(removeTrigger(fewer, 'nothing')).toBe(fewer);
  });

  it('refuses a key already in use (any case), an unknown alternative and an unknown layer', () => {
    const d = addTrigger(doc(), 'mouth', { action: 'swap', alternative: 'oh' }, 'momentary', 'o');
    expect(() => addTrigger(d, 'mouth', { action: 'toggle' }, 'latched', 'O')).toThrow(/the key "O" already fires the trigger "Oh"/);
    expect(() => addTrigger(d, 'mouth', { action: 'swap', alternative: 'ah' }, 'latched', null)).toThrow(/layer "Mouth" has no alternative "ah"/);
    expect(() => addTrigger(d, 'nose', { action: 'toggle' }, 'latched', null)).toThrow(/no layer "nose"/);
  });
});
