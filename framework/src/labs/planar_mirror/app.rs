//! `labs run planar_mirror`: the mirror scenes in the comparison window, the
//! stencil buffer as the reflected pass finds it, and the
//! stencil playground: three overlapping quads, each with its own
//! `glStencilFunc` and `glStencilOp`, and the stencil buffer they leave.

use super::passes::{self, GpuScene, Mode};
use super::playground::{self, Draw, FUNCS, OPS};
use super::{scene, PlanarMirror, Tasks};
use crate::camera::OrbitCamera;
use crate::compare_view::{slot, Comparison};
use crate::core::{ColorSpace, Texture2d};
use crate::lab::Side;
use crate::{Context, Result};
use glam::Vec2;
use glow::HasContext;
use std::path::PathBuf;

#[derive(Clone, Copy, PartialEq, Eq)]
enum Show {
    Scene,
    Stencil,
    Playground,
    /// Two facing mirrors, `bounces` deep (the framework's, the same on both sides).
    Recursive,
}

struct App<'a> {
    /// The side shown and the reference: tasks and GLSL folder.
    sides: [(&'a dyn Tasks, PathBuf); 2],
    scene: usize,
    show: Show,
    camera: OrbitCamera,
    gpu: Vec<Option<GpuScene>>,
    quads: [Draw; 3],
    bounces: u32,
    recursive_stencil: bool,
    picture: [Option<Texture2d>; 2],
    image: Option<(crate::core::Program, glow::VertexArray)>,
}

pub fn run(lab: &PlanarMirror, side: Side) -> Result<()> {
    let quad = |lo: (f32, f32), hi: (f32, f32), depth, func, r, ops| Draw {
        rect: (Vec2::new(lo.0, lo.1), Vec2::new(hi.0, hi.1)),
        depth,
        func,
        reference: r,
        mask: 0xFF,
        ops,
    };
    crate::compare_view::run(
        super::INFO,
        side,
        App {
            sides: lab.tasks.shown(side, super::INFO.name),
            scene: 0,
            show: Show::Scene,
            camera: scene::scene(scene::SCENES[0]).expect("scene").camera,
            gpu: vec![],
            quads: [
                quad(
                    (-0.8, -0.6),
                    (0.3, 0.5),
                    0.0,
                    glow::ALWAYS,
                    1,
                    (glow::KEEP, glow::KEEP, glow::INCR),
                ),
                quad(
                    (-0.3, -0.3),
                    (0.8, 0.8),
                    0.5,
                    glow::ALWAYS,
                    1,
                    (glow::KEEP, glow::INCR, glow::INCR),
                ),
                quad(
                    (-0.5, -0.9),
                    (0.5, 0.1),
                    -0.2,
                    glow::EQUAL,
                    2,
                    (glow::ZERO, glow::KEEP, glow::REPLACE),
                ),
            ],
            bounces: 4,
            recursive_stencil: false,
            picture: [None, None],
            image: None,
        },
    )
}

fn name_of(table: &[(u32, &'static str)], v: u32) -> &'static str {
    table.iter().find(|t| t.0 == v).map_or("?", |t| t.1)
}

fn pick(ui: &mut egui::Ui, id: String, value: &mut u32, table: &[(u32, &'static str)]) -> bool {
    let before = *value;
    egui::ComboBox::from_id_salt(id)
        .width(90.0)
        .selected_text(name_of(table, *value))
        .show_ui(ui, |ui| {
            for (v, n) in table {
                ui.selectable_value(value, *v, *n);
            }
        });
    before != *value
}

impl App<'_> {
    fn remake(&mut self, gl: &Context, size: (u32, u32), notes: &mut Vec<String>) {
        let s = scene::scene(scene::SCENES[self.scene]).expect("scene");
        self.gpu = self
            .sides
            .iter()
            .map(|(_, glsl)| match GpuScene::new(gl, glsl, &s) {
                Ok(g) => Some(g),
                Err(f) => {
                    notes.push(f.message());
                    None
                }
            })
            .collect();
        self.picture = [None, None];
        let solution_glsl = self.sides[1].1.clone();
        for side in 0..2 {
            let who = ["exercise", "reference"][side];
            let stencil = match self.show {
                Show::Playground => {
                    playground::render(gl, &solution_glsl, &self.quads, size).map(Some)
                }
                Show::Stencil => match &self.gpu[side] {
                    Some(g) => {
                        passes::frame(gl, self.sides[side].0, g, &s, size, Mode::Normal, true)
                            .map(|f| f.stencil_at_reflection)
                    }
                    None => Ok(None),
                },
                Show::Recursive => {
                    match super::recursive::render(
                        gl,
                        &solution_glsl,
                        &super::recursive::facing(),
                        self.bounces,
                        size,
                    ) {
                        Ok((img, _)) if !self.recursive_stencil => {
                            self.picture[side] = Texture2d::from_rgba8(
                                gl,
                                &image::imageops::flip_vertical(&img),
                                ColorSpace::Linear,
                            )
                            .ok();
                            Ok(None)
                        }
                        Ok((_, st)) => Ok(Some(st)),
                        Err(f) => Err(f),
                    }
                }
                Show::Scene => Ok(None),
            };
            match stencil {
                Ok(Some(st)) => {
                    let img = image::imageops::flip_vertical(&playground::visible(&st));
                    self.picture[side] = Texture2d::from_rgba8(gl, &img, ColorSpace::Linear).ok();
                }
                Ok(None) if self.show == Show::Stencil => {
                    notes.push(format!("{who}: no reflected pass, no stencil to show"))
                }
                Ok(None) => {}
                Err(f) => notes.push(format!("{who}: {}", f.message())),
            }
        }
        if self.show == Show::Playground {
            let cpu = playground::model(&self.quads, size);
            if let Ok(g) = playground::render(gl, &solution_glsl, &self.quads, size) {
                notes.push(if g == cpu {
                    "the driver's stencil buffer equals the specification's model".into()
                } else {
                    "the driver's stencil buffer DIFFERS from the specification's model".into()
                });
            }
        }
    }
}

impl Comparison for App<'_> {
    fn controls(&mut self, ui: &mut egui::Ui) -> bool {
        let before = (self.scene, self.show);
        let mut dirty = false;
        ui.label(crate::text::tr("Show"));
        ui.selectable_value(&mut self.show, Show::Scene, "the scene");
        ui.selectable_value(
            &mut self.show,
            Show::Stencil,
            "the stencil when the reflected pass begins",
        );
        ui.selectable_value(&mut self.show, Show::Playground, "the stencil playground");
        ui.selectable_value(&mut self.show, Show::Recursive, "two facing mirrors");
        if self.show == Show::Recursive {
            dirty |= ui
                .add(egui::Slider::new(&mut self.bounces, 0..=12).text(crate::text::tr("bounces")))
                .changed();
            dirty |= ui
                .checkbox(
                    &mut self.recursive_stencil,
                    "show the stencil (the depth of recursion)",
                )
                .changed();
        }
        if matches!(self.show, Show::Scene | Show::Stencil) {
            ui.label(crate::text::tr("Scene"));
            egui::ComboBox::from_id_salt("scene")
                .selected_text(scene::SCENES[self.scene])
                .show_ui(ui, |ui| {
                    for (i, s) in scene::SCENES.iter().enumerate() {
                        if ui.selectable_value(&mut self.scene, i, *s).clicked() {
                            self.camera = scene::scene(s).expect("scene").camera;
                        }
                    }
                });
        } else if self.show == Show::Playground {
            for (i, q) in self.quads.iter_mut().enumerate() {
                ui.label(format!("Quad {} (depth {:.1})", i + 1, q.depth));
                ui.horizontal(|ui| {
                    dirty |= pick(ui, format!("f{i}"), &mut q.func, &FUNCS);
                    dirty |= ui
                        .add(
                            egui::DragValue::new(&mut q.reference)
                                .range(0..=255)
                                .prefix("ref "),
                        )
                        .changed();
                    let mut mask = q.mask as i32;
                    dirty |= ui
                        .add(
                            egui::DragValue::new(&mut mask)
                                .range(0..=255)
                                .prefix("mask "),
                        )
                        .changed();
                    q.mask = mask as u32;
                });
                ui.horizontal(|ui| {
                    dirty |= pick(ui, format!("s{i}"), &mut q.ops.0, &OPS);
                    dirty |= pick(ui, format!("d{i}"), &mut q.ops.1, &OPS);
                    dirty |= pick(ui, format!("p{i}"), &mut q.ops.2, &OPS);
                });
            }
            ui.weak("ops: sfail, dpfail, dppass. Black 0, white 255; levels in between ×32.");
        }
        dirty | (before != (self.scene, self.show))
    }

    fn prepare(&mut self, gl: &Context, size: (u32, u32), notes: &mut Vec<String>) {
        self.remake(gl, size, notes);
    }

    fn draw(&mut self, gl: &Context, side: Side, (w, h): (i32, i32), notes: &mut Vec<String>) {
        let i = slot(side);
        if self.show != Show::Scene {
            let picture = self.picture[i].as_ref();
            crate::compare_view::draw_flat(gl, &mut self.image, notes, picture, (w, h));
            return;
        }
        let mut s = scene::scene(scene::SCENES[self.scene]).expect("scene");
        s.camera = self.camera;
        if let Some(g) = self.gpu.get(i).and_then(|g| g.as_ref()) {
            // SAFETY: the target is bound; its viewport is the window's.
            unsafe { gl.viewport(0, 0, w, h) };
            let size = (w as u32, h as u32);
            let drawn = passes::draw(gl, self.sides[i].0, g, &s, size, Default::default());
            if let Err(f) = drawn {
                // A task not done yet: the scene with the mirror's placeholder, as `labs render`
                // draws it (no task runs without the mirror; the solution's are handed in).
                notes.push(format!(
                    "the mirror drawn grey and striped, without its passes: {}",
                    f.message()
                ));
                passes::restore(gl);
                let alone = passes::Options {
                    mirror: false,
                    placeholder: true,
                    ..Default::default()
                };
                if let Err(f) = passes::draw(gl, self.sides[1].0, g, &s, size, alone) {
                    notes.push(f.message());
                }
            }
            passes::restore(gl);
        }
    }

    fn camera(&mut self) -> Option<&mut OrbitCamera> {
        (self.show == Show::Scene).then_some(&mut self.camera)
    }

    fn scene(&self) -> Option<&'static str> {
        Some(scene::SCENES[self.scene])
    }

    fn select_scene(&mut self, name: &str) {
        if let Some(i) = scene::SCENES.iter().position(|s| *s == name) {
            self.scene = i;
            self.camera = scene::scene(name).expect("scene").camera;
        }
    }
}
