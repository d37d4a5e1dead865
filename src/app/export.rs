//! Export: plans and index tables as CSV and JSON, the 3D views as PNG.
//!
//! The text builders are pure and tested. Where the bytes go depends on
//! the platform: natively a file in the export folder, in the browser a
//! download (the web crate provides that [`Host`]).

use std::fmt::Write as _;

use serde_json::json;

use crate::indices::Indices;
use crate::planning::Plan;

use super::plot_jobs::PlotJob;

/// Where exported bytes go, and where the shareable state is written.
pub trait Host {
    /// Save `bytes` as `name`; returns where they went, in words.
    ///
    /// # Errors
    /// The file could not be written.
    fn save(&self, name: &str, mime: &str, bytes: &[u8]) -> Result<String, String>;

    /// Save an image as PNG; returns where it went, in words. Natively
    /// the `png` crate encodes it; the browser's host lets its canvas
    /// encode (which keeps an encoder out of the bundle).
    ///
    /// # Errors
    /// Encoding or saving failed.
    fn save_png(&self, name: &str, image: &egui::ColorImage) -> Result<String, String> {
        #[cfg(not(target_arch = "wasm32"))]
        {
            self.save(name, "image/png", &png(image)?)
        }
        #[cfg(target_arch = "wasm32")]
        {
            let _ = image;
            Err(format!("cannot save {name}: no PNG encoder here"))
        }
    }

    /// Publish the current setup for sharing: `link`, the link's JSON
    /// (the browser puts it in the page's URL), and `saved`, the saved
    /// state's (the browser keeps it in localStorage; empty where the host
    /// does not share links). Natively nothing.
    fn share_state(&self, _link: &str, _saved: &str) {}

    /// Whether the host puts the setup in a link (the browser's address):
    /// then the app says which files the link leaves out and offers them.
    fn shares_links(&self) -> bool {
        false
    }

    /// Publish the tour step shown (1-based) for sharing; the browser puts
    /// `#tour=N` in the page's URL. Natively nothing.
    fn share_tour_step(&self, _step: usize) {}

    /// Whether the host has a file picker for mechanism files (the
    /// browser's); natively the app offers a path field instead.
    fn has_file_picker(&self) -> bool {
        false
    }

    /// Open the file picker; the file chosen reaches the app through
    /// [`super::ManipulabApp::open_mechanism`].
    fn open_file_picker(&self) {}

    /// Whether the system asks for reduced motion (the browser's
    /// `prefers-reduced-motion: reduce`); natively there is no portable
    /// query, and the answer is no.
    fn prefers_reduced_motion(&self) -> bool {
        false
    }

    /// Enter or leave full screen. Natively the window's; the browser's
    /// host asks the page's document.
    fn toggle_fullscreen(&self, ctx: &egui::Context) {
        let now = ctx.input(|i| i.viewport().fullscreen.unwrap_or(false));
        ctx.send_viewport_cmd(egui::ViewportCommand::Fullscreen(!now));
    }
}

/// Files in a folder: `$MANIPULAB_EXPORT_DIR`, else `manipulab-export` in
/// the working directory.
#[cfg(not(target_arch = "wasm32"))]
pub struct Files {
    /// The folder.
    pub dir: std::path::PathBuf,
}

#[cfg(not(target_arch = "wasm32"))]
impl Default for Files {
    fn default() -> Self {
        Self {
            dir: std::env::var_os("MANIPULAB_EXPORT_DIR")
                .map_or_else(|| "manipulab-export".into(), Into::into),
        }
    }
}

#[cfg(not(target_arch = "wasm32"))]
impl Host for Files {
    fn save(&self, name: &str, _mime: &str, bytes: &[u8]) -> Result<String, String> {
        std::fs::create_dir_all(&self.dir)
            .map_err(|e| format!("cannot create {}: {e}", self.dir.display()))?;
        let path = self.dir.join(name);
        std::fs::write(&path, bytes)
            .map_err(|e| format!("cannot write {}: {e}", path.display()))?;
        Ok(format!("saved {}", path.display()))
    }
}

