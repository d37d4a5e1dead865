// The app's accessibility tree in the page. The app is one <canvas>: egui
// builds an AccessKit tree of every widget each frame, and eframe's web
// runner drops it. The app hands it here instead, as JSON
// (src/app/a11y.rs, `tree_json`), and this module keeps a mirror of it in
// the DOM, over the canvas and invisible, as Flutter's web engine does:
// one element per node, with its role, name, value and state, placed at
// the widget's rectangle (so that a screen reader's highlight and touch
// exploration find it). What assistive technology does to an element
// (press a button, set a slider's value, focus it) goes back to the app as
// an AccessKit action (`act(id, action, value)`: web/src/lib.rs,
// `a11y_action`).
//
// Keyboard users keep the focus on the canvas, where egui moves it with
// Tab; the canvas's aria-activedescendant names the mirror of the focused
// widget, so that a screen reader says what has the focus. The mirror's
// elements are out of the page's Tab order (tabindex -1) for that reason.
//
// docs/ACCESSIBILITY.md: what is mirrored and how it is tested.

const PREFIX = "a11y-";

// The element a node of `role` is mirrored by: native controls where the
// browser gives assistive technology their actions (a range input's
// increment and set-value, a button's press), a <div> with the role
// otherwise, a <span> for plain text.
function make(role) {
  let el;
  if (role === "button" || role === "tab" || role === "menuitem") {
    el = document.createElement("button");
    if (role !== "button") el.setAttribute("role", role);
  } else if (role === "checkbox" || role === "radio") {
    el = document.createElement("input");
    el.type = role;
  } else if (role === "slider" || role === "spinbutton") {
    el = document.createElement("input");
    el.type = role === "slider" ? "range" : "number";
  } else if (role === "") {
    el = document.createElement("span");
  } else {
    el = document.createElement("div");
    el.setAttribute("role", role);
  }
  el.tabIndex = -1;
  el.style.position = "absolute";
  return el;
}

// Roles whose element cannot hold the node's children (a control's own
// text runs repeat its name).
const LEAF = new Set(["button", "tab", "menuitem", "checkbox", "radio", "slider", "spinbutton", "textbox", "img"]);

const attr = (el, name, value) => {
  if (value === undefined || value === null || value === false) {
    if (el.hasAttribute(name)) el.removeAttribute(name);
  } else if (el.getAttribute(name) !== String(value)) {
    el.setAttribute(name, String(value));
  }
};

// Write node `n` into its element (only what changed since the last tree).
function write(el, n, parentBox) {
  const role = n.role;
  const text = n.value ?? n.name ?? "";
  if (role === "") {
    if (el.textContent !== text) el.textContent = text;
  } else if (role === "slider" || role === "spinbutton") {
    const [v, lo, hi, step] = n.num ?? [0, null, null, null];
    if (role === "slider") {
      el.min = lo ?? Math.min(v, 0);
      el.max = hi ?? Math.max(v, 1);
    } else {
      attr(el, "min", lo);
      attr(el, "max", hi);
    }
    el.step = step ?? "any";
    if (document.activeElement !== el || Number(el.value) !== v) el.value = v;
    attr(el, "aria-label", n.name);
    attr(el, "aria-valuetext", n.value);
  } else if (role === "checkbox" || role === "radio") {
    el.checked = n.on === "true" || n.sel === true;
    el.indeterminate = n.on === "mixed";
    attr(el, "aria-label", n.name);
  } else {
    if (role === "button" || role === "tab" || role === "menuitem") {
      if (el.textContent !== (n.name ?? "")) el.textContent = n.name ?? "";
      attr(el, "aria-pressed", n.sel === undefined ? (n.on ?? null) : String(n.sel));
    } else {
      attr(el, "aria-label", n.name);
    }
    if (role === "textbox") attr(el, "aria-readonly", "true");
    if (role === "progressbar" && n.num) {
      attr(el, "aria-valuenow", n.num[0]);
      attr(el, "aria-valuemin", n.num[1]);
      attr(el, "aria-valuemax", n.num[2]);
    }
  }
  attr(el, "aria-description", n.desc);
  attr(el, "aria-disabled", n.off ? "true" : null);
  if ("disabled" in el) el.disabled = Boolean(n.off);
  const b = n.box;
  if (b) {
    const [x0, y0] = parentBox ? [parentBox[0], parentBox[1]] : [0, 0];
    el.style.left = `${b[0] - x0}px`;
    el.style.top = `${b[1] - y0}px`;
    el.style.width = `${Math.max(b[2] - b[0], 1)}px`;
    el.style.height = `${Math.max(b[3] - b[1], 1)}px`;
  }
}

// The mirror: returns the function the app calls with each new tree.
export function mirror(root, canvas, act) {
  const nodes = new Map(); // id → { el, role, json }
  const send = (id, action, value = 0) => {
    try {
      act(id, action, value);
    } catch (e) {
      console.warn("manipulab: an accessibility action was not taken (" + e + ")");
    }
  };
  function element(n) {
    let m = nodes.get(n.id);
    if (!m || m.role !== n.role) {
      m?.el.remove();
      const el = make(n.role);
      el.id = PREFIX + n.id;
      const id = n.id;
      if (n.role === "slider" || n.role === "spinbutton") {
        el.addEventListener("input", () => send(id, "set", Number(el.value)));
      } else if (n.role !== "") {
        el.addEventListener("click", (e) => {
          e.preventDefault();
          send(id, "click");
        });
      }
      el.addEventListener("focus", () => send(id, "focus"));
      m = { el, role: n.role, json: "" };
      nodes.set(n.id, m);
    }
    return m;
  }
  return (json) => {
    let tree;
    try {
      tree = JSON.parse(json);
    } catch {
      return;
    }
    const byId = new Map(tree.nodes.map((n) => [n.id, n]));
    const seen = new Set();
    // Depth first from the root, in the tree's order (the widgets' order
    // on screen: the reading order), each node's elements in its
    // parent's. A bound on the depth and on the nodes: the tree is the
    // app's, but a cycle must not hang the page.
    const place = (n, parent, parentBox, depth) => {
      if (seen.has(n.id) || depth > 64 || seen.size > 20000) return;
      seen.add(n.id);
      const m = element(n);
      const s = JSON.stringify(n);
      if (m.json !== s) {
        write(m.el, n, parentBox);
        m.json = s;
      }
      if (m.el.parentNode !== parent) parent.appendChild(m.el);
      const holder = LEAF.has(n.role) ? null : m.el;
      let before = holder ? holder.firstChild : null;
      for (const k of n.kids ?? []) {
        const c = byId.get(k);
        if (!c) continue;
        if (!holder) {
          // A control's children are its own label again: skipped.
          continue;
        }
        place(c, holder, n.box ?? parentBox, depth + 1);
        const el = nodes.get(c.id)?.el;
        // Keep the DOM in the tree's order.
        if (el && el !== before) holder.insertBefore(el, before);
        before = el ? el.nextSibling : before;
      }
    };
    const first = tree.nodes[0];
    if (first) place(first, root, null, 0);
    for (const [id, m] of nodes) {
      if (!seen.has(id)) {
        m.el.remove();
        nodes.delete(id);
      }
    }
    const focused = tree.focus && tree.focus !== first?.id && nodes.has(tree.focus) ? PREFIX + tree.focus : null;
    attr(canvas, "aria-activedescendant", focused);
  };
}
