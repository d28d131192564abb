//! `labs bench glossy_reflections`'s study of filtered importance sampling:
//! where FIS's error against the quadrature comes from. Each of its
//! approximations is changed on its own, on the GPU (`fis_study.frag`, the
//! solution's GGX lobe): the bias added to the level (the paper's 1, others),
//! the source pyramid (GL's box filter, or each texel the solid-angle-weighted
//! mean of the source texels under it), the texel solid angle `Ω_p` (a face's
//! mean, or the texel's own at the sample). Then, on the CPU, the filter FIS
//! assumes: each sample's radiance the exact mean over a cone of the sample's
//! solid angle `Ω_s` (times `4^bias`), the floor of what any pyramid can give.
//! Every error is the mean over levels 1-5 of a level's mean relative error
//! against the quadrature, over the same texels ([`subset`]).

use super::render::{self, cube_levels, Filter};
use super::truth::{self, Lobe, Source};
use super::Tasks;
use crate::core::owned;
use crate::envmap::directions::cube_direction;
use crate::grading::Failure;
use crate::table::Table;
use crate::{err, Context, Result};
use glam::{DVec2, DVec3};
use glow::HasContext;
use std::path::Path;

/// The sample counts of the study.
pub const COUNTS: [u32; 7] = [8, 16, 32, 64, 128, 256, 1024];
/// The biases tried: the paper's 1 and four others.
const BIASES: [f32; 5] = [-1.0, -0.5, 0.0, 0.5, 1.0];
/// At most this many texels a level are compared (every `k`-th, evenly), so
/// that the CPU's exact-cone estimator stays within seconds.
const PER_LEVEL: usize = 256;

/// The source's MIP levels.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Pyramid {
    /// `glGenerateMipmap` of the environment_mapping solution's upload: each
    /// texel the plain mean of the four under it.
    Box,
    /// Each texel the mean of the level-0 texels under it weighted by their
    /// exact solid angles: the mean radiance over its solid angle, which FIS
    /// assumes a level's texel holds.
    SolidAngle,
}

/// One way of choosing and reading a sample's level.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Variant {
    pub bias: f32,
    pub pyramid: Pyramid,
    pub per_texel: bool,
}

impl Variant {
    /// The paper's: its bias of 1, GL's pyramid, the mean `Ω_p`.
    pub const PAPER: Variant = Variant {
        bias: 1.0,
        pyramid: Pyramid::Box,
        per_texel: false,
    };
    /// The lab's task 4: the paper's with the bias this study measures best.
    pub const LAB: Variant = Variant {
        bias: truth::FIS_BIAS as f32,
        ..Variant::PAPER
    };

    pub fn name(&self) -> String {
        format!(
            "FIS, bias {:+.1}, {} pyramid, {} texel solid angle",
            self.bias,
            match self.pyramid {
                Pyramid::Box => "box",
                Pyramid::SolidAngle => "solid-angle",
            },
            if self.per_texel { "per-texel" } else { "mean" }
        )
    }
}

/// The texels compared at each level: every `k`-th of level `level`'s
/// `6 · m²`, at most [`PER_LEVEL`] of them.
pub fn subset(size: u32, level: u32) -> Vec<usize> {
    let m = (size >> level).max(1) as usize;
    let all = 6 * m * m;
    let step = all.div_ceil(PER_LEVEL);
    (0..all).step_by(step).collect()
}

/// Mean over levels 1 to `levels - 1` of each level's mean relative error of
/// `got` against `want` on [`subset`].
pub fn error(got: &[Vec<f32>], want: &[Vec<f32>], size: u32, floor: f64) -> f64 {
    let levels = want.len();
    let rgb =
        |v: &[f32], i: usize| DVec3::new(v[3 * i] as f64, v[3 * i + 1] as f64, v[3 * i + 2] as f64);
    let mut sum = 0.0;
    for k in 1..levels {
        let texels = subset(size, k as u32);
        let e: f64 = texels
            .iter()
            .map(|&i| truth::relative_error(rgb(&got[k], i), rgb(&want[k], i), floor))
            .sum();
        sum += e / texels.len() as f64;
    }
    sum / (levels - 1) as f64
}

