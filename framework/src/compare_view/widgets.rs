//! The panel's widgets that the labs' windows share, and helpers for their
//! [`Comparison`](super::Comparison) hooks.

use crate::camera::OrbitCamera;
use crate::lab::Side;
use crate::text::Msg;

/// A window's notes, or that every task is done when there are none.
pub fn notes_panel(ui: &mut egui::Ui, notes: &[String]) {
    if notes.is_empty() {
        ui.label(Msg::EveryTaskDone.text());
    }
    for n in notes {
        ui.colored_label(egui::Color32::from_rgb(230, 160, 60), n);
    }
}

/// Shader errors, red, in a monospace font (paths and lines, as a compiler's).
pub(super) fn errors_panel(ui: &mut egui::Ui, errors: &[String]) {
    if errors.is_empty() {
        return;
    }
    ui.colored_label(
        egui::Color32::from_rgb(240, 90, 80),
        Msg::ShaderError.text(),
    );
    for e in errors {
        ui.add(
            egui::Label::new(
                egui::RichText::new(e)
                    .monospace()
                    .color(egui::Color32::from_rgb(240, 120, 110)),
            )
            .wrap(),
        );
    }
}

/// Adds `message` to a window's notes unless it is there already (a failing draw
/// reports once, not once a frame).
pub fn note(notes: &mut Vec<String>, message: String) {
    if !notes.contains(&message) {
        notes.push(message);
    }
}

/// A combo box of `options` labelled `label`; returns whether the choice changed.
pub fn combo<T: PartialEq + Copy>(
    ui: &mut egui::Ui,
    label: &str,
    value: &mut T,
    options: &[(T, impl AsRef<str>)],
) -> bool {
    let before = *value;
    let shown = options
        .iter()
        .find(|o| o.0 == *value)
        .map_or("", |o| crate::text::tr(o.1.as_ref()));
    ui.label(crate::text::tr(label));
    egui::ComboBox::from_id_salt(label)
        .width(240.0)
        .selected_text(shown)
        .show_ui(ui, |ui| {
            for (v, name) in options {
                ui.selectable_value(value, *v, crate::text::tr(name.as_ref()));
            }
        });
    before != *value
}

/// A combo box of numbers, each shown as itself.
pub fn number_combo(ui: &mut egui::Ui, label: &str, value: &mut u32, options: &[u32]) -> bool {
    let named: Vec<(u32, String)> = options.iter().map(|&n| (n, n.to_string())).collect();
    combo(ui, label, value, &named)
}

/// The exposure's slider, logarithmic from `min` to 4; returns whether it moved.
pub fn exposure(ui: &mut egui::Ui, value: &mut f32, min: f32) -> bool {
    let slider = egui::Slider::new(value, min..=4.0).logarithmic(true);
    ui.add(slider.text(Msg::Exposure.text())).changed()
}

/// For [`Comparison::scene`] where a window's settings are a scene struct:
/// the name among `names` whose scene (`make(name)`) is `current`, its camera
/// aside (the window keeps the camera apart).
pub fn named_scene<S: PartialEq + Clone>(
    current: &S,
    names: &[&'static str],
    make: impl Fn(&str) -> Option<S>,
    camera: impl Fn(&mut S) -> &mut OrbitCamera,
) -> Option<&'static str> {
    names.iter().copied().find(|n| {
        make(n).is_some_and(|mut s| {
            *camera(&mut s) = *camera(&mut current.clone());
            s == *current
        })
    })
}

/// The index of `side` in a lab's `[shown, reference]` pair.
pub fn slot(side: Side) -> usize {
    match side {
        Side::Exercise => 0,
        Side::Solution => 1,
    }
}

/// Both sides' scenes for a window's `prepare`: `make(slot)` prepares one side
/// (slot 0 the side shown, 1 the reference) and says what the panel should note
/// of it; its notes, or its failure, go to `notes` under the side's name.
pub fn prepare_sides<P>(
    notes: &mut Vec<String>,
    mut make: impl FnMut(usize) -> Result<(P, Vec<String>), crate::grading::Failure>,
) -> [Option<P>; 2] {
    let mut each = |i: usize, who: &str| match make(i) {
        Ok((p, said)) => {
            notes.extend(said.into_iter().map(|n| format!("{who}: {n}")));
            Some(p)
        }
        Err(f) => {
            notes.push(format!("{who}: {}", f.message()));
            None
        }
    };
    let shown = each(0, "exercise");
    [shown, each(1, "reference")]
}
