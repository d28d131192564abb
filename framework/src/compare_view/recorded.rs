//! The reference in the students' edition, which runs none: the picture
//! `labs edition` recorded of the named scene (`recorded/scenes/`), at the
//! scene's own camera; where the view has moved, the window says so.

use super::draw_flat;
use crate::core::{texture::ColorSpace, Program, Texture2d};
use crate::Context;
use glam::Vec3;

/// The recorded picture of the scene shown, loaded when the scene changes.
#[derive(Default)]
pub struct Recorded {
    /// The scene and its picture (`None`: none was recorded).
    shown: Option<(String, Option<Texture2d>)>,
    image: Option<(Program, glow::VertexArray)>,
}

/// The file `labs edition` records scene `scene` of lab `lab` in.
pub fn file(lab: &str, scene: &str) -> std::path::PathBuf {
    crate::assets::root()
        .join("recorded/scenes")
        .join(lab)
        .join(crate::lab::picture_file(
            lab,
            scene,
            crate::lab::Side::Solution,
        ))
}

impl Recorded {
    /// Draws the recorded reference of `scene` of `lab` into the bound target
    /// of `size`, `own` the eye of the scene's own camera (where it was
    /// recorded) and `eye` the camera's now; notes what it is.
    pub fn draw(
        &mut self,
        gl: &Context,
        (lab, scene): (&str, Option<&str>),
        (own, eye): (Option<Vec3>, Option<Vec3>),
        size: (i32, i32),
        notes: &mut Vec<String>,
    ) {
        let Some(scene) = scene else {
            notes.push(
                "the students' edition has no reference of this view (it records the named scenes)"
                    .into(),
            );
            return;
        };
        if self.shown.as_ref().map(|s| s.0.as_str()) != Some(scene) {
            let path = file(lab, scene);
            let tex = match image::open(&path) {
                Ok(img) => {
                    let img = image::imageops::flip_vertical(&img.into_rgba8());
                    match Texture2d::from_rgba8(gl, &img, ColorSpace::Linear) {
                        Ok(t) => Some(t),
                        Err(e) => return notes.push(e.0),
                    }
                }
                Err(_) => None,
            };
            self.shown = Some((scene.to_string(), tex));
        }
        let (_, tex) = self.shown.as_ref().expect("loaded");
        match tex {
            None => notes.push(format!(
                "no recorded reference of scene `{scene}` (recorded/scenes/{lab}/)"
            )),
            Some(_) if own.zip(eye).is_some_and(|(a, e)| a.distance(e) > 1e-4) => {
                notes.push(format!(
                    "the reference is recorded at scene `{scene}`'s own camera, and the view has moved: choose the scene again to see it"
                ));
                return;
            }
            Some(_) => notes.push(format!(
                "the reference as recorded for the students' edition: scene `{scene}` at its own camera and settings"
            )),
        }
        draw_flat(gl, &mut self.image, notes, tex.as_ref(), size);
    }
}