/// The source pyramid of `faces` (`size`² RGB) by [`Pyramid::SolidAngle`],
/// every level down to 1², as a cube map with trilinear, seamless filtering.
fn solid_angle_pyramid(gl: &Context, source: &Source) -> Result<owned::Texture> {
    let size = source.size;
    let levels = size.ilog2() + 1;
    let m = size as usize;
    let cube = cube_levels(gl, size, levels, glow::RGBA16F, |level, face, side| {
        let (side, k) = (side as usize, 1usize << level);
        let mut out = Vec::with_capacity(side * side * 4);
        for j in 0..side {
            for i in 0..side {
                let (mut sum, mut area) = (DVec3::ZERO, 0.0);
                for y in j * k..(j + 1) * k {
                    for x in i * k..(i + 1) * k {
                        let (_, a, c) = source.texels[(face as usize * m + y) * m + x];
                        sum += c * a;
                        area += a;
                    }
                }
                out.extend((sum / area).as_vec3().extend(1.0).to_array());
            }
        }
        Some(out)
    })
    .map_err(|f| err!("{}", f.message()))?;
    render::trilinear(gl);
    // SAFETY: plain state on the current context.
    unsafe { gl.bind_texture(glow::TEXTURE_CUBE_MAP, None) };
    Ok(cube)
}

/// The levels of a prefilter of `source` by `variant` (`None`: plain
/// importance sampling, every sample at level 0), `samples` a texel.
fn prefiltered(
    gl: &Context,
    (tasks, glsl): (&dyn Tasks, &Path),
    source: glow::Texture,
    variant: Option<Variant>,
    (samples, size, levels): (u32, u32, u32),
) -> std::result::Result<Vec<Vec<f32>>, Failure> {
    let filter = Filter {
        lobe: Lobe::Ggx,
        samples,
        filtered: variant.is_some(),
        size,
        levels,
    };
    let map = match variant {
        None => render::prefilter(gl, tasks, glsl, source, filter)?,
        Some(v) => {
            let uniforms = move |p: &crate::core::Program| {
                p.set_f32("u_bias", v.bias);
                p.set_i32("u_per_texel", i32::from(v.per_texel));
            };
            let frag = "glossy_reflections/fis_study.frag";
            render::prefilter_by(gl, tasks, glsl, source, filter, (frag, &uniforms))?
        }
    };
    Ok(render::read_levels(gl, map.raw, size, levels))
}

/// The mean radiance over the cone about `l` of solid angle `omega` (level-0
/// texels whose centres it holds, weighted by their solid angles); the texel
/// `l` falls in where the cone holds no centre.
fn cone_mean(source: &Source, l: DVec3, omega: f64) -> DVec3 {
    let cos = 1.0 - (omega / (2.0 * std::f64::consts::PI)).min(2.0);
    let (mut sum, mut area) = (DVec3::ZERO, 0.0);
    for (d, a, c) in &source.texels {
        if d.dot(l) >= cos {
            sum += *c * *a;
            area += a;
        }
    }
    if area > 0.0 {
        sum / area
    } else {
        source.nearest(l)
    }
}

/// The CPU's FIS with the filter it assumes ([`cone_mean`] of `Ω_s · 4^bias`),
/// `count` samples, on [`subset`]'s texels of each level (the others zero).
fn cone_fis(source: &Source, levels: u32, count: u32, bias: f64) -> Vec<Vec<f32>> {
    let size = source.size;
    (0..levels)
        .map(|k| {
            let m = (size >> k).max(1) as usize;
            let roughness = k as f64 / (levels - 1) as f64;
            let texels = subset(size, k);
            let values = truth::parallel_map(texels.len(), |t| {
                let index = texels[t];
                let (f, rest) = (index / (m * m), index % (m * m));
                let st = DVec2::new((rest % m) as f64 + 0.5, (rest / m) as f64 + 0.5) / m as f64;
                let r = cube_direction(f, st).normalize();
                if roughness == 0.0 {
                    return source.nearest(r);
                }
                let (mut sum, mut total) = (DVec3::ZERO, 0.0);
                for s in 0..count {
                    let u = truth::hammersley(s, count);
                    let (l, pdf) = truth::lobe_sample(u, Lobe::Ggx, roughness, r, r);
                    let c = r.dot(l);
                    if c <= 0.0 {
                        continue;
                    }
                    let omega = 4f64.powf(bias) / (count as f64 * pdf);
                    sum += cone_mean(source, l, omega) * c;
                    total += c;
                }
                if total > 0.0 {
                    sum / total
                } else {
                    DVec3::ZERO
                }
            });
            let mut out = vec![0f32; 6 * m * m * 3];
            for (&i, v) in texels.iter().zip(&values) {
                out[3 * i..3 * i + 3].copy_from_slice(&v.as_vec3().to_array());
            }
            out
        })
        .collect()
}

