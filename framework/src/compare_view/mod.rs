//! The comparison window every lab opens in: the exercise / reference /
//! difference views (keys E, R, D, as Stanford CS248's viewers have them), each
//! side drawn into its own framebuffer, then composited into the window's
//! viewport. A lab gives its [`Comparison`]: controls, what to prepare when they
//! change, what to draw for a side.

mod compositor;
pub mod recorded;
mod scenes;
mod widgets;
mod window;

pub use compositor::{draw_flat, draw_flat_at, CompareView, View};
pub use scenes::scenes;
pub use widgets::{
    combo, exposure, named_scene, note, notes_panel, number_combo, prepare_sides, slot,
};
pub use window::run;

use crate::camera::OrbitCamera;
use crate::lab::Side;
use crate::Context;

/// What a lab puts in the comparison window: its controls, what to prepare when
/// they change, and what to draw for a side. The window owns the rest: the
/// heading and the renderer's name, the exercise / reference / difference views,
/// the orbit camera's mouse, the notes (tasks not done yet, errors), and when to
/// prepare again.
pub trait Comparison {
    /// The lab's controls (scene, variant, parameters); returns whether a setting
    /// changed that needs [`Comparison::prepare`].
    fn controls(&mut self, ui: &mut egui::Ui) -> bool;
    /// Rebuilds both sides' state for the current settings and a view of `size`,
    /// noting what is not done yet or failed (the window shows the notes).
    fn prepare(&mut self, gl: &Context, size: (u32, u32), notes: &mut Vec<String>);
    /// Called every frame before the sides are drawn, for what follows the camera
    /// (the window's own framebuffer is bound; a lab may render off screen here).
    fn update(&mut self, _gl: &Context, _size: (u32, u32), _notes: &mut Vec<String>) {}
    /// Draws `side` into the bound target of `size` (its viewport set, its
    /// colour cleared to black and its depth to 1):
    /// [`Side::Exercise`] is the side the window was opened on (the exercise, or
    /// the solution with `--solution`), [`Side::Solution`] the reference.
    fn draw(&mut self, gl: &Context, side: Side, size: (i32, i32), notes: &mut Vec<String>);
    /// The camera the mouse moves, if the view has one.
    fn camera(&mut self) -> Option<&mut OrbitCamera> {
        None
    }
    /// The scene's name, for a window reopened where it was (`labs watch`);
    /// `None` where the lab's scenes have no names.
    fn scene(&self) -> Option<&'static str> {
        None
    }
    /// Picks the scene named `name` (one [`Comparison::scene`] gave), as the
    /// panel's combo box would.
    fn select_scene(&mut self, _name: &str) {}
    /// A measurement the panel shows, made by the last draw (shown one frame later).
    fn measured(&mut self) -> Option<String> {
        None
    }
}
