//! What a script (or a test) may ask about the running app, as JSON.

use super::{ManipulabApp, Mode, plan};

impl ManipulabApp {
    /// The app's status as JSON: mode, robot, pose, the index readouts (or
    /// the message), the plan's status and progress, the Concepts figure's
    /// indices, the widgets' rectangles, the frame statistics and how often
    /// each 3D view was rendered. Built only when asked (the browser builds
    /// it when the page's script queries it, not every frame).
    pub fn status_json(&mut self) -> String {
        let concepts = if self.state.mode == Mode::Concepts {
            let example = self.state.concepts.example;
            self.concept_figure().as_ref().ok().map(|f| {
                let s = f.indices.summary;
                serde_json::json!({
                    "example": example,
                    "m": s.volume,
                    "mu_min": s.mu_min,
                    "mu_max": s.mu_max,
                    "dexterity": s.dexterity,
                    "inv_condition": f.indices.inv_condition,
                })
            })
        } else {
            None
        };
        let readout = match &self.evaluation().readout {
            Ok(r) => serde_json::json!({
                "m": r.indices.summary.volume,
                "mu_min": r.indices.summary.mu_min,
                "mu_max": r.indices.summary.mu_max,
                "dexterity": r.indices.summary.dexterity,
                "yoshikawa": r.indices.yoshikawa,
                "inv_condition": r.indices.inv_condition,
                // Each part's, by name, as `index --json` gives them.
                "parts": r
                    .parts
                    .iter()
                    .map(|p| {
                        (
                            p.name.to_string(),
                            serde_json::json!({
                                "volume": p.indices.volume,
                                "mu_min": p.indices.mu_min,
                                "mu_max": p.indices.mu_max,
                                "dexterity": p.indices.dexterity,
                            }),
                        )
                    })
                    .collect::<serde_json::Map<_, _>>(),
            }),
            Err(msg) => serde_json::json!({ "error": msg }),
        };
        let margin = self.shown_settings().bodies.margin();
        let clearance = self.evaluation().clearance.as_ref().map(|c| {
            serde_json::json!({
                "min": c.distance,
                "pair": c.pair,
                "interfering": c.distance < margin,
            })
        });
        let pinned = self.shown_settings().display.pinned.and_then(|pin| {
            let v = self.evaluation().velocity.as_ref()?;
            let p = super::explore::pick::exit(v, pin.target, pin.direction)?;
            Some(serde_json::json!({
                "target": pin.target,
                "direction": p.direction,
                "speed": p.speed,
                "facet": p.facet,
                "bounds": p.bounds,
            }))
        });
        let tour = self.tour().map(|(t, k)| {
            serde_json::json!({
                "title": t.title,
                "step": k + 1,
                "steps": t.steps.len(),
                "step_title": t.steps[k].title,
            })
        });
        let a = &self.atlas;
        let atlas = serde_json::json!({
            "open": self.state.atlas.open,
            "status": match &a.status {
                super::atlas::AtlasStatus::Idle => "idle".to_owned(),
                super::atlas::AtlasStatus::Running => "running".to_owned(),
                super::atlas::AtlasStatus::Finished(_) => "finished".to_owned(),
                super::atlas::AtlasStatus::Cancelled => "cancelled".to_owned(),
                super::atlas::AtlasStatus::Failed(e) => format!("failed: {e}"),
            },
            "wall_ms": match a.status {
                super::atlas::AtlasStatus::Finished(ms) => Some(ms),
                _ => None,
            },
            "done": a.done,
            "total": a.cells.len(),
            // Workers sharing the run (one per core in the browser).
            "workers": a.workers(),
            "best": a.best,
            // The first cells, for the browser test (a small atlas fits).
            "cells": a.cells.iter().take(64).collect::<Vec<_>>(),
        });
        let run = &self.planning.run;
        let plans: Vec<_> = run
            .plans
            .iter()
            .map(|p| serde_json::json!({"method": p.method, "cost": p.cost, "steps": p.steps, "wall_ms": p.wall_ms}))
            .collect();
        let stats = &self.runtime.harness.stats;
        let [robot_renders, velocity_renders] = stats.renders();
        serde_json::json!({
            "mode": self.state.mode,
            "robot": self.shown_settings().robot,
            "mechanism": self.shown_settings().kind().title(),
            "pose": self.shown_settings().pose(),
            "readout": readout,
            "clearance": clearance,
            "pinned": pinned,
            "atlas": atlas,
            "tour": tour,
            "plan": {
                "status": plan::status_text(&self.planning),
                "backend": self.planning.backend_name(),
                "events": run.events,
                "ga_steps": run.ga.steps_received(),
                "dp_steps": run.dp.steps_received(),
                "plans": plans,
                "errors": run.errors,
            },
            "concepts": concepts,
            "renderer": self.runtime.device.gpu.as_ref().map(|g| g.adapter.clone()),
            "gpu_restores": self.runtime.device.restores,
            "export_message": self.runtime.share.export_message,
            "notice": self.runtime.presenter.notice,
            "cameras": {
                "robot": self.state.robot_camera,
                "velocity": self.state.velocity_camera,
            },
            "ui_scale": self.state.ui_scale.0,
            "theme": self.state.theme,
            "files": self.state.settings.files.iter().map(|f| f.name.as_str()).collect::<Vec<_>>(),
            "link_leaves_out": self.runtime.share.left_out.iter().filter_map(|(k, _)| {
                self.state.settings.files.get(*k).map(|f| f.name.as_str())
            }).collect::<Vec<_>>(),
            "reduced_motion": self.reduced_motion(),
            "sweeps_playing": [self.animation.velocity_sweep.playing, self.animation.concepts_sweep.playing],
            "keys_open": self.runtime.presenter.help_open,
            "plots": {
                "along_z": self.derived.jobs().along_z.as_ref().map(super::plot_jobs::PlotJob::progress),
                "map": self.derived.jobs().map.as_ref().map(super::plot_jobs::PlotJob::progress),
            },
            "narrow": self.is_narrow(),
            "short": self.is_short(),
            "plots_shown": self.runtime.layout.plots_shown,
            "widgets": self
                .runtime
                .harness.landmarks
                .iter()
                .map(|(k, r)| (k.clone(), serde_json::json!([r.min.x, r.min.y, r.max.x, r.max.y])))
                .collect::<serde_json::Map<_, _>>(),
            "frames": stats.frames(),
            "first_frames": self.runtime.harness.first_frames,
            "renders": {"robot": robot_renders, "velocity": velocity_renders},
            "median_frame_ms": stats.median_ms(),
            "median_app_ms": stats.median_app_ms(),
            "median_interval_ms": stats.median_interval_ms(),
        })
        .to_string()
    }
}
