//! The launcher of `cargo run --release` with a display: the course as a
//! wall of cards, one a lab in the slides' order, each with its reference
//! picture, its slides, its tasks done, its last grade and what to do next,
//! and the buttons that open its window, its handout and its grade.

mod pictures;
mod standing;

use framework::camera::OrbitCamera;
use framework::egui;
use framework::glow::{self, HasContext};
use framework::lab::{Info, Lab};
use framework::text::{Lang, Msg};
use framework::window::WindowApp;
use framework::{Context, Result};
use pictures::{Renders, Source};
use standing::Standing;
use std::path::PathBuf;
use std::process::{Child, Command, Stdio};

/// A card's width in points: two side by side beside the panel in a window
/// 1280 pixels wide.
const CARD_WIDTH: f32 = 420.0;

/// Where `labs grade` writes its results by default, below the working folder.
fn results() -> PathBuf {
    PathBuf::from("out/grade/results.json")
}

/// Whether `lab`'s solution is here to open (never in the students' edition,
/// whatever folder it runs in).
fn has_solution(lab: &str) -> bool {
    !framework::lab::edition()
        && framework::assets::root()
            .join("solutions")
            .join(lab)
            .is_dir()
}

/// A lab's card: the lab, its standing and its picture once loaded.
struct Card {
    lab: &'static dyn Lab,
    standing: Standing,
    picture: Option<egui::TextureHandle>,
    source: Source,
}

struct Launcher {
    cards: Vec<Card>,
    /// The labs listed but not implemented yet.
    later: Vec<Info>,
    renders: Renders,
    /// The grade running, by lab.
    grading: Option<(String, Child)>,
    message: String,
    lang: Lang,
    /// When the standings were last read from the files.
    read_at: std::time::Instant,
}

/// The launcher of `cargo run --release` with a display. `labs`: every lab
/// of the course, and whether it is implemented.
pub fn launcher(labs: Vec<(Info, bool)>) -> Result<()> {
    let mut cards = vec![];
    let mut later = vec![];
    for (info, implemented) in labs {
        match crate::find(info.name) {
            Ok(lab) if implemented => cards.push(Card {
                lab,
                standing: Standing::of(lab, &results()),
                picture: None,
                source: Source::None,
            }),
            _ => later.push(info),
        }
    }
    let wanted: Vec<(&str, &str)> = cards
        .iter()
        .filter_map(|c| Some((c.lab.info().name, *c.lab.info().scenes.first()?)))
        .collect();
    let renders = Renders::of_missing(&wanted);
    framework::window::run(Box::new(Launcher {
        cards,
        later,
        renders,
        grading: None,
        message: String::new(),
        lang: Lang::ui(),
        read_at: std::time::Instant::now(),
    }))
}

impl Launcher {
    fn say(&self, m: Msg) -> String {
        m.in_lang(self.lang)
    }

    /// `labs` with `args` beside the window, in the launcher's language.
    fn spawn(&self, args: &[&str]) -> std::io::Result<Child> {
        let exe = std::env::current_exe().unwrap_or_else(|_| "labs".into());
        Command::new(exe)
            .args(args)
            .env("LABS_LANG", self.lang.code())
            .stdin(Stdio::null())
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
    }

    /// Loads the pictures on disk that no card holds yet.
    fn load_pictures(&mut self, ctx: &egui::Context) {
        for card in &mut self.cards {
            let info = card.lab.info();
            if card.picture.is_some() {
                continue;
            }
            let Some(scene) = info.scenes.first() else {
                continue;
            };
            card.source = if self.renders.pending(info.name) {
                Source::Pending
            } else {
                Source::None
            };
            let Some((path, source)) = pictures::find(info.name, scene) else {
                continue;
            };
            if let Ok(img) = image::open(&path) {
                let img = img.into_rgba8();
                let size = [img.width() as usize, img.height() as usize];
                let pixels = egui::ColorImage::from_rgba_unmultiplied(size, img.as_raw());
                card.picture =
                    Some(ctx.load_texture(info.name, pixels, egui::TextureOptions::LINEAR));
                card.source = source;
            }
        }
    }

