//! An orbit camera for the 3D views: a pure struct, no GPU.
//!
//! The world is z-up. The eye sits on a sphere of radius `distance` around
//! `target`, at azimuth `yaw` (from +x towards +y) and elevation `pitch`.
//! Drag rotates, right-drag pans, the wheel zooms, a double-click returns
//! to the home view. The projection is right-handed with depth in `[0, 1]`
//! (wgpu's clip space).

use nalgebra::{Matrix4, Point3, Vector3, Vector4};
use serde::{Deserialize, Serialize};

/// Limit on |pitch|, just short of the poles so that "up" stays defined.
const MAX_PITCH: f32 = 1.55;

/// Orbit camera state. A camera read from a file or a link may leave out
/// its `home` (a hand-written one): its own view is then its home.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(from = "CameraFields")]
pub struct OrbitCamera {
    /// Point looked at.
    pub target: [f32; 3],
    /// Azimuth of the eye, rad.
    pub yaw: f32,
    /// Elevation of the eye, rad, in `(−π/2, π/2)`.
    pub pitch: f32,
    /// Eye–target distance, in world units.
    pub distance: f32,
    /// Vertical field of view, rad.
    pub fov_y: f32,
    /// The view that a reset returns to.
    home: Home,
}

/// What a saved camera holds, `home` optional.
#[derive(Deserialize)]
struct CameraFields {
    target: [f32; 3],
    yaw: f32,
    pitch: f32,
    distance: f32,
    fov_y: f32,
    /// Present as a plain `Home` (as it is saved, also in RON, which would
    /// want `Some(…)` for an `Option`), or absent.
    #[serde(default, deserialize_with = "present")]
    home: Option<Home>,
}

fn present<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Option<Home>, D::Error> {
    Home::deserialize(d).map(Some)
}