/// Each method's error by samples, and the lines the summary prints.
pub struct Study {
    pub rows: Vec<(String, u32, f64)>,
    pub lines: Vec<String>,
}

/// The study on environment `name`: `source` its level-0 texels, `cube` the
/// environment_mapping solution's upload of them (GL's pyramid), `want` the
/// quadrature's levels, `floor` the relative errors' floor.
#[allow(clippy::too_many_arguments)]
pub fn run(
    gl: &Context,
    side: (&dyn Tasks, &Path),
    name: &str,
    source: &Source,
    cube: glow::Texture,
    want: &[Vec<f32>],
    floor: f64,
    table: &mut Table,
) -> Result<Study> {
    let (size, levels) = (source.size, want.len() as u32);
    let solid = solid_angle_pyramid(gl, source)?;
    let mut rows: Vec<(String, u32, f64)> = vec![];
    let curve = |label: String, variant: Option<Variant>, rows: &mut Vec<_>| -> Result<()> {
        let tex = match variant.map(|v| v.pyramid) {
            Some(Pyramid::SolidAngle) => solid.raw,
            _ => cube,
        };
        for &n in &COUNTS {
            let got = prefiltered(gl, side, tex, variant, (n, size, levels))
                .map_err(|f| err!("{}", f.message()))?;
            rows.push((label.clone(), n, error(&got, want, size, floor)));
        }
        Ok(())
    };
    curve("plain IS".into(), None, &mut rows)?;
    for pyramid in [Pyramid::Box, Pyramid::SolidAngle] {
        for per_texel in [false, true] {
            for bias in BIASES {
                let v = Variant {
                    bias,
                    pyramid,
                    per_texel,
                };
                curve(v.name(), Some(v), &mut rows)?;
            }
        }
    }
    drop(solid);
    let cone_biases = [-0.5, 0.0, 0.5];
    for bias in cone_biases {
        let label = format!("FIS, bias {bias:+.1}, exact cone of Ω_s (CPU)");
        let got = cone_fis(source, levels, 32, bias);
        rows.push((label, 32, error(&got, want, size, floor)));
    }
    for (label, n, e) in &rows {
        table.row(vec![
            name.into(),
            label.clone(),
            n.to_string(),
            format!("{e:.5}"),
        ]);
    }
    let lines = summary(name, &rows);
    Ok(Study { rows, lines })
}

/// The error of `label` at `n` samples.
fn at(rows: &[(String, u32, f64)], label: &str, n: u32) -> f64 {
    rows.iter()
        .find(|r| r.0 == label && r.1 == n)
        .map_or(f64::NAN, |r| r.2)
}

/// The fewest samples with which `label` reaches `goal`, if any.
fn reaches(rows: &[(String, u32, f64)], label: &str, goal: f64) -> Option<u32> {
    rows.iter()
        .filter(|r| r.0 == label && r.2 <= goal)
        .map(|r| r.1)
        .min()
}

/// The samples plain IS needs for `error`, interpolated in log-log between
/// its counts (`None` past its largest).
fn plain_samples_for(rows: &[(String, u32, f64)], error: f64) -> Option<f64> {
    let plain: Vec<(f64, f64)> = COUNTS
        .iter()
        .map(|&n| (n as f64, at(rows, "plain IS", n)))
        .collect();
    if error >= plain[0].1 {
        return Some(plain[0].0);
    }
    plain.windows(2).find_map(|w| {
        let ((n0, e0), (n1, e1)) = (w[0], w[1]);
        (e1 <= error && error <= e0).then(|| {
            let t = (error.ln() - e0.ln()) / (e1.ln() - e0.ln());
            (n0.ln() + t * (n1.ln() - n0.ln())).exp()
        })
    })
}