/// No place to save (a browser page without the web crate's host).
pub struct Nowhere;

impl Host for Nowhere {
    fn save(&self, name: &str, _mime: &str, _bytes: &[u8]) -> Result<String, String> {
        Err(format!("cannot save {name}: no file system here"))
    }
}

/// The host's default: files natively, nowhere in a bare browser page.
pub fn default_host() -> Box<dyn Host> {
    #[cfg(not(target_arch = "wasm32"))]
    {
        Box::new(Files::default())
    }
    #[cfg(target_arch = "wasm32")]
    {
        Box::new(Nowhere)
    }
}

fn csv_num(v: f64) -> String {
    if v.is_finite() {
        format!("{v}")
    } else {
        String::new()
    }
}

/// A plan's path, one row per node: time, pose, joints, joint rates of the
/// stage that starts there, pseudo kinetic power `½|l̇|²`, `m` and the
/// cumulative cost `V`. Empty cells where a value does not exist (no rate
/// at the last node).
pub fn plan_csv(plan: &Plan) -> String {
    let t = &plan.trajectory;
    let mut o = String::from(
        "t_s,z_m,alpha_rad,beta_rad,l1_m,l2_m,l3_m,d_m,l1_rate_m_s,l2_rate_m_s,l3_rate_m_s,d_rate_m_s,kinetic_power_m2_s2,m,cumulative_cost\n",
    );
    for k in 0..t.t.len() {
        let mut row: Vec<String> = vec![csv_num(t.t[k])];
        row.extend(t.poses[k].iter().map(|&v| csv_num(v)));
        row.extend(t.joints[k].iter().map(|&v| csv_num(v)));
        match t.rates.get(k) {
            Some(r) => {
                row.extend(r.iter().map(|&v| csv_num(v)));
                row.push(csv_num(0.5 * r.iter().map(|v| v * v).sum::<f64>()));
            }
            None => row.extend(std::iter::repeat_n(String::new(), 5)),
        }
        row.push(
            t.manipulability
                .get(k)
                .map_or(String::new(), |&v| csv_num(v)),
        );
        row.push(
            t.cumulative_cost
                .get(k)
                .map_or(String::new(), |&v| csv_num(v)),
        );
        let _ = writeln!(o, "{}", row.join(","));
    }
    o
}

/// Column names of an index table.
const INDEX_COLUMNS: &str = "m,mu_min,mu_max,dexterity,yoshikawa,inv_condition,vertices,facets";

fn index_cells(i: Option<&Indices>) -> String {
    match i {
        Some(i) => format!(
            "{},{},{},{},{},{},{},{}",
            csv_num(i.summary.volume),
            csv_num(i.summary.mu_min),
            csv_num(i.summary.mu_max),
            csv_num(i.summary.dexterity),
            csv_num(i.yoshikawa),
            csv_num(i.inv_condition),
            i.summary.vertices,
            i.summary.facets
        ),
        // Out of reach or singular: empty cells.
        None => ",,,,,,,".into(),
    }
}

/// An index table (indices along z, or a heat-map slice): one row per pose;
/// `coords` names the pose columns (with units), one per task coordinate.
pub fn index_csv(job: &PlotJob, coords: &[&str]) -> String {
    let mut o = format!("{},{INDEX_COLUMNS}\n", coords.join(","));
    for (p, c) in job.poses().iter().zip(&job.cells) {
        let pose: Vec<String> = p.iter().map(|&v| csv_num(v)).collect();
        let _ = writeln!(o, "{},{}", pose.join(","), index_cells(c.as_ref().ok()));
    }
    o
}

/// The same table as JSON: `{"coords": [...], "rows": [{"pose": [...],
/// "indices": {...} | null}]}`.
pub fn index_json(job: &PlotJob, coords: &[&str]) -> String {
    let rows: Vec<_> = job
        .poses()
        .iter()
        .zip(&job.cells)
        .map(|(p, c)| json!({"pose": p, "indices": c.as_ref().ok()}))
        .collect();
    format!("{:#}\n", json!({"coords": coords, "rows": rows}))
}

