//! What assistive technology and the keyboard get from the app: egui's
//! AccessKit tree as compact JSON for the page's DOM mirror
//! (`web/a11y.js`), the mirror's actions back as egui events, the focus
//! ring, and the text summaries of the views and plots that the tree
//! carries. On the desktop eframe hands the same tree to the platform's
//! screen reader (AccessKit over AT-SPI, UI Automation or NSAccessibility).
//!
//! docs/ACCESSIBILITY.md says what is read, how it is tested and why the
//! page mirrors the tree itself (eframe's web runner drops it).

use egui::accesskit as ak;
use serde_json::{Value, json};

/// The ARIA role the mirror gives a node of AccessKit role `role`; `""`
/// for plain text (a label), `"group"` for every container.
pub fn aria_role(role: ak::Role) -> &'static str {
    use ak::Role as R;
    match role {
        R::Button | R::DefaultButton => "button",
        R::CheckBox => "checkbox",
        R::RadioButton => "radio",
        R::Switch => "switch",
        R::Slider | R::ScrollBar => "slider",
        R::SpinButton => "spinbutton",
        R::TextInput | R::MultilineTextInput | R::SearchInput => "textbox",
        R::ComboBox => "combobox",
        R::Link => "link",
        R::Heading => "heading",
        R::Tab => "tab",
        R::TabList => "tablist",
        R::Image => "img",
        R::ProgressIndicator => "progressbar",
        R::Label => "",
        R::Window => "region",
        R::MenuItem => "menuitem",
        R::Menu => "menu",
        R::ListBox => "listbox",
        R::ListBoxOption => "option",
        R::Tooltip => "tooltip",
        R::Alert => "alert",
        _ => "group",
    }
}

/// The id of a node as the mirror spells it: a decimal string (an egui id
/// is a 64-bit hash, past what a JavaScript number holds exactly).
fn id_text(id: ak::NodeId) -> String {
    id.0.to_string()
}

/// One frame's tree as the page's mirror reads it: `{"focus", "nodes"}`,
/// the root first, each node `{"id", "role", "name", "value", "num",
/// "kids", "box", "on", "sel", "off", "act", "desc"}` (fields without a
/// value left out). `zoom` turns egui points into CSS pixels (egui's zoom
/// factor: the page's own device-pixel ratio is the browser's).
///
/// Non-finite numbers never reach the page: a box or value that is not
/// finite is left out.
pub fn tree_json(update: &ak::TreeUpdate, zoom: f32) -> String {
    let root = update.tree.as_ref().map(|t| t.root);
    let mut nodes: Vec<Value> = Vec::with_capacity(update.nodes.len());
    // The root first: the mirror builds from it.
    let mut order: Vec<&(ak::NodeId, ak::Node)> = update.nodes.iter().collect();
    if let Some(r) = root {
        order.sort_by_key(|(id, _)| *id != r);
    }
    let zoom = f64::from(zoom);
    let index: std::collections::HashMap<ak::NodeId, &ak::Node> =
        update.nodes.iter().map(|(id, n)| (*id, n)).collect();
    for (id, node) in order {
        let mut o = serde_json::Map::new();
        o.insert("id".into(), id_text(*id).into());
        o.insert("role".into(), aria_role(node.role()).into());
        if let Some(name) = node.label() {
            o.insert("name".into(), name.into());
        } else if !node.labelled_by().is_empty() {
            // Named by other nodes (a slider by its text beside it): their
            // names, as `aria-labelledby` would read them.
            let name: Vec<&str> = node
                .labelled_by()
                .iter()
                .filter_map(|l| index.get(l))
                .filter_map(|l| l.label().or_else(|| l.value()))
                .collect();
            if !name.is_empty() {
                o.insert("name".into(), name.join(" ").into());
            }
        }
        if let Some(v) = node.value() {
            o.insert("value".into(), v.into());
        }
        if let Some(d) = node.description() {
            o.insert("desc".into(), d.into());
        }
        if let Some(v) = node.numeric_value().filter(|v| v.is_finite()) {
            let fin = |x: Option<f64>| x.filter(|x| x.is_finite());
            o.insert(
                "num".into(),
                json!([
                    v,
                    fin(node.min_numeric_value()),
                    fin(node.max_numeric_value()),
                    fin(node.numeric_value_step())
                ]),
            );
        }
        let kids: Vec<String> = node.children().iter().map(|c| id_text(*c)).collect();
        if !kids.is_empty() {
            o.insert("kids".into(), kids.into());
        }
        if let Some(b) = node.bounds() {
            let r = [b.x0 * zoom, b.y0 * zoom, b.x1 * zoom, b.y1 * zoom];
            if r.iter().all(|x| x.is_finite()) {
                o.insert("box".into(), json!(r.map(|x| (x * 10.0).round() / 10.0)));
            }
        }
        if let Some(t) = node.toggled() {
            o.insert(
                "on".into(),
                match t {
                    ak::Toggled::True => "true",
                    ak::Toggled::False => "false",
                    ak::Toggled::Mixed => "mixed",
                }
                .into(),
            );
        }
        if let Some(s) = node.is_selected() {
            o.insert("sel".into(), s.into());
        }
        if node.is_disabled() {
            o.insert("off".into(), true.into());
        }
        let acts: Vec<&str> = [
            (ak::Action::Click, "click"),
            (ak::Action::SetValue, "set"),
            (ak::Action::Increment, "inc"),
            (ak::Action::Focus, "focus"),
        ]
        .iter()
        .filter(|(a, _)| node.supports_action(*a))
        .map(|(_, n)| *n)
        .collect();
        if !acts.is_empty() {
            o.insert("act".into(), acts.into());
        }
        nodes.push(Value::Object(o));
    }
    json!({ "focus": id_text(update.focus), "nodes": nodes }).to_string()
}

