//! The normal_map_generation lab's tasks as tools, on the user's own files:
//! `labs normal-map` (height image to normal map) and `labs bake` (high-poly to
//! low-poly). Bad input is an error naming the file, or a warning with counts.

use framework::geometry::remesh;
use framework::labs::normal_map_generation::chain::{self, CageSize};
use framework::labs::normal_map_generation::{height, Border, Convention, HeightParams, Kernel};
use std::path::{Path, PathBuf};

#[derive(clap::Args)]
pub struct NormalMapArgs {
    /// A grey height image (PNG or JPEG; 8 or 16 bits). Black is low, white is high.
    image: PathBuf,
    /// Where to write the normal map (PNG).
    #[arg(long)]
    out: PathBuf,
    /// `sobel` or `central`.
    #[arg(long, default_value = "sobel", value_parser = parse_kernel)]
    kernel: Kernel,
    /// `wrap` (a tiling texture) or `clamp`.
    #[arg(long, default_value = "wrap", value_parser = parse_border)]
    border: Border,
    /// The height of white, in texels.
    #[arg(long, default_value_t = 8.0)]
    strength: f32,
    /// Store green down (DirectX, Unreal) instead of up (OpenGL, Blender, Unity).
    #[arg(long)]
    directx: bool,
    /// Use the reference solution's tasks instead of your exercise's.
    #[arg(long)]
    solution: bool,
}

#[derive(clap::Args)]
pub struct BakeArgs {
    /// The high-poly mesh (OBJ): the normals baked; `scan` (when no such file is
    /// here) for the lab's own scan, 58,784 triangles.
    high: PathBuf,
    /// Folder for tangent.png, object.png, misses.png, report.txt and, when the
    /// low-poly is made here, low.obj (the map's mesh, with its UVs).
    #[arg(long)]
    out: PathBuf,
    /// Your own low-poly (OBJ with texture coordinates), kept with its UVs;
    /// without it the high-poly is simplified and unwrapped here.
    #[arg(long)]
    low: Option<PathBuf>,
    /// The low-poly's triangle count, as a fraction of the high-poly's (`1%`,
    /// `0.3%`, `0.01`) or a number (`600`).
    #[arg(long, default_value = "1%", value_parser = parse_triangles)]
    triangles: Amount,
    /// Map size, WIDTHxHEIGHT (square when the atlas is made here).
    #[arg(long, default_value = "1024x1024", value_parser = crate::parse_size)]
    size: (u32, u32),
    /// How far the cage stands off the low-poly, both ways, along its averaged
    /// normals: in the meshes' units (`0.05`), of the high-poly's bounding-box
    /// diagonal (`1%`), or `auto`: three times the simplifier's error, 1% for your own low-poly.
    #[arg(long, default_value = "auto", value_parser = parse_cage)]
    cage: CageSize,
    /// Empty texels round each chart of the atlas made here (charts twice as far apart).
    #[arg(long, default_value_t = 4)]
    padding: u32,
    /// Rounds of dilation past the UV islands' edges: 2^(k+1) keep mip levels 0 to k clean.
    #[arg(long, default_value_t = 32)]
    dilation: u32,
    /// Use the reference solution's tasks instead of your exercise's.
    #[arg(long)]
    solution: bool,
}

/// A count or a fraction of another.
#[derive(Clone, Copy, Debug)]
pub enum Amount {
    Count(usize),
    Fraction(f64),
}

/// `12%` or `0.12` (a fraction) and `600` (a count).
fn parse_triangles(s: &str) -> Result<Amount, String> {
    let bad = || {
        format!("`{s}` is not a triangle count (600) or a fraction of the high-poly's (1%, 0.01)")
    };
    if let Some(p) = s.strip_suffix('%') {
        let f: f64 = p.trim().parse().map_err(|_| bad())?;
        return (f > 0.0 && f <= 100.0)
            .then_some(Amount::Fraction(f / 100.0))
            .ok_or_else(bad);
    }
    if let Ok(n) = s.parse::<usize>() {
        return (n > 0).then_some(Amount::Count(n)).ok_or_else(bad);
    }
    let f: f64 = s.parse().map_err(|_| bad())?;
    (f > 0.0 && f <= 1.0)
        .then_some(Amount::Fraction(f))
        .ok_or_else(bad)
}

/// `auto`, `1%` (of the bounding box's diagonal) or `0.05` (units).
fn parse_cage(s: &str) -> Result<CageSize, String> {
    if s == "auto" {
        return Ok(CageSize::Auto);
    }
    let bad = || {
        format!("`{s}` is not a cage distance above 0: `auto`, in units (0.05) or of the bounding box's diagonal (1%)")
    };
    let (number, fraction) = match s.strip_suffix('%') {
        Some(p) => (p.trim(), true),
        None => (s, false),
    };
    let v: f32 = number.parse().map_err(|_| bad())?;
    if !(v.is_finite() && v > 0.0) {
        return Err(bad());
    }
    Ok(if fraction {
        CageSize::Fraction(v / 100.0)
    } else {
        CageSize::Units(v)
    })
}

fn parse_kernel(s: &str) -> Result<Kernel, String> {
    match s {
        "sobel" => Ok(Kernel::Sobel),
        "central" => Ok(Kernel::Central),
        _ => Err(format!("`{s}` is not a kernel: sobel or central")),
    }
}