    fn card(&mut self, ui: &mut egui::Ui, k: usize) {
        let side = 150.0;
        let card = &self.cards[k];
        let info = card.lab.info();
        let mut action = None;
        egui::Frame::group(ui.style()).show(ui, |ui| {
            ui.set_width(CARD_WIDTH);
            ui.horizontal(|ui| {
                match &card.picture {
                    Some(t) => {
                        ui.add(egui::Image::new(t).fit_to_exact_size(egui::vec2(side, side)));
                    }
                    None => {
                        let said = match card.source {
                            Source::Pending => Msg::PicturePending,
                            _ => Msg::NoPicture,
                        };
                        let (rect, _) =
                            ui.allocate_exact_size(egui::vec2(side, side), egui::Sense::hover());
                        let painter = ui.painter();
                        painter.rect_filled(rect, 4.0, egui::Color32::from_gray(40));
                        let grey = egui::Color32::from_gray(150);
                        let font = egui::FontId::proportional(13.0);
                        let text = painter.layout(self.say(said), font, grey, side - 16.0);
                        let at = rect.center() - text.size() / 2.0;
                        painter.galley(at, text, grey);
                    }
                }
                ui.vertical(|ui| {
                    ui.label(egui::RichText::new(format!("{}. {}", k + 1, info.name)).strong());
                    ui.weak(match self.lang {
                        Lang::Fr => self.say(Msg::Slides(info.slides)),
                        Lang::En => info.title.to_string(),
                    });
                    for (glsl, msg) in [(false, true), (true, false)] {
                        let (done, total) = card.standing.count(glsl);
                        if total == 0 {
                            continue;
                        }
                        let text = if msg {
                            Msg::RustTasks { done, total }
                        } else {
                            Msg::GlslTasks { done, total }
                        };
                        ui.add(
                            egui::ProgressBar::new(done as f32 / total as f32)
                                .desired_width(CARD_WIDTH - 170.0)
                                .text(self.say(text)),
                        );
                    }
                    ui.label(self.say(match card.standing.grade {
                        Some((score, max)) => Msg::Points { score, max },
                        None => Msg::NotGraded,
                    }));
                    for step in card.standing.next() {
                        ui.label(egui::RichText::new(self.say(step)).italics());
                    }
                    ui.horizontal(|ui| {
                        if ui.button(self.say(Msg::Open)).clicked() {
                            action = Some(Action::Open(false));
                        }
                        if has_solution(info.name) && ui.button(self.say(Msg::Solution)).clicked() {
                            action = Some(Action::Open(true));
                        }
                        if ui.button(self.say(Msg::Handout)).clicked() {
                            action = Some(Action::Handout);
                        }
                        let grading = self.grading.as_ref().is_some_and(|(l, _)| l == info.name);
                        if grading {
                            ui.spinner();
                            ui.weak(self.say(Msg::Grading));
                        } else if ui
                            .add_enabled(
                                self.grading.is_none(),
                                egui::Button::new(self.say(Msg::Grade)),
                            )
                            .clicked()
                        {
                            action = Some(Action::Grade);
                        }
                    });
                });
            });
        });
        if let Some(a) = action {
            self.act(info.name, a);
        }
    }

    fn act(&mut self, lab: &'static str, action: Action) {
        self.message = match action {
            Action::Open(solution) => {
                let mut args = vec!["run", lab];
                if solution {
                    args.push("--solution");
                }
                match self.spawn(&args) {
                    Ok(_) => self.say(Msg::Opened(&args[1..].join(" "))),
                    Err(e) => self.say(Msg::CannotStart(&format!("labs run: {e}"))),
                }
            }
            Action::Handout => {
                let handout = framework::assets::root().join(self.lang.path(lab));
                open_file(&handout)
            }
            Action::Grade => match self.spawn(&["grade", lab]) {
                Ok(child) => {
                    self.grading = Some((lab.to_string(), child));
                    self.say(Msg::Grading)
                }
                Err(e) => self.say(Msg::CannotStart(&format!("labs grade: {e}"))),
            },
        };
    }

    /// Reads every card's standing again, once a second at most (an editor's
    /// save shows within that); whether any changed.
    fn refresh(&mut self) -> bool {
        if self.read_at.elapsed() < std::time::Duration::from_secs(1) {
            return false;
        }
        self.read_at = std::time::Instant::now();
        let mut changed = false;
        for card in &mut self.cards {
            let now = card.standing.again(card.lab.info().name, &results());
            if now != card.standing {
                card.standing = now;
                changed = true;
            }
        }
        changed
    }
}