/// The egui event for an action the page's mirror asks of node `target`
/// (its [`tree_json`] id): `click`, `focus`, `inc`, `dec`, or `set` with a
/// numeric `value`. `None` for an id that is not a number, an unknown
/// action or a value that is not finite.
pub fn action_event(target: &str, action: &str, value: f64) -> Option<egui::Event> {
    let id = ak::NodeId(target.parse().ok()?);
    let (action, data) = match action {
        "click" => (ak::Action::Click, None),
        "focus" => (ak::Action::Focus, None),
        "inc" => (ak::Action::Increment, None),
        "dec" => (ak::Action::Decrement, None),
        "set" if value.is_finite() => (
            ak::Action::SetValue,
            Some(ak::ActionData::NumericValue(value)),
        ),
        _ => return None,
    };
    Some(egui::Event::AccessKitActionRequest(ak::ActionRequest {
        action,
        target_tree: ak::TreeId::ROOT,
        target_node: id,
        data,
    }))
}

/// The focus ring: width in points, and its colour on each theme (dark,
/// light), chosen for at least 3:1 against the panels, the buttons and the
/// 3D views' backgrounds (the contrast test of `tests/app.rs` measures it).
pub const FOCUS_RING_WIDTH: f32 = 2.0;
/// See [`FOCUS_RING_WIDTH`]: a light amber on the dark theme, a deep blue
/// on the light one.
pub const FOCUS_RING: [egui::Color32; 2] = [
    egui::Color32::from_rgb(255, 200, 60),
    egui::Color32::from_rgb(20, 70, 200),
];

/// Draw the ring around the widget that has the keyboard focus, above
/// everything (egui marks a focused widget only by its fill).
pub fn focus_ring(ctx: &egui::Context) {
    let Some(id) = ctx.memory(egui::Memory::focused) else {
        return;
    };
    let Some(r) = ctx.read_response(id) else {
        return;
    };
    if !r.rect.is_positive() || !r.rect.is_finite() {
        return;
    }
    let color = FOCUS_RING[usize::from(ctx.theme() == egui::Theme::Light)];
    // Inside the screen, so that a view filling the window shows its ring.
    let rect = r.rect.expand(2.0).intersect(ctx.content_rect().shrink(1.0));
    egui::Painter::new(
        ctx.clone(),
        egui::LayerId::new(egui::Order::Tooltip, egui::Id::unique("focus ring")),
        ctx.content_rect(),
    )
    .rect_stroke(
        rect,
        3.0,
        egui::Stroke::new(FOCUS_RING_WIDTH, color),
        egui::StrokeKind::Outside,
    );
}

/// Give the widget of `resp` a role and a text summary in the
/// accessibility tree: what a 3D view or a plot shows, with its key
/// numbers, for a reader who cannot see it.
pub fn describe(ctx: &egui::Context, resp: &egui::Response, name: &str, summary: &str) {
    ctx.accesskit_node_builder(resp.id, |b| {
        b.set_role(ak::Role::Image);
        b.set_label(name);
        b.set_description(summary);
    });
}

/// Names a widget for assistive technology: `name` (a number field's with
/// its unit, "x (m)", "prismatic (all) min (m/s)": a field edited by the
/// keyboard is a text box whose value is its text alone), and `value`
/// when given (a slider's value with its unit, "0.500 m"). Replaces the
/// name egui gave it (a prefix such as "min", or the label beside it).
pub fn name(ctx: &egui::Context, resp: &egui::Response, name: &str, value: Option<&str>) {
    ctx.accesskit_node_builder(resp.id, |b| {
        b.set_label(name);
        if let Some(v) = value {
            b.set_value(v);
        }
    });
}

