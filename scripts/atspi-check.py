"""The desktop app's accessibility tree as a screen reader on Linux gets it
(AT-SPI over D-Bus, through AccessKit), read with pyatspi: the mode
buttons, the pose sliders with their values, a readout with its unit; then
z set through AT-SPI's Value interface, as a screen reader sets a slider,
and the readout seen to change. Run by scripts/test-atspi; prints one line
per check, exits 1 on a failure."""
import sys
import time

import pyatspi


def walk(acc, out, depth=0):
    if depth > 40 or len(out) > 5000:
        return
    try:
        out.append(acc)
        for i in range(acc.childCount):
            c = acc.getChildAtIndex(i)
            if c is not None:
                walk(c, out, depth + 1)
    except Exception:
        pass


def app():
    for _ in range(60):
        desk = pyatspi.Registry.getDesktop(0)
        for i in range(desk.childCount):
            a = desk.getChildAtIndex(i)
            if a is not None and a.name == "manipulab" and a.childCount:
                return a
        time.sleep(0.5)
    sys.exit("no application 'manipulab' on the accessibility bus after 30 s")


def nodes():
    """Every node now (a node replaced while it is read is left out)."""
    out = []
    walk(app(), out)
    seen = []
    for n in out:
        try:
            seen.append((n.getRoleName(), n.name, n))
        except Exception:
            pass
    return seen


def find(all_, role, name):
    for r, n, acc in all_:
        if r == role and (n == name if isinstance(name, str) else name(n)):
            return acc
    return None


failed = 0


def check(cond, what):
    global failed
    print(("ok      " if cond else "FAILED  ") + what)
    failed += not cond


all_ = nodes()
for mode in ["Concepts", "Explore", "Plan trajectory"]:
    check(find(all_, "toggle button", mode) is not None, f"toggle button {mode!r}")
for k, v in [("x", 0.0), ("y", 0.0), ("z", 0.5)]:
    s = find(all_, "slider", k)
    check(s is not None and abs(s.queryValue().currentValue - v) < 1e-9, f"slider {k!r} at {v}")
m = find(all_, "label", lambda n: n.startswith("m = ") and "m³/s³" in n)
check(m is not None, f"readout {m.name if m else None!r}")
z = find(all_, "slider", "z")
if z is not None and m is not None:
    before = m.name
    z.queryValue().currentValue = 0.6
    for _ in range(50):
        all_ = nodes()
        m2 = find(all_, "label", lambda n: n.startswith("m = "))
        z2 = find(all_, "slider", "z")
        try:
            if m2 is not None and m2.name != before and abs(z2.queryValue().currentValue - 0.6) < 1e-9:
                break
        except Exception:
            pass
        time.sleep(0.2)
    check(m2 is not None and m2.name != before, f"z set to 0.6 through AT-SPI: {before!r} -> {m2.name if m2 else None!r}")
sys.exit(1 if failed else 0)