impl From<CameraFields> for OrbitCamera {
    fn from(c: CameraFields) -> Self {
        Self {
            target: c.target,
            yaw: c.yaw,
            pitch: c.pitch,
            distance: c.distance,
            fov_y: c.fov_y,
            home: c.home.unwrap_or(Home {
                target: c.target,
                yaw: c.yaw,
                pitch: c.pitch,
                distance: c.distance,
            }),
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
struct Home {
    target: [f32; 3],
    yaw: f32,
    pitch: f32,
    distance: f32,
}

impl OrbitCamera {
    /// A camera looking at `target` from `distance`, which is also its home.
    pub fn new(target: [f32; 3], distance: f32, yaw: f32, pitch: f32) -> Self {
        let distance = if distance.is_finite() && distance > 0.0 {
            distance
        } else {
            1.0
        };
        let pitch = pitch.clamp(-MAX_PITCH, MAX_PITCH);
        Self {
            target,
            yaw,
            pitch,
            distance,
            fov_y: 40f32.to_radians(),
            home: Home {
                target,
                yaw,
                pitch,
                distance,
            },
        }
    }

    /// Look from azimuth `yaw` and elevation `pitch` (clamped short of the
    /// poles), now and as the home view.
    pub fn look_from(&mut self, yaw: f32, pitch: f32) {
        let pitch = pitch.clamp(-MAX_PITCH, MAX_PITCH);
        self.yaw = yaw;
        self.pitch = pitch;
        self.home.yaw = yaw;
        self.home.pitch = pitch;
    }

    /// Looking down on the x–y plane, x to the right and y up (a planar
    /// mechanism's views).
    pub fn look_down(&mut self) {
        self.look_from(-std::f32::consts::FRAC_PI_2, MAX_PITCH);
    }

    /// Back to the home view (double-click).
    pub fn reset(&mut self) {
        self.target = self.home.target;
        self.yaw = self.home.yaw;
        self.pitch = self.home.pitch;
        self.distance = self.home.distance;
    }

    /// Move the home view so that a sphere of `radius` around `center` fills
    /// the view, keeping the current angles; the current view follows.
    pub fn frame(&mut self, center: [f32; 3], radius: f32) {
        let r = if radius.is_finite() && radius > 1e-9 {
            radius
        } else {
            1.0
        };
        let d = r / (0.5 * self.fov_y).sin() * 1.1;
        self.home.target = center;
        self.home.distance = d;
        self.target = center;
        self.distance = d;
    }

    /// Unit vector from the target to the eye.
    fn back(&self) -> Vector3<f32> {
        let (sy, cy) = self.yaw.sin_cos();
        let (sp, cp) = self.pitch.sin_cos();
        Vector3::new(cp * cy, cp * sy, sp)
    }

    /// Eye position.
    pub fn eye(&self) -> [f32; 3] {
        let e = Vector3::from(self.target) + self.back() * self.distance;
        [e.x, e.y, e.z]
    }

    /// Drag with the primary button: `delta` in points; a full width of
    /// 400 points turns the view by about 180°.
    pub fn rotate(&mut self, delta: [f32; 2]) {
        if !(delta[0].is_finite() && delta[1].is_finite()) {
            return;
        }
        self.yaw -= delta[0] * 0.008;
        self.pitch = (self.pitch + delta[1] * 0.008).clamp(-MAX_PITCH, MAX_PITCH);
    }

    /// Drag with the secondary button: the target point follows the cursor
    /// in the view plane. `view_side` is the view's smaller side in points
    /// (the one the field of view spans, [`Self::projection`]).
    pub fn pan(&mut self, delta: [f32; 2], view_side: f32) {
        if !(delta[0].is_finite() && delta[1].is_finite()) || view_side <= 0.0 {
            return;
        }
        let (right, up) = self.basis();
        let per_point = 2.0 * self.distance * (0.5 * self.fov_y).tan() / view_side;
        let t = Vector3::from(self.target) - right * (delta[0] * per_point)
            + up * (delta[1] * per_point);
        self.target = [t.x, t.y, t.z];
    }

    /// Pinch: a `factor` above 1 (fingers apart) zooms in by that factor.
    /// Not finite or not positive: nothing.
    pub fn zoom_by(&mut self, factor: f32) {
        if factor.is_finite() && factor > 0.0 && factor != 1.0 {
            self.distance = (self.distance / factor).clamp(1e-4, 1e4);
        }
    }

    /// Wheel: positive `scroll` (points) zooms in, by 10 % per 50 points.
    pub fn zoom(&mut self, scroll: f32) {
        if !scroll.is_finite() {
            return;
        }
        let f = (-scroll / 50.0 * 0.1f32.ln_1p()).exp();
        self.distance = (self.distance * f).clamp(1e-4, 1e4);
    }

    /// Camera right and up vectors in world space.
    fn basis(&self) -> (Vector3<f32>, Vector3<f32>) {
        let back = self.back();
        let right = Vector3::z().cross(&back).normalize();
        let up = back.cross(&right);
        (right, up)
    }

    /// World-to-view matrix (right-handed, camera looks down −z).
    pub fn view(&self) -> Matrix4<f32> {
        let eye = Point3::from(self.eye());
        let target = Point3::from(self.target);
        let (_, up) = self.basis();
        Matrix4::look_at_rh(&eye, &target, &up)
    }

    /// Perspective projection with depth in `[0, 1]`. The field of view
    /// spans the view's smaller side: vertically in a wide view, across in
    /// a tall one, so that what fills a wide view still fits a tall one
    /// (the 3-RPC's right leg was cut off in the robot view 335 points
    /// wide and 500 high).
    pub fn projection(&self, aspect: f32) -> Matrix4<f32> {
        let aspect = if aspect.is_finite() && aspect > 0.0 {
            aspect
        } else {
            1.0
        };
        let near = self.distance * 0.01;
        let far = self.distance * 100.0;
        let f = aspect.min(1.0) / (0.5 * self.fov_y).tan();
        let mut m = Matrix4::zeros();
        m[(0, 0)] = f / aspect;
        m[(1, 1)] = f;
        m[(2, 2)] = far / (near - far);
        m[(2, 3)] = near * far / (near - far);
        m[(3, 2)] = -1.0;
        m
    }

    /// `projection · view`.
    pub fn view_projection(&self, aspect: f32) -> Matrix4<f32> {
        self.projection(aspect) * self.view()
    }

    /// Screen position (points, origin top-left) of a world point in a view
    /// of `size` points, or `None` when the point is behind the eye or
    /// outside the depth range.
    pub fn project(&self, p: [f32; 3], size: [f32; 2]) -> Option<[f32; 2]> {
        let clip = self.view_projection(size[0] / size[1]) * Vector4::new(p[0], p[1], p[2], 1.0);
        if clip.w <= 1e-9 {
            return None;
        }
        let ndc = clip.xyz() / clip.w;
        if !(0.0..=1.0).contains(&ndc.z) {
            return None;
        }
        Some([(ndc.x + 1.0) * 0.5 * size[0], (1.0 - ndc.y) * 0.5 * size[1]])
    }
}

impl OrbitCamera {
    /// The ray through the screen point `s` (points, origin top-left) of a
    /// view of `size` points: its origin on the near plane and its unit
    /// direction, in world coordinates (`None` for a degenerate view). The
    /// inverse of [`Self::project`].
    pub fn ray(&self, s: [f32; 2], size: [f32; 2]) -> Option<([f64; 3], [f64; 3])> {
        if !(size[0] > 0.0 && size[1] > 0.0 && s[0].is_finite() && s[1].is_finite()) {
            return None;
        }
        let inv = self
            .view_projection(size[0] / size[1])
            .cast::<f64>()
            .try_inverse()?;
        let x = f64::from(s[0] / size[0]) * 2.0 - 1.0;
        let y = 1.0 - f64::from(s[1] / size[1]) * 2.0;
        let at = |z: f64| {
            let p = inv * Vector4::new(x, y, z, 1.0);
            (p.w.abs() > 1e-300).then(|| p.xyz() / p.w)
        };
        let (near, far) = (at(0.0)?, at(1.0)?);
        let d = (far - near).try_normalize(0.0)?;
        Some(([near.x, near.y, near.z], [d.x, d.y, d.z]))
    }
}

/// Distances (world units) and fields of view (rad) a camera may have.
const DISTANCE: (f32, f32) = (1e-4, 1e4);
const FOV: (f32, f32) = (0.087, 2.1);
/// Largest |coordinate| of a target, world units.
const MAX_TARGET: f32 = 1e4;

impl OrbitCamera {
    /// The camera with every field in its range: a non-finite or
    /// out-of-range value (from a settings file or a shared link) is
    /// replaced by the default camera's, a pitch is clamped short of the
    /// poles. Returns the names of the fields it replaced (none for a
    /// camera made by the UI).
    pub fn repaired(mut self) -> (Self, Vec<&'static str>) {
        let d = Self::default();
        let mut fixed = Vec::new();
        let target_ok = |t: [f32; 3]| t.iter().all(|v| v.is_finite() && v.abs() <= MAX_TARGET);
        let distance_ok = |v: f32| v.is_finite() && (DISTANCE.0..=DISTANCE.1).contains(&v);
        if !target_ok(self.target) {
            self.target = d.target;
            fixed.push("target");
        }
        if !self.yaw.is_finite() {
            self.yaw = d.yaw;
            fixed.push("yaw");
        }
        if !self.pitch.is_finite() {
            self.pitch = d.pitch;
            fixed.push("pitch");
        }
        self.pitch = self.pitch.clamp(-MAX_PITCH, MAX_PITCH);
        if !distance_ok(self.distance) {
            self.distance = d.distance;
            fixed.push("distance");
        }
        if !(self.fov_y.is_finite() && (FOV.0..=FOV.1).contains(&self.fov_y)) {
            self.fov_y = d.fov_y;
            fixed.push("field of view");
        }
        let h = &mut self.home;
        let home_ok = target_ok(h.target)
            && h.yaw.is_finite()
            && h.pitch.is_finite()
            && distance_ok(h.distance);
        if !home_ok {
            self.home = d.home;
            fixed.push("home view");
        } else {
            h.pitch = h.pitch.clamp(-MAX_PITCH, MAX_PITCH);
        }
        (self, fixed)
    }
}

impl Default for OrbitCamera {
    fn default() -> Self {
        Self::new([0.0, 0.0, 0.25], 1.9, 0.5, 0.35)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The ray through a pixel passes through every world point that
    /// projects to that pixel.
    /// A sphere framed by [`OrbitCamera::frame`] lies inside a wide view
    /// and inside a tall one (its outline's extreme points project within
    /// the view's bounds).
    #[test]
    fn a_framed_sphere_fits_wide_and_tall_views() {
        let mut c = OrbitCamera::new([0.0; 3], 1.0, 0.5, 0.35);
        c.frame([0.0, 0.0, 0.3], 0.4);
        for size in [[800.0, 400.0], [335.0, 500.0], [200.0, 900.0]] {
            let (right, up) = c.basis();
            for dir in [right, -right, up, -up] {
                let p = Vector3::new(0.0, 0.0, 0.3) + dir * 0.4;
                let s = c.project([p.x, p.y, p.z], size).unwrap();
                assert!(
                    (0.0..=size[0]).contains(&s[0]) && (0.0..=size[1]).contains(&s[1]),
                    "{size:?}: {s:?}"
                );
            }
        }
    }

    #[test]
    fn a_ray_inverts_the_projection() {
        let cam = OrbitCamera::new([0.1, -0.2, 0.3], 2.0, 0.7, 0.4);
        let size = [640.0, 400.0];
        for p in [[0.0f32, 0.0, 0.0], [0.3, 0.2, -0.1], [-0.4, 0.5, 0.6]] {
            let s = cam.project(p, size).unwrap();
            let (o, d) = cam.ray(s, size).unwrap();
            let w = [f64::from(p[0]), f64::from(p[1]), f64::from(p[2])];
            let v = [w[0] - o[0], w[1] - o[1], w[2] - o[2]];
            let along = v[0] * d[0] + v[1] * d[1] + v[2] * d[2];
            let off: f64 = (0..3)
                .map(|k| (v[k] - along * d[k]).powi(2))
                .sum::<f64>()
                .sqrt();
            assert!(along > 0.0 && off < 1e-4, "{p:?}: {off}");
        }
        assert!(cam.ray([1.0, 1.0], [0.0, 100.0]).is_none());
    }

    #[test]
    fn a_hand_written_camera_without_home_loads_with_its_view_as_home() {
        let c: OrbitCamera = serde_json::from_str(
            r#"{"yaw": 0.6, "pitch": 0.4, "distance": 2.0, "fov_y": 0.7, "target": [0, 0, 0.5]}"#,
        )
        .unwrap();
        let (c, fixed) = c.repaired();
        assert!(fixed.is_empty(), "{fixed:?}");
        let mut moved = c;
        moved.distance = 5.0;
        moved.reset();
        assert_eq!(moved, c);
        // Saved cameras keep their home through a round trip, in JSON (a
        // link) and in RON (eframe's saved state).
        let text = serde_json::to_string(&moved).unwrap();
        assert_eq!(serde_json::from_str::<OrbitCamera>(&text).unwrap(), c);
        let mut far = c;
        far.distance = 7.0;
        let ron_text = ron::to_string(&far).unwrap();
        assert_eq!(ron::from_str::<OrbitCamera>(&ron_text).unwrap(), far);
    }
    use approx::assert_relative_eq;

    fn cam() -> OrbitCamera {
        OrbitCamera::new([0.0, 0.0, 0.0], 2.0, 0.0, 0.0)
    }

    #[test]
    fn a_loaded_camera_is_repaired_field_by_field() {
        let good = OrbitCamera::new([0.1, 0.0, 0.2], 1.5, 0.3, 0.2);
        assert_eq!(good.repaired(), (good, vec![]));
        let mut bad = good;
        bad.distance = 0.0;
        bad.fov_y = 0.0;
        bad.yaw = f32::NAN;
        let (fixed, names) = bad.repaired();
        assert_eq!(names, vec!["yaw", "distance", "field of view"]);
        assert_eq!(fixed.target, good.target);
        assert_eq!(fixed.distance, OrbitCamera::default().distance);
        assert!(fixed.project([0.1, 0.0, 0.2], [100.0, 100.0]).is_some());
        for distance in [-1.0, 1e38, f32::INFINITY] {
            let mut c = good;
            c.distance = distance;
            assert_eq!(c.repaired().1, vec!["distance"], "{distance}");
        }
        let mut far = good;
        far.target = [1e30, 0.0, 0.0];
        assert_eq!(far.repaired().1, vec!["target"]);
    }

    #[test]
    fn target_projects_to_the_centre() {
        let c = OrbitCamera::new([0.1, -0.2, 0.3], 1.5, 0.7, 0.4);
        let p = c.project([0.1, -0.2, 0.3], [800.0, 600.0]).unwrap();
        assert_relative_eq!(p[0], 400.0, epsilon = 1e-3);
        assert_relative_eq!(p[1], 300.0, epsilon = 1e-3);
    }

    #[test]
    fn projection_matches_the_pinhole_model() {
        // Eye at (2, 0, 0) looking at the origin, z up: world +y is screen
        // right. A point at height h on the target plane lands f·h/d above
        // the centre, f = (H/2) / tan(fov/2).
        let c = cam();
        let size = [600.0, 600.0];
        let h = 0.3;
        let p = c.project([0.0, 0.0, h], size).unwrap();
        let f = 300.0 / (0.5 * c.fov_y).tan();
        assert_relative_eq!(p[0], 300.0, epsilon = 1e-3);
        assert_relative_eq!(p[1], 300.0 - f * h / 2.0, epsilon = 1e-2);
        let q = c.project([0.0, 0.3, 0.0], size).unwrap();
        assert_relative_eq!(q[0], 300.0 + f * 0.3 / 2.0, epsilon = 1e-2);
    }

    #[test]
    fn depth_is_in_zero_one_and_points_behind_are_rejected() {
        let c = cam();
        let vp = c.view_projection(1.0);
        let near = vp * Vector4::new(2.0 - c.distance * 0.01, 0.0, 0.0, 1.0);
        let far = vp * Vector4::new(2.0 - c.distance * 100.0, 0.0, 0.0, 1.0);
        assert_relative_eq!(near.z / near.w, 0.0, epsilon = 1e-5);
        assert_relative_eq!(far.z / far.w, 1.0, epsilon = 1e-4);
        assert!(c.project([3.0, 0.0, 0.0], [100.0, 100.0]).is_none());
    }

    #[test]
    fn rotate_keeps_distance_and_clamps_pitch() {
        let mut c = cam();
        c.rotate([120.0, 10_000.0]);
        let e = Vector3::from(c.eye());
        assert_relative_eq!(e.norm(), 2.0, epsilon = 1e-5);
        assert!(c.pitch <= MAX_PITCH);
        c.rotate([f32::NAN, 0.0]);
        assert!(c.yaw.is_finite());
    }

    #[test]
    fn pan_moves_the_target_with_the_cursor() {
        let mut c = cam();
        let size = [600.0, 600.0];
        let before = c.project([0.0, 0.0, 0.0], size).unwrap();
        c.pan([30.0, -20.0], 600.0);
        let after = c.project([0.0, 0.0, 0.0], size).unwrap();
        // The world origin moves with the cursor.
        assert_relative_eq!(after[0] - before[0], 30.0, epsilon = 1e-2);
        assert_relative_eq!(after[1] - before[1], -20.0, epsilon = 1e-2);
        // A tall view: its width is the side the field of view spans.
        let mut c = cam();
        let size = [300.0, 600.0];
        let before = c.project([0.0, 0.0, 0.0], size).unwrap();
        c.pan([30.0, -20.0], 300.0);
        let after = c.project([0.0, 0.0, 0.0], size).unwrap();
        assert_relative_eq!(after[0] - before[0], 30.0, epsilon = 1e-2);
        assert_relative_eq!(after[1] - before[1], -20.0, epsilon = 1e-2);
    }

    #[test]
    fn a_pinch_zooms_by_its_factor_and_ignores_nonsense() {
        let mut c = cam();
        let d = c.distance;
        c.zoom_by(2.0);
        assert!((c.distance - d / 2.0).abs() < 1e-6 * d);
        for bad in [0.0, -1.0, f32::NAN, f32::INFINITY] {
            c.zoom_by(bad);
            assert!((c.distance - d / 2.0).abs() < 1e-6 * d, "{bad}");
        }
        c.zoom_by(1e-30);
        assert_eq!(c.distance, 1e4);
    }

    #[test]
    fn zoom_and_reset() {
        let mut c = cam();
        c.zoom(50.0);
        assert_relative_eq!(c.distance, 2.0 / 1.1, epsilon = 1e-5);
        c.zoom(-50.0);
        assert_relative_eq!(c.distance, 2.0, epsilon = 1e-5);
        c.rotate([50.0, 50.0]);
        c.pan([5.0, 5.0], 100.0);
        c.reset();
        assert_eq!(c, cam());
    }

    #[test]
    fn frame_fits_a_sphere() {
        let mut c = cam();
        c.frame([1.0, 2.0, 3.0], 0.5);
        let size = [500.0, 500.0];
        // The sphere's silhouette stays inside the view.
        let (right, up) = c.basis();
        for d in [right, -right, up, -up] {
            let p = Vector3::new(1.0, 2.0, 3.0) + d * 0.5;
            let s = c.project([p.x, p.y, p.z], size).unwrap();
            assert!(s[0] > 0.0 && s[0] < 500.0 && s[1] > 0.0 && s[1] < 500.0);
        }
        c.frame([0.0; 3], f32::NAN);
        assert!(c.distance.is_finite());
    }
}