/// The app's colours of text, on both themes, at WCAG 2.1 AA: every text
/// colour at 4.5:1 or more against what it is drawn on ([`text_pairs`]).
/// egui's own weak text (its text at 60 % alpha) is 2.7:1 on the dark
/// panels, and its light theme's links and error red are under 3:1.
pub fn install_style(ctx: &egui::Context) {
    use egui::Color32 as C;
    // Text, weak text, error, warning, link.
    for (theme, [text, weak, error, warn, link]) in [
        (
            egui::Theme::Dark,
            [
                C::from_gray(190),
                C::from_gray(150),
                C::from_rgb(255, 110, 100),
                C::from_rgb(255, 160, 40),
                C::from_rgb(110, 180, 255),
            ],
        ),
        (
            egui::Theme::Light,
            [
                C::from_gray(60),
                C::from_gray(100),
                C::from_rgb(190, 20, 20),
                C::from_rgb(150, 75, 0),
                C::from_rgb(0, 90, 190),
            ],
        ),
    ] {
        ctx.style_mut_of(theme, |s| {
            let v = &mut s.visuals;
            v.widgets.noninteractive.fg_stroke.color = text;
            v.weak_text_color = Some(weak);
            v.error_fg_color = error;
            v.warn_fg_color = warn;
            v.hyperlink_color = link;
        });
    }
}

/// Every pair of a text colour and a colour it is drawn on, on theme
/// `v`, with the least contrast WCAG 2.1 AA asks of it (4.5:1 for text,
/// 3:1 for the focus ring, a graphical object): what the contrast test
/// of `tests/app.rs` measures. `view` is the 3D views' background (text
/// is drawn over it: titles, hints, warnings).
pub fn text_pairs(
    v: &egui::Visuals,
    view: egui::Color32,
) -> Vec<(String, egui::Color32, egui::Color32, f64)> {
    let w = &v.widgets;
    let grounds = [
        ("panel", v.panel_fill),
        ("window", v.window_fill),
        ("text edit", v.text_edit_bg_color()),
        ("3D view", view),
    ];
    let texts = [
        ("text", v.text_color()),
        ("weak text", v.weak_text_color()),
        ("strong text", v.strong_text_color()),
        ("link", v.hyperlink_color),
        ("warning", v.warn_fg_color),
        ("error", v.error_fg_color),
    ];
    let mut out = Vec::new();
    for (tn, t) in texts {
        for (gn, g) in grounds {
            out.push((format!("{tn} on {gn}"), t, g, 4.5));
        }
    }
    for (name, wv) in [
        ("inactive", &w.inactive),
        ("hovered", &w.hovered),
        ("active", &w.active),
        ("open", &w.open),
    ] {
        out.push((
            format!("{name} widget's text on its fill"),
            wv.fg_stroke.color,
            wv.weak_bg_fill,
            4.5,
        ));
        out.push((
            format!("{name} widget's text on its checkbox fill"),
            wv.fg_stroke.color,
            wv.bg_fill,
            4.5,
        ));
    }
    out.push((
        "selected text on the selection".into(),
        v.selection.stroke.color,
        v.selection.bg_fill,
        4.5,
    ));
    let ring = FOCUS_RING[usize::from(!v.dark_mode)];
    for (gn, g) in grounds {
        out.push((format!("focus ring on {gn}"), ring, g, 3.0));
    }
    out.push((
        "focus ring on a button".into(),
        ring,
        w.inactive.weak_bg_fill,
        3.0,
    ));
    out.push((
        "focus ring on a hovered button".into(),
        ring,
        w.hovered.weak_bg_fill,
        3.0,
    ));
    out
}

/// A curve's summary in words: how many points, the x range, the y range
/// and where y is largest (`x_name`, `y_name` as on the axes). Non-finite
/// points are left out.
pub fn curve_summary(x_name: &str, y_name: &str, pts: &[[f64; 2]]) -> String {
    use super::format::num;
    let fin: Vec<[f64; 2]> = pts
        .iter()
        .copied()
        .filter(|p| p[0].is_finite() && p[1].is_finite())
        .collect();
    let (Some(first), Some(last)) = (fin.first(), fin.last()) else {
        return format!("{y_name} against {x_name}: no points yet.");
    };
    let (lo, hi) = fin.iter().fold((first, first), |(lo, hi), p| {
        (
            if p[1] < lo[1] { p } else { lo },
            if p[1] > hi[1] { p } else { hi },
        )
    });
    format!(
        "{y_name} against {x_name}: {} points, {x_name} from {} to {}; {y_name} from {} (at {x_name} = {}) to {} (at {x_name} = {}).",
        fin.len(),
        num(first[0]),
        num(last[0]),
        num(lo[1]),
        num(lo[0]),
        num(hi[1]),
        num(hi[0]),
    )
}