/// Encode an image as PNG (RGBA, 8 bits).
///
/// # Errors
/// The encoder failed.
#[cfg(not(target_arch = "wasm32"))]
pub fn png(image: &egui::ColorImage) -> Result<Vec<u8>, String> {
    let [w, h] = image.size;
    let mut out = Vec::new();
    {
        let mut enc = png::Encoder::new(
            &mut out,
            u32::try_from(w).map_err(|e| e.to_string())?,
            u32::try_from(h).map_err(|e| e.to_string())?,
        );
        enc.set_color(png::ColorType::Rgba);
        enc.set_depth(png::BitDepth::Eight);
        let mut writer = enc.write_header().map_err(|e| e.to_string())?;
        let bytes: Vec<u8> = image
            .pixels
            .iter()
            .flat_map(egui::Color32::to_array)
            .collect();
        writer.write_image_data(&bytes).map_err(|e| e.to_string())?;
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::planning::{Method, PlanSpec, Planner};
    use crate::robots::pu3rpr::Pu3rpr;
    use std::sync::Arc;

    fn plan() -> (PlanSpec, Plan) {
        let spec = PlanSpec {
            stages: 6,
            levels: 9,
            solvers: crate::planning::Solvers::Dp,
            ..PlanSpec::default()
        };
        let robot = Pu3rpr::default();
        let p = Arc::new(spec.problem(robot.clone(), robot.default_limits()).unwrap());
        let never = std::sync::atomic::AtomicBool::new(false);
        let plan = Planner::new(p, Method::Dp, &spec.ga)
            .unwrap()
            .run(&never, |_| {})
            .unwrap();
        (spec, plan)
    }

    #[test]
    fn plan_csv_has_a_row_per_node_and_sums_to_v() {
        let (_, plan) = plan();
        let csv = plan_csv(&plan);
        let lines: Vec<&str> = csv.lines().collect();
        assert_eq!(lines.len(), 1 + 7);
        let cols = lines[0].split(',').count();
        assert!(lines.iter().all(|l| l.split(',').count() == cols));
        // The last cumulative cost is V.
        let last: f64 = lines[7].rsplit(',').next().unwrap().parse().unwrap();
        assert!((last - plan.cost).abs() < 1e-12 * plan.cost.max(1.0));
        // Kinetic power sums (times Δt) to the kinetic energy.
        let ke: f64 = lines[1..7]
            .iter()
            .map(|l| l.split(',').nth(12).unwrap().parse::<f64>().unwrap())
            .sum::<f64>()
            / 6.0;
        assert!(
            (ke - plan.kinetic_energy).abs() < 1e-9,
            "{ke} vs {}",
            plan.kinetic_energy
        );
    }

    #[test]
    fn plan_json_parses_back() {
        let (spec, plan) = plan();
        let r = Pu3rpr::default();
        let text = crate::document::plan_json(&spec, &r, &r.default_limits(), &plan);
        let v: serde_json::Value = serde_json::from_str(&text).unwrap();
        assert_eq!(v["plan"]["cost"].as_f64(), Some(plan.cost));
        let back: Plan = serde_json::from_value(v["plan"].clone()).unwrap();
        assert_eq!(back, plan);
        let back: PlanSpec = serde_json::from_value(v["spec"].clone()).unwrap();
        assert_eq!(back, spec);
    }

    #[test]
    fn png_round_trips() {
        let mut img = egui::ColorImage::filled([3, 2], egui::Color32::from_rgb(10, 20, 30));
        img.pixels[4] = egui::Color32::RED;
        let bytes = png(&img).unwrap();
        let dec = png::Decoder::new(std::io::Cursor::new(bytes));
        let mut reader = dec.read_info().unwrap();
        let mut buf = vec![0; reader.output_buffer_size().unwrap()];
        let info = reader.next_frame(&mut buf).unwrap();
        assert_eq!((info.width, info.height), (3, 2));
        assert_eq!(&buf[16..20], &[255, 0, 0, 255]);
        assert_eq!(&buf[0..4], &[10, 20, 30, 255]);
    }
}
