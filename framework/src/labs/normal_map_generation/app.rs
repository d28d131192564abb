//! `labs run normal_map_generation`: the maps made by your tasks and by the
//! reference, in the comparison window. The panel picks the source (a height
//! image, or a mesh pair to bake), the task's settings, and what to show.

use super::{
    bake, height, meshes, probes, Border, Convention, HeightParams, Kernel, NormalMapGeneration,
    Tasks,
};
use crate::camera::OrbitCamera;
use crate::compare_view::{combo, slot, Comparison};
use crate::core::{ColorSpace, GpuMesh, Program, Texture2d};
use crate::lab::Side;
use crate::labs::normal_mapping as nm;
use crate::{Context, Result};
use glam::{Mat3, Mat4, Vec2};
use glow::HasContext;

const SOURCES: [&str; 5] = [
    "brick.png",
    "waves (analytic)",
    "bake: bumpy_sphere",
    "bake: bunny",
    "bake: scan (simplified, unwrapped)",
];
const SHOWS: [&str; 4] = [
    "low-poly under the baked map",
    "high-poly (what the bake reproduces)",
    "baked tangent-space map",
    "baked object-space map",
];

/// What one side made: a picture to show flat, or a map to draw the low-poly with.
#[derive(Default)]
struct Made {
    tangent: Option<Texture2d>,
    object: Option<Texture2d>,
}

struct Meshes {
    low: GpuMesh,
    high: GpuMesh,
    plain: Program,
    mapped: Program,
}

struct App<'a> {
    /// The side shown and the reference.
    sides: [&'a dyn Tasks; 2],
    frames: &'a dyn nm::Tasks,
    source: usize,
    show: usize,
    params: HeightParams,
    map_size: u32,
    cage: f32,
    dilation: u32,
    camera: OrbitCamera,
    made: [Made; 2],
    meshes: Option<Meshes>,
    image: Option<(Program, glow::VertexArray)>,
}

pub fn run(lab: &NormalMapGeneration, side: Side) -> Result<()> {
    crate::compare_view::run(
        super::INFO,
        side,
        App {
            sides: [side, Side::Solution].map(|s| lab.tasks.of(s)),
            frames: lab.frames,
            source: 0,
            show: 0,
            params: HeightParams::default(),
            map_size: 512,
            cage: 0.1,
            dilation: 4,
            camera: super::render::camera(),
            made: Default::default(),
            meshes: None,
            image: None,
        },
    )
}

fn texture(gl: &Context, img: &image::RgbaImage) -> Option<Texture2d> {
    Texture2d::from_rgba8(gl, img, ColorSpace::Linear).ok()
}

impl App<'_> {
    fn pair(&self) -> Option<&'static str> {
        [
            None,
            None,
            Some("bumpy_sphere"),
            Some("bunny"),
            Some(meshes::SCAN),
        ][self.source]
    }

    /// Recomputes both sides' maps (and uploads the pair's meshes) after a change.
    fn remake(&mut self, gl: &Context, notes: &mut Vec<String>) {
        self.meshes = None;
        let threads = crate::work::threads();
        let sides = [(self.sides[0], "exercise"), (self.sides[1], "reference")];
        let Some(pair) = self.pair() else {
            let field = if self.source == 0 {
                match height::load(&crate::assets::asset("textures/brick.png")) {
                    Ok(l) => l.field,
                    Err(e) => return notes.push(e.0),
                }
            } else {
                height::Waves {
                    width: 256,
                    height: 256,
                    fx: 3.0,
                    fy: 2.0,
                }
                .field()
            };
            for (i, (tasks, who)) in sides.into_iter().enumerate() {
                self.made[i] = match height::normal_map_rgba8(tasks, &field, &self.params, threads)
                {
                    Ok(img) => Made {
                        tangent: texture(gl, &img),
                        object: None,
                    },
                    Err(f) => {
                        // No map yet: the heights it is made from, in grey
                        // (rows bottom-up as the maps are).
                        notes.push(format!(
                            "{who}: {}; shown instead: the height image",
                            f.message()
                        ));
                        let grey: Vec<glam::Vec3> = field
                            .data
                            .iter()
                            .map(|&h| glam::Vec3::splat(2.0 * h - 1.0))
                            .collect();
                        Made {
                            tangent: texture(
                                gl,
                                &height::to_rgba8(&grey, field.width, field.height),
                            ),
                            object: None,
                        }
                    }
                };
            }
            return;
        };
        let p = match meshes::pair(pair) {
            Ok(p) => p,
            Err(e) => return notes.push(e.0),
        };
        let low = probes::with_tangents(p.low.clone(), self.frames);
        let bvh = crate::cpu::Bvh::new(&p.high);
        let (width, height) = p.map(self.map_size);
        let settings = bake::BakeSettings {
            width,
            height,
            cage: self.cage,
            dilation: self.dilation,
            threads,
        };
        for (i, (tasks, who)) in sides.into_iter().enumerate() {
            self.made[i] = match bake::bake(tasks, &low, &p.high, &bvh, &settings, None) {
                Ok(b) => {
                    notes.extend(b.warnings().into_iter().map(|w| format!("{who}: {w}")));
                    let map = |n| {
                        let t = texture(gl, &height::to_rgba8(n, b.width, b.height));
                        if p.atlas {
                            t.iter().for_each(Texture2d::set_clamp_to_edge);
                        }
                        t
                    };
                    Made {
                        tangent: map(&b.tangent),
                        object: map(&b.object),
                    }
                }
                Err(f) => {
                    notes.push(format!("{who}: {}", f.message()));
                    Made::default()
                }
            };
        }
        let programs =
            crate::tangent_space::mesh::mesh_program(gl, &crate::tangent_space::solution_glsl(), 0)
                .and_then(|a| {
                    Ok((
                        a,
                        crate::tangent_space::mesh::mesh_program(
                            gl,
                            &crate::tangent_space::solution_glsl(),
                            1,
                        )?,
                    ))
                });
        self.meshes = match (GpuMesh::new(gl, &low), GpuMesh::new(gl, &p.high), programs) {
            (Ok(low), Ok(high), Ok((plain, mapped))) => Some(Meshes {
                low,
                high,
                plain,
                mapped,
            }),
            _ => {
                notes.push("cannot upload the meshes or compile the mesh program".into());
                None
            }
        };
    }
}

