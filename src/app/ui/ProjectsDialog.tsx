/** The project list: open, duplicate, rename, delete; new from an example (a copy) or from artwork; import a character file. */
import { useEffect, useState } from 'react';
import { deleteProject, duplicateProject, listProjects, renameProject, type ProjectSummary } from '../../host/projects';
import { useEditor } from '../../editor/store';
import { EDIT } from '../../editor/changes';
import { useView } from '../runtime';
import { shortcutRows } from '../../editor/keymap';

export function ProjectsDialog(props: { onOpen: (id: string) => void; onExample: (name: string) => void; onFiles: (files: File[]) => void }) {
  const open = useView((s) => s.projects);
  const examples = useView((s) => s.examples);
  const current = useEditor((s) => s.projectId);
  const [list, setList] = useState<ProjectSummary[]>([]);
  const [renaming, setRenaming] = useState<string | null>(null);
  const [name, setName] = useState('');
  const refresh = () => listProjects().then(setList, (e: Error) => useEditor.getState().say(e.message, 'error'));
  useEffect(() => {
    if (open) void refresh();
  }, [open]);
  if (!open) return null;
  const close = () => useView.getState().set({ projects: false });
  return (
    <div className="dialog-backdrop" onClick={close}>
      <div className="dialog" role="dialog" aria-modal="true" aria-label="Projects" onClick={(e) => e.stopPropagation()}>
        <div className="section-head">
          <h2>Projects</h2>
          <button type="button" onClick={close} aria-label="Close projects">
            ✕
          </button>
        </div>
        <div className="new-row">
          <label>
            New from example{' '}
            <select aria-label="New project from example" value="" onChange={(e) => e.target.value && (props.onExample(e.target.value), close())}>
              <option value="">Choose…</option>
              {examples.map((e) => (
                <option key={e.name} value={e.name}>
                  {e.title}
                  {e.figure ? ` (Fig. ${e.figure})` : ''}
                </option>
              ))}
            </select>
          </label>
          <label className="file-button">
            New from artwork or file…
            <input
              type="file"
              multiple
              accept=".png,.psd,.json,.zip,image/png,application/json,application/zip"
              aria-label="New from artwork: PNG layers, a layered PSD, or a character file"
              onChange={(e) => {
                const files = [...(e.target.files ?? [])];
                e.target.value = '';
                if (files.length) {
                  props.onFiles(files);
                  close();
                }
              }}
            />
          </label>
        </div>
        <p className="hint">Several PNGs make one layer each; a PSD keeps its groups as the layer tree. A .json or .zip exported from this app opens as a new project. You can also drop files anywhere on the page.</p>
        <ul className="projects" aria-label="Project list">
          {list.map((p) => (
            <li key={p.id} className={p.id === current ? 'selected' : ''}>
              {renaming === p.id ? (
                <form
                  onSubmit={async (e) => {
                    e.preventDefault();
                    await renameProject(p.id, name.trim() || p.name);
                    if (p.id === current) useEditor.getState().apply('rename project', (d) => ({ ...d, name: name.trim() || p.name }), { change: EDIT.none() });
                    setRenaming(null);
                    void refresh();
                  }}
                >
                  <input autoFocus aria-label="Project name" value={name} onChange={(e) => setName(e.target.value)} />
                  <button type="submit">Save</button>
                </form>
              ) : (
                <button type="button" className="project-name" onClick={() => (props.onOpen(p.id), close())} aria-label={`Open project ${p.name}`}>
                  <b>{p.name}</b>
                  <span className="meta">
                    {p.layers} layers · {p.rigs} rigs · {new Date(p.updated).toLocaleString()}
                    {p.id === current ? ' · open' : ''}
                  </span>
                </button>
              )}
              <span className="row">
                <button type="button" onClick={() => (setRenaming(p.id), setName(p.name))} aria-label={`Rename project ${p.name}`}>
                  Rename
                </button>
                <button type="button" onClick={async () => (await duplicateProject(p.id), void refresh())} aria-label={`Duplicate project ${p.name}`}>
                  Duplicate
                </button>
                <button
                  type="button"
                  disabled={p.id === current}
                  title={p.id === current ? 'Open another project first' : 'Delete this project and its images'}
                  onClick={async () => {
                    if (!confirm(`Delete "${p.name}"? This cannot be undone.`)) return;
                    await deleteProject(p.id);
                    void refresh();
                  }}
                  aria-label={`Delete project ${p.name}`}
                >
                  Delete
                </button>
              </span>
            </li>
          ))}
        </ul>
      </div>
    </div>
  );
}

export function HelpDialog() {
  const open = useView((s) => s.help);
  if (!open) return null;
  const close = () => useView.getState().set({ help: false });
  return (
    <div className="dialog-backdrop" onClick={close}>
      <div className="dialog" role="dialog" aria-modal="true" aria-label="Keyboard shortcuts" onClick={(e) => e.stopPropagation()}>
        <div className="section-head">
          <h2>Keyboard shortcuts</h2>
          <button type="button" onClick={close} aria-label="Close shortcuts" autoFocus>
            ✕
          </button>
        </div>
        <table className="shortcuts">
          <tbody>
            {shortcutRows().map(([k, v]) => (
              <tr key={k}>
                <th scope="row">
                  <kbd>{k}</kbd>
                </th>
                <td>{v}</td>
              </tr>
            ))}
          </tbody>
        </table>
        <p className="hint">Handles: red circle control, yellow attachment (circle hinge, square weld), purple diamond origin, blue circle response. Springs: green follow, blue rest pose, orange collision. A red ring with “!” marks a rig that cannot run yet, with what to do.</p>
      </div>
    </div>
  );
}
