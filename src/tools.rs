//! The normal_map_generation lab's tasks as tools, on the user's own files:
//! `labs normal-map` (height image to normal map) and `labs bake` (high-poly to
//! low-poly). Bad input is an error naming the file, or a warning with counts.

use framework::cpu::Bvh;
use framework::labs::normal_map_generation::{
    bake, height, with_tangents, Border, Convention, HeightParams, Kernel,
};
use framework::progress::Progress;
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
    /// The low-poly mesh (OBJ with texture coordinates): the map is laid out on its UVs.
    low: PathBuf,
    /// The high-poly mesh (OBJ): the normals baked.
    high: PathBuf,
    /// Folder for tangent.png and object.png.
    #[arg(long)]
    out: PathBuf,
    /// Map size, WIDTHxHEIGHT.
    #[arg(long, default_value = "1024x1024", value_parser = crate::parse_size)]
    size: (u32, u32),
    /// How far the high-poly may lie from the low-poly, both ways, in the meshes' units.
    #[arg(long, default_value_t = 0.1)]
    cage: f32,
    /// Rounds of dilation past the UV islands' edges.
    #[arg(long, default_value_t = 4)]
    dilation: u32,
    /// Use the reference solution's tasks instead of your exercise's.
    #[arg(long)]
    solution: bool,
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
    let tasks = labs::NORMAL_MAP_GENERATION
        .tasks
        .of(crate::side(a.solution));
    let img = height::normal_map_rgba8(tasks, &loaded.field, &params, framework::work::threads())?;
    save(&img, &a.out)
}

pub fn bake(a: &BakeArgs) -> Result<(), String> {
    if !a.cage.is_finite() || a.cage <= 0.0 {
        return Err(format!("--cage {} must be a distance above 0", a.cage));
    }
    let low = framework::geometry::load_obj(&a.low, true)?;
    let high = framework::geometry::load_obj(&a.high, false)?;
    let low = with_tangents(low, labs::NORMAL_MAP_GENERATION.frames);
    eprintln!(
        "low-poly {} triangles, high-poly {} triangles",
        low.indices.len(),
        high.indices.len()
    );
    let bvh = Bvh::new(&high);
    let settings = bake::BakeSettings {
        width: a.size.0,
        height: a.size.1,
        cage: a.cage,
        dilation: a.dilation,
        threads: framework::work::threads(),
    };
    let progress = Progress::new("bake", (a.size.0 * a.size.1) as usize);
    let tasks = labs::NORMAL_MAP_GENERATION
        .tasks
        .of(crate::side(a.solution));
    let baked = bake::bake(tasks, &low, &high, &bvh, &settings, Some(&progress))?;
    progress.finish();
    for w in baked.warnings() {
        eprintln!("warning: {w}");
    }
    for (name, normals) in [
        ("tangent.png", &baked.tangent),
        ("object.png", &baked.object),
    ] {
        let img = height::to_rgba8(normals, baked.width, baked.height);
        save(&img, &a.out.join(name))?;
    }
    Ok(())
}