impl Comparison for App<'_> {
    fn controls(&mut self, ui: &mut egui::Ui) -> bool {
        let sources: Vec<(usize, &str)> = SOURCES.iter().copied().enumerate().collect();
        let mut dirty = combo(ui, "Source", &mut self.source, &sources);
        if self.pair().is_none() {
            dirty |= combo(
                ui,
                "Gradient (task 1b)",
                &mut self.params.kernel,
                &[
                    (Kernel::Sobel, "Sobel / 8"),
                    (Kernel::Central, "central differences"),
                ],
            );
            dirty |= combo(
                ui,
                "Border (task 1a)",
                &mut self.params.border,
                &[
                    (Border::Wrap, "wrap (tiling texture)"),
                    (Border::Clamp, "clamp"),
                ],
            );
            dirty |= combo(
                ui,
                "Green channel (task 1c)",
                &mut self.params.convention,
                &[
                    (Convention::OpenGl, "OpenGL: +Y up"),
                    (Convention::DirectX, "DirectX: +Y down"),
                ],
            );
            dirty |= ui
                .add(
                    egui::Slider::new(&mut self.params.strength, 0.0..=32.0)
                        .text(crate::text::tr("strength (texels)")),
                )
                .drag_stopped();
        } else {
            let shows: Vec<(usize, &str)> = SHOWS.iter().copied().enumerate().collect();
            combo(ui, "Show", &mut self.show, &shows);
            dirty |= combo(
                ui,
                "Map width",
                &mut self.map_size,
                &[
                    (256, "256 (× 128)"),
                    (512, "512 (× 256)"),
                    (1024, "1024 (× 512)"),
                ],
            );
            dirty |= ui
                .add(egui::Slider::new(&mut self.cage, 0.0..=0.5).text(crate::text::tr("cage")))
                .drag_stopped();
            dirty |= ui
                .add(
                    egui::Slider::new(&mut self.dilation, 0..=64)
                        .text(crate::text::tr("dilation rounds")),
                )
                .drag_stopped();
        }
        dirty
    }

    fn prepare(&mut self, gl: &Context, _size: (u32, u32), notes: &mut Vec<String>) {
        self.remake(gl, notes);
    }

    fn draw(&mut self, gl: &Context, side: Side, (w, h): (i32, i32), notes: &mut Vec<String>) {
        let three_d = self.pair().is_some() && self.show < 2;
        let made = &self.made[slot(side)];
        if !three_d {
            let tex = if self.show == 3 {
                made.object.as_ref()
            } else {
                made.tangent.as_ref()
            };
            crate::compare_view::draw_flat(gl, &mut self.image, notes, tex, (w, h));
            return;
        }
        let Some(m) = &self.meshes else { return };
        // SAFETY: plain GL state calls on the current context.
        unsafe {
            gl.viewport(0, 0, w, h);
            gl.enable(glow::DEPTH_TEST);
            gl.enable(glow::CULL_FACE);
        }
        let light = (Mat3::from_mat4(self.camera.view()) * super::render::light()).normalize();
        let (prog, mesh, map) = match (self.show, &made.tangent) {
            (0, Some(t)) => (&m.mapped, &m.low, Some(t)),
            (0, None) => (&m.plain, &m.low, None),
            _ => (&m.plain, &m.high, None),
        };
        crate::tangent_space::mesh::draw_mesh(
            prog,
            mesh,
            Mat4::IDENTITY,
            map,
            Vec2::ONE,
            &self.camera,
            light,
            w as f32 / h as f32,
        );
    }

    fn camera(&mut self) -> Option<&mut OrbitCamera> {
        Some(&mut self.camera)
    }

    /// The source, by its name in the panel.
    fn scene(&self) -> Option<&'static str> {
        Some(SOURCES[self.source])
    }

    fn select_scene(&mut self, name: &str) {
        if let Some(i) = SOURCES.iter().position(|s| *s == name) {
            self.source = i;
        }
    }
}
