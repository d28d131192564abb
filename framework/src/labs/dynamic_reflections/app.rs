//! `labs run dynamic_reflections`: the lab in the comparison window. The panel
//! picks the scene, animates the orbiter, turns the skip of unchanged faces
//! and the time-sliced update (one face a frame) on and off, and shows how many faces each side rendered in the last frame.

use super::dynamic::{self, Dynamic};
use super::scene::{self, Frames};
use super::stage;
use super::{DynamicReflections, Tasks};
use crate::camera::OrbitCamera;
use crate::compare_view::{combo, slot, Comparison};
use crate::lab::Side;
use crate::labs::environment_mapping as em;
use crate::{Context, Result};
use glow::HasContext;

struct App<'a> {
    sides: [&'a dyn Tasks; 2],
    environment: &'a dyn em::Tasks,
    scene: &'static str,
    frames: Frames,
    animate: bool,
    time: f32,
    dynamic: [Option<Dynamic<'a>>; 2],
    /// What a side draws while its cube map cannot be made: the mirror with the
    /// distant environment only.
    fallback: [Option<stage::Stage>; 2],
    faces: [usize; 2],
    /// The face side chosen where [`SIZES`]' first entry is picked.
    size: u32,
}

/// Face sides; 0: from the mirror's size on screen ([`dynamic::face_size_for`]).
const SIZES: [(u32, &str); 6] = [
    (0, "from the mirror's size on screen"),
    (64, "64"),
    (128, "128"),
    (256, "256"),
    (512, "512"),
    (1024, "1024"),
];

pub fn run(lab: &DynamicReflections, side: Side) -> Result<()> {
    crate::compare_view::run(
        super::INFO,
        side,
        App {
            sides: [lab.tasks.of(side), lab.tasks.solution],
            environment: lab.environment,
            scene: scene::SCENES[1],
            // The face side from the mirror's size on screen, to begin with.
            frames: scene::Frames {
                size: 0,
                ..scene::frames(scene::SCENES[1]).expect("scene exists")
            },
            animate: true,
            time: 0.4,
            dynamic: [None, None],
            fallback: [None, None],
            faces: [0; 2],
            size: 128,
        },
    )
}

impl<'a> Comparison for App<'a> {
    fn controls(&mut self, ui: &mut egui::Ui) -> bool {
        let scenes = scene::SCENES.map(|s| (s, s));
        let mut changed = combo(ui, "Scene", &mut self.scene, &scenes);
        if changed {
            let camera = self.frames.camera;
            self.frames = scene::frames(self.scene).expect("scene exists");
            // The view kept, about the new scene's mirror.
            self.frames.camera = OrbitCamera {
                target: self.frames.centre,
                ..camera
            };
        }
        changed |= combo(ui, "Cube map face", &mut self.frames.size, &SIZES);
        changed |= ui
            .add(
                egui::Slider::new(&mut self.frames.distance, 1.3..=12.0)
                    .text(crate::text::tr("markers' distance")),
            )
            .changed();
        ui.checkbox(
            &mut self.animate,
            crate::text::tr("move the orbiter (moving scene)"),
        );
        changed |= ui
            .checkbox(
                &mut self.frames.skip,
                crate::text::tr("render only the faces that changed"),
            )
            .changed();
        changed |= ui
            .checkbox(
                &mut self.frames.slice,
                crate::text::tr("one face a frame (time-sliced)"),
            )
            .changed();
        changed
    }

    fn prepare(&mut self, gl: &Context, _size: (u32, u32), notes: &mut Vec<String>) {
        notes.push("the cube map assumes what it reflects is far away: bring the markers close to see it fail".into());
        if self.frames.size != 0 {
            self.size = self.frames.size;
        }
        for (i, who) in ["exercise", "reference"].into_iter().enumerate() {
            self.dynamic[i] = match Dynamic::new(gl, self.sides[i], self.environment, self.size) {
                Ok(mut d) => {
                    d.skip = self.frames.skip;
                    d.slice = self.frames.slice;
                    let (centre, radius) = (self.frames.centre, self.frames.mirror_radius);
                    if let Err(f) = d.stage.set_mirror(centre, radius) {
                        notes.push(f.message());
                    }
                    Some(d)
                }
                Err(f) => {
                    notes.push(format!(
                        "{who}: {}; the mirror shows the distant environment only",
                        f.message()
                    ));
                    None
                }
            };
            self.fallback[i] = match &self.dynamic[i] {
                Some(_) => None,
                None => stage::Stage::new(gl, self.environment)
                    .and_then(|mut s| {
                        s.set_mirror(self.frames.centre, self.frames.mirror_radius)?;
                        Ok(s)
                    })
                    .map_err(|f| notes.push(f.message()))
                    .ok(),
            };
        }
    }

    fn update(&mut self, _gl: &Context, _size: (u32, u32), _notes: &mut Vec<String>) {
        if self.animate && self.scene == "moving" {
            // A fixed step a frame: the same motion on every machine.
            self.time += 1.0 / 60.0;
        }
    }

    fn draw(&mut self, gl: &Context, side: Side, (w, h): (i32, i32), notes: &mut Vec<String>) {
        let t = (self.scene == "moving").then_some(self.time);
        let markers = scene::markers_at(self.frames.centre, self.frames.distance, t);
        if self.frames.size == 0 {
            let wanted = dynamic::face_size_for(
                &self.frames.camera,
                h.max(1) as u32,
                self.frames.centre,
                1.0,
            );
            let i = slot(side);
            if self.dynamic[i]
                .as_ref()
                .is_some_and(|d| d.target.size != wanted)
            {
                self.size = wanted;
                match Dynamic::new(gl, self.sides[i], self.environment, wanted) {
                    Ok(mut d) => {
                        d.skip = self.frames.skip;
                        d.slice = self.frames.slice;
                        let (centre, radius) = (self.frames.centre, self.frames.mirror_radius);
                        match d.stage.set_mirror(centre, radius) {
                            Ok(()) => self.dynamic[i] = Some(d),
                            Err(f) => notes.push(f.message()),
                        }
                    }
                    Err(f) => notes.push(f.message()),
                }
            }
        }
        let Some(d) = self.dynamic[slot(side)].as_mut() else {
            if let Some(stage) = &self.fallback[slot(side)] {
                let (view, projection) = (
                    self.frames.camera.view(),
                    self.frames.camera.projection(w as f32 / h as f32),
                );
                stage.draw_surroundings(&markers, view, projection);
                stage.draw_mirror(stage.environment(), view, projection);
            }
            return;
        };
        // The window's own framebuffer for this side: task 3 ends on framebuffer
        // 0, the right end for an application, not for this view.
        // SAFETY: queries and binds on the current context.
        let bound = unsafe { gl.get_parameter_i32(glow::DRAW_FRAMEBUFFER_BINDING) as u32 };
        let aspect = w as f32 / h as f32;
        match d.update_seen(&markers, [0, 0, w, h], &self.frames.camera, aspect) {
            Ok(u) => self.faces[slot(side)] = u.faces.iter().filter(|f| **f).count(),
            Err(f) => notes.push(f.message()),
        }
        // SAFETY: as above; `bound` is a framebuffer of this context or 0.
        unsafe {
            let fb = std::num::NonZeroU32::new(bound).map(glow::NativeFramebuffer);
            gl.bind_framebuffer(glow::FRAMEBUFFER, fb);
            gl.viewport(0, 0, w, h);
            gl.clear_color(0.0, 0.0, 0.0, 1.0);
            gl.clear(glow::COLOR_BUFFER_BIT | glow::DEPTH_BUFFER_BIT);
        }
        d.draw(&markers, &self.frames.camera, w as f32 / h as f32);
    }

    fn camera(&mut self) -> Option<&mut OrbitCamera> {
        Some(&mut self.frames.camera)
    }

    fn scene(&self) -> Option<&'static str> {
        Some(self.scene)
    }

    fn select_scene(&mut self, name: &str) {
        if let (Some(s), Some(frames)) = (
            scene::SCENES.iter().find(|s| **s == name),
            scene::frames(name),
        ) {
            self.scene = s;
            self.frames = Frames {
                size: self.frames.size,
                ..frames
            };
        }
    }

    fn measured(&mut self) -> Option<String> {
        Some(format!(
            "faces rendered last frame: yours {}, the reference's {}; faces of {}²",
            self.faces[0], self.faces[1], self.size
        ))
    }
}
