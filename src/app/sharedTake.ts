/**
 * Opening a shared take in the editor (a `#take=…` link, on this machine or another one).
 *
 * - A link that carries its character opens as a NEW project named after the take
 *   ("<character>: <take>"), with the take in its takes list. Opening the same link again goes
 *   to that project (it is found by the link's checksum), so nothing is duplicated silently and
 *   nothing the recipient has is overwritten.
 * - A link with the take alone (the artwork made it too long) opens in a project of this
 *   browser that has the take's character shape (the open one first), else it says what is
 *   missing and asks for the `.take.json` file.
 * - Anything else after `#` (garbage, truncated, altered, other version, too long) is refused
 *   with a message that says why; the editor keeps what it has open.
 */
import { decodeShare, shareFragment } from '../io/share';
import { createProject, listProjects, loadProject } from '../host/projects';
import { addTake, listTakes } from '../host/takes';
import { matchTake } from '../core/take/validate';
import type { Take } from '../core/take/types';

export type SharedOpen =
  | { kind: 'none' }
  | { kind: 'error'; message: string }
  | { kind: 'project'; id: string; message: string };

/** The `#…` part of a location that the editor should read, or null (no hash). */
export function linkHash(hash: string): string | null {
  const h = hash.startsWith('#') ? hash.slice(1) : hash;
  return h.length ? h : null;
}

const SOURCE_PREFIX = 'link:';

/** What to do with the hash of a link: open (or find) a project with the take, or say why not. */
export async function openSharedTake(hash: string, currentProject: string | null): Promise<SharedOpen> {
  const raw = linkHash(hash);
  if (raw === null) return { kind: 'none' };
  const fragment = shareFragment(raw);
  if (fragment === null) {
    const shown = raw.length > 40 ? `${raw.slice(0, 40)}…` : raw;
    return { kind: 'error', message: `This link's "#${shown}" is not a take link (a shared take looks like #take=1.…); nothing was opened` };
  }
  let take: Take;
  try {
    take = decodeShare(fragment);
  } catch (e) {
    return { kind: 'error', message: `Could not open the shared take: ${(e as Error).message}. Nothing was changed.` };
  }
  const checksum = fragment.split('.')[1] ?? '';
  const source = SOURCE_PREFIX + checksum;
  const projects = await listProjects();

  const known = projects.find((p) => p.source === source);
  if (known) {
    await ensureTake(known.id, take);
    return { kind: 'project', id: known.id, message: `This link was opened here before: showing your project "${known.name}" with the take "${take.name}" (press ▶ in Takes to play it)` };
  }

  if (take.document) {
    const doc = { ...take.document, name: `${take.document.name}: ${take.name}` };
    const id = await createProject(doc, new Map(), source);
    await addTake(id, take);
    return { kind: 'project', id, message: `Opened the shared take "${take.name}" as a new project "${doc.name}" (press ▶ in Takes to play it)` };
  }

  // The take alone: a project here with its character's shape (the open one first).
  const order = [...projects].sort((a, b) => Number(b.id === currentProject) - Number(a.id === currentProject));
  for (const p of order) {
    const rec = await loadProject(p.id);
    if (rec && matchTake(take, rec.doc).shape) {
      await ensureTake(p.id, take);
      return { kind: 'project', id: p.id, message: `Opened the shared take "${take.name}" in your project "${p.name}" (same character; press ▶ in Takes to play it)` };
    }
  }
  return {
    kind: 'error',
    message: `The link holds the take "${take.name}" but not its character "${take.character.name}" (its artwork was too large for a link), and no project in this browser has that character. Ask the sender for the .take.json file (it carries the character), or open the character first and then the link again.`,
  };
}

/** Adds `take` to a project's list unless an identical one is there. */
async function ensureTake(project: string, take: Take): Promise<void> {
  const text = JSON.stringify(take);
  const have = await listTakes(project);
  if (!have.some((t) => JSON.stringify(t.take) === text)) await addTake(project, take);
}
