/**
 * Registers the service worker (production builds only) and tells the page about updates
 * (docs/offline.md): `update` when a new version has been downloaded and waits for the next
 * visit; `updated` on the first visit that runs a new version. Restarting into a waiting
 * version first waits for every autosave in flight.
 */
import { create } from 'zustand';

const SEEN = 'secondary-motion:app-version';

export interface OfflineState {
  /** Version the page runs under (from its service worker), null without one. */
  version: string | null;
  /** A new version is installed and takes effect on the next visit. */
  update: boolean;
  /** This visit runs a newer version than the last one: the version it came from. */
  updatedFrom: string | null;
  /** Every file is in the cache: the app works offline from now on. */
  offlineReady: boolean;
  dismiss: () => void;
}

export const useOffline = create<OfflineState>((set) => ({
  version: null,
  update: false,
  updatedFrom: null,
  offlineReady: false,
  dismiss: () => set({ update: false, updatedFrom: null }),
}));

function askVersion(sw: ServiceWorker): Promise<string | null> {
  return new Promise((resolve) => {
    const ch = new MessageChannel();
    const timer = setTimeout(() => resolve(null), 3000);
    ch.port1.onmessage = (e: MessageEvent<{ version: string }>) => {
      clearTimeout(timer);
      resolve(e.data.version);
    };
    sw.postMessage({ type: 'version' }, [ch.port2]);
  });
}

let registration: ServiceWorkerRegistration | null = null;

export async function registerServiceWorker(): Promise<void> {
  if (!import.meta.env.PROD || !('serviceWorker' in navigator)) return;
  const reg = await navigator.serviceWorker.register(new URL('sw.js', document.baseURI).href, { scope: './' });
  registration = reg;
  const watch = (w: ServiceWorker | null) => {
    if (!w) return;
    const check = () => {
      // An installed worker while another controls this page: a new version, for the next visit.
      if (w.state === 'installed' && navigator.serviceWorker.controller) useOffline.setState({ update: true });
    };
    check();
    w.addEventListener('statechange', check);
  };
  watch(reg.waiting);
  watch(reg.installing);
  reg.addEventListener('updatefound', () => watch(reg.installing));
  await navigator.serviceWorker.ready;
  const active = navigator.serviceWorker.controller ?? reg.active;
  const version = active ? await askVersion(active) : null;
  if (!version) return;
  const seen = localStorage.getItem(SEEN);
  localStorage.setItem(SEEN, version);
  useOffline.setState({ version, offlineReady: true, updatedFrom: seen && seen !== version ? seen : null });
}

/** Looks for a new version now (the browser also does on navigations). */
export async function checkForUpdate(): Promise<void> {
  await registration?.update();
}

/**
 * Starts the waiting version now: waits for `flush` (the autosaves), then reloads once the new
 * worker controls the page.
 */
export async function restartIntoUpdate(flush: () => Promise<void>): Promise<void> {
  const waiting = registration?.waiting;
  if (!waiting) return;
  await flush();
  navigator.serviceWorker.addEventListener('controllerchange', () => location.reload(), { once: true });
  waiting.postMessage({ type: 'skip-waiting' });
}
