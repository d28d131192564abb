//! A fixed-seed generator (SplitMix64) so every run draws the same cases, and
//! the seed that chooses which cases the probes draw.

use glam::{Vec2, Vec3};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::OnceLock;

/// The variable that chooses the probes' random cases: unset or `0`, the
/// public cases that every copy of the labs draws; any other value, a draw of
/// its own (the server's hidden tests: one seed per submission, written into
/// its results so that a regrade draws the same). A value that is not a
/// number is hashed, so any word is a seed.
pub const SEED_VARIABLE: &str = "LABS_SEED";

/// The seed of this process's cases (see [`SEED_VARIABLE`]), read once.
pub fn case_seed() -> u64 {
    static SEED: OnceLock<u64> = OnceLock::new();
    *SEED.get_or_init(|| std::env::var(SEED_VARIABLE).map_or(0, |v| parse_seed(&v)))
}

/// A seed as `--seed` and [`SEED_VARIABLE`] take it: a number, or any other
/// text hashed (FNV-1a).
pub fn parse_seed(text: &str) -> u64 {
    text.trim().parse().unwrap_or_else(|_| {
        let mut h = crate::grading::cache::Fnv::new();
        h.str(text.trim());
        h.0
    })
}

/// Set by [`Rng::cases`]: whether this process drew a case from the seed.
static DREW: AtomicBool = AtomicBool::new(false);

/// Whether this process has drawn any case from the seed: a grading worker
/// that has not (it runs one probe) gives the same outcome at every seed.
pub fn drew_cases() -> bool {
    DREW.load(Ordering::Relaxed)
}

pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Self {
        Self(seed)
    }

    /// The generator of a probe's random cases, its stream `stream` of this
    /// process's [`case_seed`]: at seed 0, `Rng::new(stream)` itself.
    pub fn cases(stream: u64) -> Self {
        DREW.store(true, Ordering::Relaxed);
        match case_seed() {
            0 => Self(stream),
            seed => {
                let mut mixed = Self(seed ^ stream.rotate_left(29));
                Self(mixed.next_u64())
            }
        }
    }

    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in `[0, 1)`.
    pub fn f32(&mut self) -> f32 {
        (self.next_u64() >> 40) as f32 / (1u64 << 24) as f32
    }

    pub fn range(&mut self, lo: f32, hi: f32) -> f32 {
        lo + (hi - lo) * self.f32()
    }

    pub fn below(&mut self, n: usize) -> usize {
        (self.next_u64() % n as u64) as usize
    }

    pub fn vec2(&mut self, lo: f32, hi: f32) -> Vec2 {
        Vec2::new(self.range(lo, hi), self.range(lo, hi))
    }

    pub fn vec3(&mut self, lo: f32, hi: f32) -> Vec3 {
        Vec3::new(self.range(lo, hi), self.range(lo, hi), self.range(lo, hi))
    }

    /// Uniform in the box from `lo` to `hi`, drawn x, then y, then z.
    pub fn in_box(&mut self, lo: Vec3, hi: Vec3) -> Vec3 {
        Vec3::new(
            self.range(lo.x, hi.x),
            self.range(lo.y, hi.y),
            self.range(lo.z, hi.z),
        )
    }

    /// Uniform on the unit sphere.
    pub fn unit(&mut self) -> Vec3 {
        let z = self.range(-1.0, 1.0);
        let phi = self.range(0.0, std::f32::consts::TAU);
        let r = (1.0 - z * z).max(0.0).sqrt();
        Vec3::new(r * phi.cos(), r * phi.sin(), z)
    }
}