/// What a card's button asks for.
#[derive(Clone, Copy)]
enum Action {
    /// `labs run`, the solution's window where true.
    Open(bool),
    Handout,
    Grade,
}

impl WindowApp for Launcher {
    fn title(&self) -> String {
        self.say(Msg::LauncherTitle)
    }

    fn panel(&mut self, ui: &mut egui::Ui, gl: &Context) {
        self.load_pictures(ui.ctx());
        ui.heading(self.say(Msg::LauncherTitle));
        ui.label(self.say(Msg::LauncherIntro));
        ui.separator();
        ui.horizontal(|ui| {
            ui.label(self.say(Msg::Language));
            for lang in Lang::ALL {
                ui.selectable_value(&mut self.lang, lang, lang.code());
            }
        });
        ui.weak(self.say(Msg::Gl(&gl.describe())));
        for info in &self.later {
            ui.weak(format!("{} ({})", info.name, info.title));
        }
        ui.separator();
        ui.label(&self.message);
    }

    fn overlay(&mut self, ctx: &egui::Context, view: egui::Rect) {
        egui::Area::new(egui::Id::unique("launcher_cards"))
            .fixed_pos(view.min + egui::vec2(12.0, 12.0))
            .show(ctx, |ui| {
                ui.set_max_size(view.size() - egui::vec2(24.0, 24.0));
                egui::ScrollArea::vertical().show(ui, |ui| {
                    let per_row = ((view.width() - 24.0) / (CARD_WIDTH + 24.0))
                        .floor()
                        .max(1.0) as usize;
                    for row in (0..self.cards.len()).collect::<Vec<_>>().chunks(per_row) {
                        ui.horizontal_top(|ui| {
                            for &k in row {
                                self.card(ui, k);
                            }
                        });
                    }
                });
            });
    }

    fn draw(&mut self, gl: &Context, _viewport: (i32, i32, i32, i32)) {
        // SAFETY: clearing the default framebuffer of the current context.
        unsafe {
            gl.clear_color(0.1, 0.1, 0.12, 1.0);
            gl.clear(glow::COLOR_BUFFER_BIT);
        }
    }

    fn camera(&mut self) -> Option<&mut OrbitCamera> {
        None
    }

    fn poll(&mut self) -> bool {
        let mut again = false;
        if let Some(lab) = self.renders.step() {
            if let Some(card) = self.cards.iter_mut().find(|c| c.lab.info().name == lab) {
                card.picture = None;
            }
            again = true;
        }
        if let Some((lab, child)) = &mut self.grading {
            if !matches!(child.try_wait(), Ok(None)) {
                self.message = Msg::GradeFinished(lab).in_lang(self.lang);
                self.grading = None;
                // Its results read at once, not at the next second.
                self.read_at = std::time::Instant::now()
                    .checked_sub(std::time::Duration::from_secs(2))
                    .unwrap_or(self.read_at);
                again = true;
            }
        }
        self.refresh() || again
    }

    fn busy(&self) -> bool {
        self.renders.busy() || self.grading.is_some()
    }

    fn report(&mut self) -> serde_json::Value {
        let labs: Vec<_> = self
            .cards
            .iter()
            .map(|c| {
                let s = &c.standing;
                serde_json::json!({
                    "name": c.lab.info().name,
                    "rust": s.count(false),
                    "glsl": s.count(true),
                    "grade": s.grade,
                    "changed": s.changed,
                    "next": s.next().iter().map(|m| m.in_lang(self.lang)).collect::<Vec<_>>(),
                    "picture": c.source.name(),
                    "solution": has_solution(c.lab.info().name),
                })
            })
            .collect();
        serde_json::json!({ "lang": self.lang.code(), "labs": labs })
    }
}

/// Opens `path` with the desktop's viewer for its type; what happened, in words.
fn open_file(path: &std::path::Path) -> String {
    let (program, first): (&str, &[&str]) = if cfg!(target_os = "macos") {
        ("open", &[])
    } else if cfg!(windows) {
        ("cmd", &["/C", "start", ""])
    } else {
        ("xdg-open", &[])
    };
    match std::process::Command::new(program)
        .args(first)
        .arg(path)
        .spawn()
    {
        Ok(_) => format!("opened {}", framework::assets::display(path)),
        Err(e) => format!(
            "cannot open {} with {program} ({e}): open it yourself",
            framework::assets::display(path)
        ),
    }
}
