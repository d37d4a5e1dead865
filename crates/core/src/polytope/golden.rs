//! The zonotope's outputs to the last bit, against digests recorded from
//! an earlier implementation (`golden.txt`): a change of data layout or
//! of allocation must not move a single bit of a volume, an index, a
//! vertex, a sign vector, a facet or a mesh. Rewrite the digests with
//! `UPDATE_GOLDEN=1 cargo test -p manipulab-core golden` only for a
//! change that means to move the numbers, and say why in its commit.

use super::{P3, Zonotope};

/// A small deterministic generator (xorshift64*), so the cases do not
/// depend on a crate's version.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }
    /// Uniform in [−1, 1).
    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }
    fn below(&mut self, n: u64) -> u64 {
        self.next() % n
    }
    fn vec(&mut self, dim: usize, scale: f64) -> P3 {
        let mut v = [0.0; 3];
        for x in v.iter_mut().take(dim) {
            *x = scale * self.unit();
        }
        v
    }
}

/// FNV-1a over bytes.
fn fnv(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3)
    })
}

/// The cases: random zonotopes of every dimension and kind the code has
/// paths for (general position, parallel and coplanar generators, zero
/// generators, rank-deficient sets, scales far from 1, origin outside).
fn cases() -> Vec<Zonotope> {
    let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
    let mut out = Vec::new();
    for case in 0..400u64 {
        let dim = match case % 8 {
            0 => 1,
            1 | 2 => 2,
            _ => 3,
        };
        let n = 1 + rng.below(9) as usize;
        let scale = [1.0, 1e-6, 1e6, 0.3][rng.below(4) as usize];
        let mut g: Vec<P3> = (0..n).map(|_| rng.vec(dim, scale)).collect();
        match rng.below(6) {
            // A scaled copy of another generator (parallel pair).
            0 if n >= 2 => {
                let k = rng.below(n as u64) as usize;
                let s = 2.0 * rng.unit();
                let src = g[(k + 1) % n];
                g[k] = [s * src[0], s * src[1], s * src[2]];
            }
            // Several generators in one plane (a zonogon facet).
            1 if dim == 3 && n >= 4 => {
                let a = g[0];
                let b = g[1];
                for gk in g.iter_mut().take(n.min(5)).skip(2) {
                    let (s, t) = (rng.unit(), rng.unit());
                    *gk = [
                        s * a[0] + t * b[0],
                        s * a[1] + t * b[1],
                        s * a[2] + t * b[2],
                    ];
                }
            }
            // A zero generator.
            2 => g[rng.below(n as u64) as usize] = [0.0; 3],
            // Every generator in one plane or on one line (rank < dim).
            3 if dim >= 2 => {
                for gk in &mut g {
                    gk[dim - 1] = 0.0;
                }
            }
            _ => {}
        }
        // Origin inside, near a facet, or outside.
        let far = [0.0, 0.1, 3.0][rng.below(3) as usize];
        let centre = rng.vec(dim, scale * far);
        if let Ok(z) = Zonotope::new(dim, centre, g) {
            out.push(z);
        }
    }
    // The paper's mixed polytope at random reachable poses, and its parts.
    let r = crate::robots::rpc3::Rpc3::default();
    let a = crate::robots::rpc3::Actuation::Mixed;
    let lim = a.default_limits();
    let mut found = 0;
    while found < 60 {
        let p = [0.1 * rng.unit(), 0.1 * rng.unit(), 0.5 + 0.1 * rng.unit()];
        let Ok(m) = r.velocity_model(p, a, &lim) else {
            continue;
        };
        let Ok(z) = m.mixed_polytope() else { continue };
        found += 1;
        if let Ok(xy) = z.project(&[0, 1]) {
            out.push(xy);
        }
        out.push(z);
    }
    out
}

/// One line per case: its index and the digest of every output.
fn digests() -> String {
    let mut s = String::new();
    for (i, z) in cases().iter().enumerate() {
        let mut text = serde_json::to_string(&z.summary()).unwrap_or_default();
        text += &serde_json::to_string(&z.volume().to_bits()).unwrap_or_default();
        text += &serde_json::to_string(&z.boundary()).unwrap_or_default();
        text += &serde_json::to_string(&z.mesh()).unwrap_or_default();
        s += &format!("{i} {:016x}\n", fnv(text.as_bytes()));
    }
    s
}

#[test]
#[allow(clippy::panic, clippy::expect_used)]
fn the_zonotope_gives_the_recorded_bits() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/src/polytope/golden.txt");
    let now = digests();
    if std::env::var_os("UPDATE_GOLDEN").is_some() {
        std::fs::write(path, &now).expect("write golden.txt");
        return;
    }
    let then = std::fs::read_to_string(path).expect("golden.txt");
    assert_eq!(now.lines().count(), then.lines().count(), "case count");
    let moved: Vec<&str> = now
        .lines()
        .zip(then.lines())
        .filter(|(a, b)| a != b)
        .map(|(a, _)| a.split(' ').next().unwrap_or(a))
        .collect();
    assert!(moved.is_empty(), "the outputs of cases {moved:?} moved");
}
