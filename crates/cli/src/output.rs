//! What the command line reports: failures (one line and an exit code)
//! and the JSON pieces several subcommands print.

use manipulab_core::{Indices, Limit};
use serde_json::{Value, json};
use std::fmt::Write as _;

/// A failure to report: its one-line message and exit code.
#[derive(Debug)]
pub struct Failure {
    /// One line naming the bad value.
    pub message: String,
    /// Process exit code.
    pub code: i32,
}

/// Longest message printed, in characters: an argument of 100 KB is cut,
/// not echoed whole.
pub const MAX_MESSAGE: usize = 300;

/// `message` as one line of at most [`MAX_MESSAGE`] characters.
pub fn one_line(message: &str) -> String {
    manipulab_core::error::one_line(message, MAX_MESSAGE)
}

/// A report with every character a terminal would obey escaped but its
/// line breaks (issue #34): a mechanism's name is checked when its file
/// is read, but a JSON report carries what else a file holds (its text,
/// whose comments may hold U+202E) and serde_json leaves DEL, C1 controls
/// and the bidirectional characters as they are. In JSON (a report that
/// starts with `{`) as `\u202e`, which reads back as the same string;
/// in a table as `\u{202e}`.
pub(super) fn printable(report: String) -> String {
    use manipulab_core::error::is_unprintable;
    if !report.chars().any(|c| c != '\n' && is_unprintable(c)) {
        return report;
    }
    let json = report.trim_start().starts_with('{');
    let mut out = String::with_capacity(report.len() + 16);
    for c in report.chars() {
        if c == '\n' || !is_unprintable(c) {
            out.push(c);
        } else if json {
            // Only inside strings: JSON has no other place for them.
            let _ = write!(out, "\\u{:04x}", u32::from(c));
        } else {
            let _ = write!(out, "\\u{{{:x}}}", u32::from(c));
        }
    }
    out
}

/// A pose, grid or plan that cannot be evaluated (exit code 1).
pub(super) fn fail(message: &impl ToString) -> Failure {
    Failure {
        message: message.to_string(),
        code: 1,
    }
}

/// A bad flag or value (exit code 2).
pub(super) fn usage(message: &impl ToString) -> Failure {
    Failure {
        message: message.to_string(),
        code: 2,
    }
}

/// The fields every `index --json` carries: conventional and new indices,
/// counts, and the per-group volumes.
pub(super) fn add_indices_json(v: &mut Value, i: &Indices) {
    let s = &i.summary;
    let fields = json!({
        "yoshikawa": i.yoshikawa,
        "inv_condition": i.inv_condition,
        "volume": s.volume,
        "mu_min": s.mu_min,
        "mu_max": s.mu_max,
        "dexterity": s.dexterity,
        "origin_inside": s.origin_inside,
        "vertices": s.vertices,
        "facets": s.facets,
        "group_volumes": i
            .group_volumes
            .iter()
            .map(|g| (g.name.clone(), json!(g.volume)))
            .collect::<serde_json::Map<_, _>>(),
    });
    if let (Value::Object(dst), Value::Object(src)) = (v, fields) {
        dst.extend(src);
    }
}

/// Limits as `[{"min": …, "max": …}, …]`.
pub(super) fn limits_json(l: &[Limit]) -> Value {
    Value::Array(
        l.iter()
            .map(|l| json!({"min": l.min, "max": l.max}))
            .collect(),
    )
}

/// The style of every progress bar: how far, how long so far, and about
/// how long is left (indicatif's estimate from the rate so far). A bar
/// draws only on a terminal.
pub(super) fn bar_style(unit: &str) -> indicatif::ProgressStyle {
    indicatif::ProgressStyle::with_template(&format!(
        "{{msg}} [{{bar:30}}] {{human_pos}}/{{human_len}} {unit}, {{elapsed}} so far, about {{eta}} left"
    ))
    .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar())
    .progress_chars("=> ")
}
