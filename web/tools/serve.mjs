// A static server for the web bundle on 127.0.0.1 (a free port), shared by
// the browser test and the repaint measurement. /noworker/ serves the
// bundle without worker.js, to test the planner's in-frame fallback;
// /course/manipulab/ serves it under a sub-path. Like a static host with
// precompressed files (nginx's gzip_static, most CDNs), it answers with the
// .br or .gz copy beside a file when the browser accepts that encoding.
// `extra` maps further paths to their text (a tour file for the test).
import http from "node:http";
import fs from "node:fs";
import path from "node:path";

const types = {
  ".html": "text/html", ".js": "text/javascript", ".wasm": "application/wasm",
  ".json": "application/json", ".svg": "image/svg+xml",
};

/// Serve `bundle`; resolves to { server, base } once it listens.
export async function serveBundle(bundle, extra = {}) {
  const server = http.createServer((req, res) => {
    let p = decodeURIComponent(new URL(req.url, "http://localhost").pathname);
    if (p in extra) {
      res.writeHead(200, { "content-type": "application/json" }).end(extra[p]);
      return;
    }
    const noWorker = p.startsWith("/noworker/");
    if (noWorker) p = p.slice("/noworker".length);
    // A sub-path, as on a course's web space.
    if (p.startsWith("/course/manipulab/")) p = p.slice("/course/manipulab".length);
    if (p.endsWith("/")) p += "index.html";
    const file = path.join(bundle, path.normalize(p));
    if (!file.startsWith(bundle) || (noWorker && p.endsWith("/worker.js")) || !fs.existsSync(file)) {
      res.writeHead(404).end("not found");
      return;
    }
    const headers = { "content-type": types[path.extname(file)] ?? "application/octet-stream", vary: "accept-encoding" };
    const accepts = req.headers["accept-encoding"] ?? "";
    let send = file;
    for (const [ext, name] of [[".br", "br"], [".gz", "gzip"]]) {
      if (accepts.includes(name) && fs.existsSync(file + ext)) {
        send = file + ext;
        headers["content-encoding"] = name;
        break;
      }
    }
    headers["content-length"] = fs.statSync(send).size;
    res.writeHead(200, headers);
    fs.createReadStream(send).pipe(res);
  });
  await new Promise((ok) => server.listen(0, "127.0.0.1", ok));
  return { server, base: `http://127.0.0.1:${server.address().port}` };
}