fn parse_border(s: &str) -> Result<Border, String> {
    match s {
        "wrap" => Ok(Border::Wrap),
        "clamp" => Ok(Border::Clamp),
        _ => Err(format!("`{s}` is not a border rule: wrap or clamp")),
    }
}

fn save(img: &image::RgbaImage, path: &Path) -> Result<(), String> {
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    }
    height::save_rows_up(img, path)?;
    println!("{}", path.display());
    Ok(())
}

pub fn normal_map(a: &NormalMapArgs) -> Result<(), String> {
    if !a.strength.is_finite() || a.strength < 0.0 {
        return Err(format!(
            "--strength {} must be a height in texels, 0 or more",
            a.strength
        ));
    }
    let loaded = height::load(&a.image)?;
    for w in &loaded.warnings {
        eprintln!("warning: {w}");
    }
    let params = HeightParams {
        kernel: a.kernel,
        border: a.border,
        strength: a.strength,
        convention: if a.directx {
            Convention::DirectX
        } else {
            Convention::OpenGl
        },
    };
    let tasks = crate::course()
        .normal_map_generation
        .tasks
        .of(crate::side(a.solution));
    let made = height::tool_rgba8(tasks, &loaded.field, &params, framework::work::threads())?;
    if let Some((x, y)) = made.differed_at {
        eprintln!(
            "note: at texel ({x}, {y}) your tasks give other bytes than the handout's formulas, so the map was made by your own loop (task 1d), more slowly"
        );
    }
    save(&made.image, &a.out)
}

pub fn bake(a: &BakeArgs) -> Result<(), String> {
    let high = if a.high.as_os_str() == "scan" && !a.high.exists() {
        framework::labs::normal_map_generation::meshes::scan_high()?
    } else {
        framework::geometry::load_obj(&a.high, false)?
    };
    let low = a
        .low
        .as_ref()
        .map(|p| framework::geometry::load_obj(p, true))
        .transpose()?;
    let triangles = match a.triangles {
        Amount::Count(n) => n,
        Amount::Fraction(f) => ((high.indices.len() as f64 * f).round() as usize).max(1),
    };
    let settings = chain::ChainSettings {
        triangles,
        size: a.size,
        padding: a.padding,
        cage: a.cage,
        dilation: a.dilation,
        threads: framework::work::threads(),
    };
    let tasks = crate::course()
        .normal_map_generation
        .tasks
        .of(crate::side(a.solution));
    let frames = crate::course().normal_map_generation.frames;
    let made = low.is_none();
    let c = chain::run(tasks, frames, &high, low, &settings, true)?;
    let mut report = vec![format!(
        "high-poly {} triangles; low-poly {} triangles ({}); map {}x{}",
        high.indices.len(),
        c.low.indices.len(),
        if made {
            "simplified and unwrapped here"
        } else {
            "yours"
        },
        c.baked.width,
        c.baked.height
    )];
    if let Some(e) = c.error {
        report.push(format!(
            "simplifier's error {e:.5} units ({:.3} % of the bounding box's diagonal)",
            100.0 * e / remesh::diagonal(&high)
        ));
    }
    report.push(format!(
        "cage {:.5} units out and in; the farthest hit {:.5} units from the low-poly",
        c.cage,
        chain::farthest_hit(&c.baked)
    ));
    report.push(format!(
        "{} texels baked, {} rays missed the high-poly within the cage, {} overlapping",
        c.baked.texels, c.baked.misses, c.baked.overlaps
    ));
    let levels = c.baked.width.min(c.baked.height).ilog2().min(8) + 1;
    if c.baked.width.is_power_of_two() && c.baked.height.is_power_of_two() {
        let empty = chain::empty_reads(
            &chain::filled(&c.baked),
            &c.baked.covered,
            c.baked.width,
            c.baked.height,
            levels,
        );
        report.push(format!(
            "texels a mip-mapped lookup reads that are empty, levels 0 to {}: {empty:?} (raise --dilation where they are not 0)",
            levels - 1
        ));
    }
    report.push(
        c.seconds
            .iter()
            .map(|(s, t)| format!("{s} {t:.3} s"))
            .collect::<Vec<_>>()
            .join(", "),
    );
    for w in c.baked.warnings() {
        eprintln!("warning: {w}");
    }
    for (name, normals) in [
        ("tangent.png", &c.baked.tangent),
        ("object.png", &c.baked.object),
    ] {
        let img = height::to_rgba8(normals, c.baked.width, c.baked.height);
        save(&img, &a.out.join(name))?;
    }
    chain::misses_image(&c.baked, c.cage)
        .save(a.out.join("misses.png"))
        .map_err(|e| format!("{}: {e}", a.out.join("misses.png").display()))?;
    println!("{}", a.out.join("misses.png").display());
    if made {
        let path = a.out.join("low.obj");
        framework::geometry::save_obj(&c.low, &path, true)?;
        println!("{}", path.display());
    }
    let text = report.join("\n") + "\n";
    print!("{text}");
    std::fs::write(a.out.join("report.txt"), text)
        .map_err(|e| format!("{}: {e}", a.out.join("report.txt").display()))
}
