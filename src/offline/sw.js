// The app's service worker (docs/offline.md). The build (scripts/vite-plugin-offline.ts) writes it
// to dist/sw.js with two constants put in front of this text:
//   PRECACHE: every file of the build (app, examples, face tracker models), relative to this script
//   VERSION:  the package version and a hash of all those files' contents
// Install: fetch every file into the cache "secondary-motion-<VERSION>". It waits (no skipWaiting)
// until every window of the old version is closed, or the page asks for it after flushing its
// autosaves. Activate: drop the caches of other versions. Fetch: same-origin GETs from the cache
// first, else from the network; every response it hands out carries the cross-origin isolation
// headers, so the pages stay crossOriginIsolated offline as online.
/* global PRECACHE, VERSION */
/// <reference lib="webworker" />

const CACHE = `secondary-motion-${VERSION}`;
const PREFIX = 'secondary-motion-';
const scope = new URL('./', self.location.href);
const PAGES = new Set(['', 'index.html', 'render.html', 'live.html']);

const ISOLATION = {
  'Cross-Origin-Opener-Policy': 'same-origin',
  'Cross-Origin-Embedder-Policy': 'require-corp',
  'Cross-Origin-Resource-Policy': 'same-origin',
};

self.addEventListener('install', (event) => {
  event.waitUntil(
    (async () => {
      const cache = await caches.open(CACHE);
      // cache: 'reload' skips the HTTP cache so that a new version never stores old bytes.
      await Promise.all(
        PRECACHE.map(async (path) => {
          const url = new URL(path, scope).href;
          const res = await fetch(url, { cache: 'reload' });
          if (!res.ok) throw new Error(`precache ${path}: HTTP ${res.status}`);
          await cache.put(url, res);
        }),
      );
      // The very first install has no old version to wait for.
      const others = (await caches.keys()).filter((k) => k.startsWith(PREFIX) && k !== CACHE);
      if (others.length === 0) await self.skipWaiting();
    })(),
  );
});

self.addEventListener('activate', (event) => {
  event.waitUntil(
    (async () => {
      for (const k of await caches.keys()) if (k.startsWith(PREFIX) && k !== CACHE) await caches.delete(k);
      await self.clients.claim();
    })(),
  );
});

self.addEventListener('message', (event) => {
  const data = event.data || {};
  if (data.type === 'skip-waiting') self.skipWaiting();
  else if (data.type === 'version' && event.ports[0]) event.ports[0].postMessage({ version: VERSION });
});

/** The cache key of a request: pages without their query, other files as they are. */
function keyFor(url) {
  const rel = url.href.startsWith(scope.href) ? url.href.slice(scope.href.length).split(/[?#]/)[0] : null;
  if (rel !== null && PAGES.has(rel)) return new URL(rel || 'index.html', scope).href;
  return url.href.split('#')[0];
}

function isolated(res) {
  // Opaque and redirect responses cannot be rebuilt; they pass unchanged.
  if (res.type === 'opaque' || res.type === 'opaqueredirect' || res.status === 0) return res;
  const headers = new Headers(res.headers);
  for (const [k, v] of Object.entries(ISOLATION)) headers.set(k, v);
  return new Response(res.body, { status: res.status, statusText: res.statusText, headers });
}

self.addEventListener('fetch', (event) => {
  const req = event.request;
  if (req.method !== 'GET') return;
  const url = new URL(req.url);
  if (url.origin !== self.location.origin) return;
  // Range requests (media) go to the network as they are.
  if (req.headers.has('range')) return;
  event.respondWith(
    (async () => {
      const cache = await caches.open(CACHE);
      const hit = (await cache.match(keyFor(url))) || (await cache.match(req, { ignoreSearch: true }));
      if (hit) return isolated(hit);
      return isolated(await fetch(req));
    })(),
  );
});
