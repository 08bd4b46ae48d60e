/** The visible notices of the offline app: a new version waiting, a new version running. */
import { flushSaves } from '../host/projects';
import { restartIntoUpdate, useOffline } from './register';

export function UpdateNotice() {
  const { update, updatedFrom, version, dismiss } = useOffline();
  if (update)
    return (
      <div className="message info update-notice" role="status" aria-label="Update ready">
        A new version of the app is ready: it starts the next time you open the app. Your work is saved either way.
        <button type="button" onClick={() => void restartIntoUpdate(flushSaves)} aria-label="Restart now">
          Restart now
        </button>
        <button type="button" onClick={dismiss} aria-label="Dismiss update notice">
          ✕
        </button>
      </div>
    );
  if (updatedFrom)
    return (
      <div className="message info update-notice" role="status" aria-label="App updated">
        Updated to version {version} (from {updatedFrom}); your projects and takes are kept.
        <button type="button" onClick={dismiss} aria-label="Dismiss update notice">
          ✕
        </button>
      </div>
    );
  return null;
}
