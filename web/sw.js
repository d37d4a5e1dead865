// The service worker: keeps the bundle's files so that a page opened once
// works with the network gone (a lecture room's Wi-Fi). Network first, so
// a new bundle is taken whenever the server answers; the cached copy when
// it does not. Registered by index.html relative to the page, so it works
// at the root of a static host or under any sub-path. Copied into the
// bundle by scripts/web-build.
const CACHE = "manipulab-bundle";
// The files both builds share, kept when the worker installs.
const SHARED = ["./", "./index.html", "./a11y.js", "./manifest.json", "./icon.svg"];
// Each build's own (index.html: "./" speaks WebGPU, "./gl/" WebGL2 as
// well): the page names the one it runs (a message { keep: folder }), and
// only that one is kept, so a browser never downloads the other.
const BUILDS = ["./", "./gl/"];
const OWN = ["manipulab_web.js", "manipulab_web_bg.wasm", "worker.js"];
const own = (folder) => OWN.map((f) => folder + f);

// The paths kept: the bundle's own files, nothing else the page fetches
// (a tour of one's own, of any size, passes through).
const KEPT = new Set([...SHARED, ...BUILDS.flatMap(own)].map((f) => new URL(f, self.location).pathname));

// Each file on its own: a missing one (a bundle served without its
// worker) does not stop the others from being kept. A file already kept is
// not fetched again (the fetch handler below keeps it up to date).
const keep = (files) => caches.open(CACHE)
  .then((c) => Promise.all(files.map((f) => c.match(f)
    .then((hit) => hit ?? c.add(f))
    .catch(() => undefined))));

self.addEventListener("install", (e) => {
  e.waitUntil(keep(SHARED).then(() => self.skipWaiting()));
});

self.addEventListener("message", (e) => {
  const folder = e.data && e.data.keep;
  if (BUILDS.includes(folder)) e.waitUntil(keep(own(folder)));
});

self.addEventListener("activate", (e) => {
  e.waitUntil(self.clients.claim());
});

self.addEventListener("fetch", (e) => {
  const url = new URL(e.request.url);
  if (e.request.method !== "GET" || url.origin !== self.location.origin) return;
  e.respondWith(fetch(e.request)
    .then((r) => {
      if (r.ok && KEPT.has(url.pathname)) {
        const copy = r.clone();
        e.waitUntil(caches.open(CACHE).then((c) => c.put(e.request, copy)));
      }
      return r;
    })
    .catch(() => caches.match(e.request, { ignoreSearch: true })
      .then((hit) => hit ?? Response.error())));
});