/// The study's conclusions on one environment, in words.
fn summary(name: &str, rows: &[(String, u32, f64)]) -> Vec<String> {
    let pct = |e: f64| format!("{:.2} %", e * 100.0);
    let goal = at(rows, "plain IS", 1024);
    let (paper, lab) = (Variant::PAPER.name(), Variant::LAB.name());
    let best = |filter: &dyn Fn(&str) -> bool| least_at_32(rows, filter);
    let bias_only = best(&|l| is_gpu_fis(l) && l.contains("box pyramid, mean"));
    let pyramid = best(&|l| is_gpu_fis(l) && l.contains(", mean"));
    let all_gpu = best(&is_gpu_fis);
    let cone = best(&|l| l.ends_with("(CPU)"));
    let mut lines = vec![format!(
        "{name}, FIS's error at 32 samples, each change added to the last (mean over levels 1-5; the goal, plain IS at 1024 samples: {}): plain IS {}; the paper's FIS (bias +1, GL's box pyramid, mean Ω_p) {}; the best bias ({}) {}; and the best pyramid ({}) {}; and the best Ω_p ({}) {}; the filter FIS assumes, exact cones on the CPU ({}) {}",
        pct(goal),
        pct(at(rows, "plain IS", 32)),
        pct(at(rows, &paper, 32)),
        bias_only.0, pct(bias_only.1),
        pyramid.0, pct(pyramid.1),
        all_gpu.0, pct(all_gpu.1),
        cone.0, pct(cone.1),
    )];
    lines.push(shares(name, rows, goal, cone.1));
    for (who, label) in [
        ("the paper's", paper),
        ("the lab's", lab),
        ("the best", all_gpu.0),
    ] {
        let matched = reaches(rows, &label, goal)
            .map_or("never up to 1024 samples".to_string(), |n| {
                format!("with {n} samples")
            });
        let equal = plain_samples_for(rows, at(rows, &label, 32))
            .map_or("more than 1024".to_string(), |n| format!("{n:.0}"));
        lines.push(format!(
            "{name}, {who} ({label}): reaches the goal {matched}; at 32 samples its error is plain IS's at {equal} samples"
        ));
    }
    lines
}

/// FIS's error at 32 samples by cause, whatever the order the changes are
/// made in: each of the three changes from the paper's variant to the best
/// one (the bias +1 to the lab's, GL's box pyramid to the solid-angle one, the
/// mean `Ω_p` to the texel's own) gets its Shapley share of the error it
/// removes, the mean of what it removes over the six orders (Shapley, "A
/// value for n-person games", 1953); what is left is split into what the
/// GPU's approximations still add over the exact cones (`cone`, the filter
/// FIS assumes), the exact cones' own error at 32 samples over the goal's,
/// and the goal (`goal`, plain IS at 1024 samples).
fn shares(name: &str, rows: &[(String, u32, f64)], goal: f64, cone: f64) -> String {
    let pct = |e: f64| format!("{:.2} %", e * 100.0);
    // `v(set)`: the error with the changes of `set` (bits: bias, pyramid, Ω_p).
    let v = |set: u8| {
        let variant = Variant {
            bias: if set & 1 != 0 {
                Variant::LAB.bias
            } else {
                Variant::PAPER.bias
            },
            pyramid: if set & 2 != 0 {
                Pyramid::SolidAngle
            } else {
                Pyramid::Box
            },
            per_texel: set & 4 != 0,
        };
        at(rows, &variant.name(), 32)
    };
    // The weight of a set of `k` others in a player's mean over orders: k!(2-k)!/3!.
    let weight = |k: u32| [2.0, 1.0, 2.0][k as usize] / 6.0;
    let share = |i: u8| {
        (0u8..8)
            .filter(|s| s & (1 << i) == 0)
            .map(|s| weight(s.count_ones()) * (v(s) - v(s | 1 << i)))
            .sum::<f64>()
    };
    let (paper, all) = (v(0), v(7));
    format!(
        "{name}, FIS's error at 32 samples by cause (Shapley shares of the three changes, the mean over their six orders): the paper's {}; the bias +1 → {:+.1} removes {}, the solid-angle pyramid {}, the per-texel Ω_p {}; left {}: the GPU's MIP levels over the exact cones {}, the exact cones' error at 32 samples over the goal {}, the goal (plain IS at 1024 samples) {}",
        pct(paper),
        Variant::LAB.bias,
        pct(share(0)),
        pct(share(1)),
        pct(share(2)),
        pct(all),
        pct(all - cone),
        pct(cone - goal),
        pct(goal),
    )
}

/// A row of one of the GPU's FIS variants.
fn is_gpu_fis(label: &str) -> bool {
    label.starts_with("FIS") && !label.ends_with("(CPU)")
}

/// The row among those `filter` keeps with the least error at 32 samples:
/// its label and error.
fn least_at_32(rows: &[(String, u32, f64)], filter: &dyn Fn(&str) -> bool) -> (String, f64) {
    rows.iter()
        .filter(|r| r.1 == 32 && filter(&r.0))
        .min_by(|a, b| a.2.total_cmp(&b.2))
        .map(|r| (r.0.clone(), r.2))
        .unwrap_or_default()
}

/// The GPU variant with the least error at 32 samples.
pub fn best_at_32(rows: &[(String, u32, f64)]) -> String {
    least_at_32(rows, &is_gpu_fis).0
}
