// A static server for the web bundle on 127.0.0.1 (a free port), shared by
// the browser test and the repaint measurement. /noworker/ serves the
// bundle without worker.js, to test the planner's in-frame fallback;
// /course/manipulab/ serves it under a sub-path.
import http from "node:http";
import fs from "node:fs";
import path from "node:path";

const types = {
  ".html": "text/html", ".js": "text/javascript", ".wasm": "application/wasm",
  ".json": "application/json", ".svg": "image/svg+xml",
};

/// Serve `bundle`; resolves to { server, base } once it listens.
export async function serveBundle(bundle) {
  const server = http.createServer((req, res) => {
    let p = decodeURIComponent(new URL(req.url, "http://localhost").pathname);
    const noWorker = p.startsWith("/noworker/");
    if (noWorker) p = p.slice("/noworker".length);
    // A sub-path, as on a course's web space.
    if (p.startsWith("/course/manipulab/")) p = p.slice("/course/manipulab".length);
    if (p.endsWith("/")) p += "index.html";
    const file = path.join(bundle, path.normalize(p));
    if (!file.startsWith(bundle) || (noWorker && p === "/worker.js") || !fs.existsSync(file)) {
      res.writeHead(404).end("not found");
      return;
    }
    res.writeHead(200, { "content-type": types[path.extname(file)] ?? "application/octet-stream" });
    fs.createReadStream(file).pipe(res);
  });
  await new Promise((ok) => server.listen(0, "127.0.0.1", ok));
  return { server, base: `http://127.0.0.1:${server.address().port}` };
}