/// WCAG 2.1's contrast ratio of two sRGB colours (1 to 21), from their
/// relative luminances.
pub fn contrast(a: egui::Color32, b: egui::Color32) -> f64 {
    use super::color::linear;
    let lum =
        |c: egui::Color32| 0.2126 * linear(c.r()) + 0.7152 * linear(c.g()) + 0.0722 * linear(c.b());
    let (la, lb) = (lum(a), lum(b));
    (la.max(lb) + 0.05) / (la.min(lb) + 0.05)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn curve_summary_names_the_ranges_and_the_largest() {
        let s = curve_summary(
            "z",
            "m",
            &[[0.3, 1.0], [0.4, 3.0], [0.5, f64::NAN], [0.6, 2.0]],
        );
        assert_eq!(
            s,
            "m against z: 3 points, z from 0.3000 to 0.6000; m from 1.000 (at z = 0.3000) to 3.000 (at z = 0.4000)."
        );
        assert_eq!(curve_summary("z", "m", &[]), "m against z: no points yet.");
    }

    #[test]
    fn contrast_matches_wcag_examples() {
        let (k, w) = (egui::Color32::BLACK, egui::Color32::WHITE);
        assert!((contrast(k, w) - 21.0).abs() < 1e-9);
        assert!((contrast(w, w) - 1.0).abs() < 1e-12);
        // #777777 on white: 4.48:1, the classic just-fails-AA grey.
        let g = egui::Color32::from_gray(0x77);
        assert!((contrast(g, w) - 4.48).abs() < 0.01, "{}", contrast(g, w));
        assert!((contrast(w, g) - contrast(g, w)).abs() < 1e-12);
    }

    #[test]
    fn actions_from_the_page_become_egui_events() {
        let e = action_event("12345678901234567890", "set", 0.5);
        let Some(egui::Event::AccessKitActionRequest(r)) = e else {
            panic!("no event: {e:?}");
        };
        assert_eq!(r.target_node, ak::NodeId(12_345_678_901_234_567_890));
        assert_eq!(r.action, ak::Action::SetValue);
        assert_eq!(r.data, Some(ak::ActionData::NumericValue(0.5)));
        assert!(action_event("7", "click", f64::NAN).is_some());
        assert!(action_event("7", "set", f64::NAN).is_none());
        assert!(action_event("7", "set", f64::INFINITY).is_none());
        assert!(action_event("-1", "click", 0.0).is_none());
        assert!(action_event("", "click", 0.0).is_none());
        assert!(action_event("99999999999999999999999", "click", 0.0).is_none());
        assert!(action_event("7", "explode", 0.0).is_none());
    }

    #[test]
    fn tree_json_puts_the_root_first_and_leaves_out_non_finite_numbers() {
        let mut root = ak::Node::new(ak::Role::Window);
        root.set_children(vec![ak::NodeId(2)]);
        let mut s = ak::Node::new(ak::Role::Slider);
        s.set_label("z");
        s.set_numeric_value(0.5);
        s.set_min_numeric_value(0.3);
        s.set_max_numeric_value(f64::NAN);
        s.set_bounds(ak::Rect::new(1.0, 2.0, 3.0, f64::INFINITY));
        s.add_action(ak::Action::SetValue);
        let update = ak::TreeUpdate {
            nodes: vec![(ak::NodeId(2), s), (ak::NodeId(1), root)],
            tree: Some(ak::TreeInfo::new(ak::NodeId(1))),
            tree_id: ak::TreeId::ROOT,
            focus: ak::NodeId(2),
        };
        let v: Value = serde_json::from_str(&tree_json(&update, 2.0)).unwrap();
        assert_eq!(v["focus"], "2");
        assert_eq!(v["nodes"][0]["id"], "1");
        assert_eq!(v["nodes"][0]["role"], "region");
        assert_eq!(v["nodes"][0]["kids"], json!(["2"]));
        let z = &v["nodes"][1];
        assert_eq!(z["role"], "slider");
        assert_eq!(z["name"], "z");
        assert_eq!(z["num"], json!([0.5, 0.3, null, null]));
        assert!(z.get("box").is_none(), "an infinite box is left out");
        assert_eq!(z["act"], json!(["set"]));
    }
}
