//! The window a lab has where it writes none of its own ([`Lab::window`]'s
//! default): its named scenes ([`Info::scenes`](crate::lab::Info)), each side's
//! picture drawn by the lab's [`Lab::render`], in the comparison window.

use super::{combo, draw_flat, slot, Comparison};
use crate::core::{ColorSpace, Program, Texture2d};
use crate::lab::{Lab, Side};
use crate::text::Msg;
use crate::Context;

struct Scenes<'a, L: ?Sized> {
    lab: &'a L,
    /// The side shown (the reference is the other picture).
    shown: Side,
    scene: &'static str,
    /// The shown side's picture and the reference's, as textures.
    pictures: [Option<Texture2d>; 2],
    flat: Option<(Program, glow::VertexArray)>,
}

/// Opens `lab`'s named scenes in the comparison window, shown on `side`.
pub fn scenes<L: Lab + ?Sized>(lab: &L, side: Side) -> crate::Result<()> {
    let info = lab.info();
    let Some(&scene) = info.scenes.first() else {
        return Err(crate::err!(
            "lab `{}` has no window: it names no scenes and opens no window of its own",
            info.name
        ));
    };
    super::run(
        info,
        side,
        Scenes {
            lab,
            shown: side,
            scene,
            pictures: [None, None],
            flat: None,
        },
    )
}

impl<L: Lab + ?Sized> Comparison for Scenes<'_, L> {
    fn controls(&mut self, ui: &mut egui::Ui) -> bool {
        let names: Vec<(&'static str, &'static str)> =
            self.lab.info().scenes.iter().map(|&s| (s, s)).collect();
        combo(ui, &Msg::Scene.text(), &mut self.scene, &names)
    }

    fn prepare(&mut self, gl: &Context, size: (u32, u32), notes: &mut Vec<String>) {
        for (i, (side, who)) in [(self.shown, "exercise"), (Side::Solution, "reference")]
            .into_iter()
            .enumerate()
        {
            self.pictures[i] = match self.lab.render(gl, side, self.scene, size) {
                Ok((image, said)) => {
                    notes.extend(said.into_iter().map(|n| format!("{who}: {n}")));
                    // Pictures are stored top row first; GL's rows start at the bottom.
                    let flipped = image::imageops::flip_vertical(&image);
                    match Texture2d::from_rgba8(gl, &flipped, ColorSpace::Linear) {
                        Ok(t) => Some(t),
                        Err(e) => {
                            notes.push(format!("{who}: {}", e.0));
                            None
                        }
                    }
                }
                Err(e) => {
                    notes.push(format!("{who}: {}", e.0));
                    None
                }
            };
        }
    }

    fn draw(&mut self, gl: &Context, side: Side, size: (i32, i32), notes: &mut Vec<String>) {
        let picture = self.pictures[slot(side)].as_ref();
        draw_flat(gl, &mut self.flat, notes, picture, size);
    }

    fn scene(&self) -> Option<&'static str> {
        Some(self.scene)
    }

    fn select_scene(&mut self, name: &str) {
        if let Some(&s) = self.lab.info().scenes.iter().find(|s| **s == name) {
            self.scene = s;
        }
    }
}
