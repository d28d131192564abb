//! The words the windows show, in the course's language (French) by default
//! and in English where the system's locale or `LABS_LANG` asks for it: one
//! catalogue, each message in both languages side by side, so that no window
//! writes its own `if french`.

/// A language of the course: French (the course's, the default) or English.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Lang {
    Fr,
    En,
}

impl Lang {
    pub const ALL: [Lang; 2] = [Lang::Fr, Lang::En];

    /// The language of the windows: `LABS_LANG` (`fr` or `en`) where it is
    /// set, else the locale's (`LC_ALL`, `LC_MESSAGES`, `LANG`, the first
    /// set): English where it names English, French otherwise.
    pub fn ui() -> Lang {
        let var = |name| std::env::var(name).ok().filter(|v| !v.is_empty());
        if let Some(chosen) = var("LABS_LANG") {
            return Self::of_locale(&chosen);
        }
        ["LC_ALL", "LC_MESSAGES", "LANG"]
            .into_iter()
            .find_map(var)
            .map_or(Lang::Fr, |l| Self::of_locale(&l))
    }

    /// `en`, `en_GB.UTF-8`, `English`: English; anything else French.
    pub fn of_locale(locale: &str) -> Lang {
        if locale.to_ascii_lowercase().starts_with("en") {
            Lang::En
        } else {
            Lang::Fr
        }
    }

    /// Its code, as `LABS_LANG` takes it.
    pub fn code(self) -> &'static str {
        match self {
            Lang::Fr => "fr",
            Lang::En => "en",
        }
    }
}

/// The words of the labs' own controls (their combo boxes, sliders and check
/// boxes, and the options they offer): each English label beside its French,
/// the course's terms. A label missing here shows in English; the suite
/// checks that every label written in a lab's window has its row.
pub const GLOSSARY: &[(&str, &str)] = &[
    ("Scene", "Scène"),
    ("Cube map face", "Face de la carte cubique"),
    ("markers' distance", "distance des repères"),
    (
        "move the orbiter (moving scene)",
        "faire tourner le satellite (scène mobile)",
    ),
    (
        "render only the faces that changed",
        "ne rendre que les faces qui ont changé",
    ),
    (
        "one face a frame (time-sliced)",
        "une face par image (rendu étalé)",
    ),
    (
        "from the mirror's size on screen",
        "d'après la taille du miroir à l'écran",
    ),
    ("Object", "Objet"),
    ("Stored as", "Stockée en"),
    ("reflected vector per vertex", "vecteur réfléchi par sommet"),
    ("cube map", "carte cubique"),
    (
        "sphere map (one hemisphere's image)",
        "carte sphérique (image d'un hémisphère)",
    ),
    (
        "dual paraboloid (two hemispheres)",
        "double paraboloïde (deux hémisphères)",
    ),
    ("latitude-longitude", "latitude-longitude"),
    ("sphere", "sphère"),
    ("torus", "tore"),
    ("Environment", "Environnement"),
    ("Method", "Méthode"),
    ("Lobe", "Lobe"),
    ("Samples", "Échantillons"),
    ("roughness", "rugosité"),
    ("index of refraction", "indice de réfraction"),
    (
        "filtered importance sampling (task 4)",
        "échantillonnage préférentiel filtré (tâche 4)",
    ),
    ("prefiltered map (task 3)", "carte préfiltrée (tâche 3)"),
    (
        "sampled per pixel (task 2)",
        "échantillonné par pixel (tâche 2)",
    ),
    ("glossy refraction (task 5)", "réfraction glossy (tâche 5)"),
    ("city (Poly Haven, CC0)", "ville (Poly Haven, CC0)"),
    (
        "small bright sun (fireflies)",
        "petit soleil très brillant (lucioles)",
    ),
    ("GGX", "GGX"),
    ("Phong (Ashikhmin & Ghosh)", "Phong (Ashikhmin & Ghosh)"),
    ("Source", "Source"),
    ("Show", "Afficher"),
    ("strength (texels)", "intensité (texels)"),
    ("cage", "cage"),
    ("dilation rounds", "passes de dilatation"),
    ("Material", "Matériau"),
    (
        "brick normal map (tangent space)",
        "carte de normales de briques (espace tangent)",
    ),
    (
        "no normal map (vertex normals)",
        "sans carte de normales (normales aux sommets)",
    ),
    ("flat normal map", "carte de normales plate"),
    (
        "object-space map of the sphere",
        "carte de la sphère en espace objet",
    ),
    ("bounces", "rebonds"),
    ("Index of refraction", "Indice de réfraction"),
    ("March steps", "Pas de la marche"),
    ("bisections", "bissections"),
    ("bunny (Stanford scan)", "lapin (scan de Stanford)"),
    (
        "one interface (front faces only)",
        "une interface (faces avant seules)",
    ),
    (
        "two interfaces (Oliveira & Brauwers)",
        "deux interfaces (Oliveira & Brauwers)",
    ),
    (
        "two, exit guessed (Wyman's d_V)",
        "deux, sortie estimée (d_V de Wyman)",
    ),
    ("1.0 (no bend)", "1,0 (sans déviation)"),
    ("1.33 water", "1,33 eau"),
    ("1.5 glass", "1,5 verre"),
    ("1.8 dense flint", "1,8 flint dense"),
    ("2.42 diamond", "2,42 diamant"),
    ("from its size on screen", "d'après sa taille à l'écran"),
    ("Variant", "Variante"),
    ("scale", "échelle"),
    ("min layers", "couches min."),
    ("max layers", "couches max."),
    ("refinements", "raffinements"),
    ("tess. level", "niveau de tessellation"),
    ("analytic (closed form)", "analytique (forme close)"),
];

/// `english`, a label of [`GLOSSARY`], in the windows' language: itself where
/// they speak English or where the glossary has no row for it.
pub fn tr(english: &str) -> &str {
    match Lang::ui() {
        Lang::En => english,
        Lang::Fr => GLOSSARY
            .iter()
            .find(|(en, _)| *en == english)
            .map_or(english, |(_, fr)| fr),
    }
}

/// One message of the windows, with what it says.
#[derive(Debug, Clone, PartialEq)]
pub enum Msg<'a> {
    LauncherTitle,
    LauncherIntro,
    Gl(&'a str),
    Language,
    Open,
    Solution,
    Handout,
    Grade,
    Grading,
    PicturePending,
    NoPicture,
    RustTasks { done: usize, total: usize },
    GlslTasks { done: usize, total: usize },
    Points { score: f64, max: f64 },
    NotGraded,
    ReadTheHandout { number: &'a str, task: &'a str },
    NextTask { number: &'a str, task: &'a str },
    GradeAgain { changed: usize },
    AllDoneGrade,
    AllDoneGraded,
    Opened(&'a str),
    CannotStart(&'a str),
    GradeFinished(&'a str),
    // The lab windows' panel.
    Slides(&'a str),
    DragHint,
    Reloaded { count: u32, seconds: f64 },
    EveryTaskDone,
    ShaderError,
    Exposure,
    Scene,
    View,
    ViewExercise,
    ViewReference,
    ViewDifference,
    // The grade, in the window and in the HTML report.
    GradeThisLab,
    GradeRunning { lab: &'a str, seconds: f64 },
    Total { score: f64, max: f64 },
    BackToScene,
    WithPictures,
    ReportTitle,
    ReportColumns,
}

impl Msg<'_> {
    /// What it says in the windows' language ([`Lang::ui`]).
    pub fn text(&self) -> String {
        self.in_lang(Lang::ui())
    }

    pub fn in_lang(&self, lang: Lang) -> String {
        let [fr, en] = self.both();
        match lang {
            Lang::Fr => fr,
            Lang::En => en,
        }
    }

    /// French, then English.
    fn both(&self) -> [String; 2] {
        let s = |fr: &str, en: &str| [fr.to_string(), en.to_string()];
        match self {
            Msg::LauncherTitle => s(
                "Travaux pratiques de rendu temps réel",
                "Real-time rendering labs",
            ),
            Msg::LauncherIntro => s(
                "Un TP par thème du cours, dans l'ordre des transparents : lisez \
                 l'énoncé, ouvrez la fenêtre, faites les tâches, notez.",
                "One lab a topic of the course, in the slides' order: read the \
                 handout, open the window, do the tasks, grade.",
            ),
            Msg::Gl(gl) => [format!("GL : {gl}"), format!("GL: {gl}")],
            Msg::Language => s("Langue", "Language"),
            Msg::Open => s("Ouvrir", "Open"),
            Msg::Solution => s("Solution", "Solution"),
            Msg::Handout => s("Énoncé", "Handout"),
            Msg::Grade => s("Noter", "Grade"),
            Msg::Grading => s("notation en cours…", "grading…"),
            Msg::PicturePending => s(
                "image de référence en préparation…",
                "reference picture on its way…",
            ),
            Msg::NoPicture => s("pas d'image de référence", "no reference picture"),
            Msg::RustTasks { done, total } => [
                format!("tâches Rust : {done} / {total}"),
                format!("Rust tasks: {done} / {total}"),
            ],
            Msg::GlslTasks { done, total } => [
                format!("tâches GLSL : {done} / {total}"),
                format!("GLSL tasks: {done} / {total}"),
            ],
            Msg::Points { score, max } => [
                format!("dernière note : {score} / {max} points"),
                format!("last grade: {score} / {max} points"),
            ],
            Msg::NotGraded => s("pas encore noté", "not graded yet"),
            Msg::ReadTheHandout { number, task } => [
                format!("Lisez l'énoncé, puis commencez par la tâche {number} ({task})."),
                format!("Read the handout, then start with task {number} ({task})."),
            ],
            Msg::NextTask { number, task } => [
                format!("La tâche {number} ({task}) est la suivante."),
                format!("Task {number} ({task}) is next."),
            ],
            Msg::GradeAgain { changed: 1 } => s(
                "Notez à nouveau : un fichier a changé depuis la dernière note.",
                "Grade again: one file changed since the last grade.",
            ),
            Msg::GradeAgain { changed } => [
                format!("Notez à nouveau : {changed} fichiers ont changé depuis la dernière note."),
                format!("Grade again: {changed} files changed since the last grade."),
            ],
            Msg::AllDoneGrade => s(
                "Toutes les tâches sont faites : notez le TP.",
                "Every task is done: grade the lab.",
            ),
            Msg::AllDoneGraded => s(
                "Toutes les tâches sont faites et notées.",
                "Every task is done and graded.",
            ),
            Msg::Opened(what) => [format!("ouvert : {what}"), format!("opened: {what}")],
            Msg::CannotStart(why) => [
                format!("impossible de lancer : {why}"),
                format!("cannot start: {why}"),
            ],
            Msg::Slides(slides) => [
                format!("transparents « {slides} »"),
                format!("slides \"{slides}\""),
            ],
            Msg::DragHint => s(
                "Faites glisser pour tourner autour de la scène, molette pour zoomer.",
                "Drag to orbit, scroll to zoom.",
            ),
            Msg::Reloaded { count, seconds } => [
                format!("shaders rechargés {count} fois, la dernière {seconds:.2} s après la sauvegarde"),
                format!("shaders reloaded {count} times, the last {seconds:.2} s after the save"),
            ],
            Msg::EveryTaskDone => s("Toutes les tâches sont faites.", "Every task is done."),
            Msg::ShaderError => s(
                "Erreur de shader : la vue garde la dernière version qui compilait, s'il y en a une.",
                "Shader error: the view keeps the last version that compiled, if one did.",
            ),
            Msg::Exposure => s("exposition", "exposure"),
            Msg::Scene => s("Scène", "Scene"),
            Msg::View => s("Vue", "View"),
            Msg::ViewExercise => s("votre exercice (E)", "your exercise (E)"),
            Msg::ViewReference => s("la référence (R)", "the reference (R)"),
            Msg::ViewDifference => s("leur différence ×8 (D)", "their difference ×8 (D)"),
            Msg::GradeThisLab => s("Noter ce TP (G)", "Grade this lab (G)"),
            Msg::GradeRunning { lab, seconds } => [
                format!("labs grade {lab} : {seconds:.0} s"),
                format!("labs grade {lab}: {seconds:.0} s"),
            ],
            Msg::Total { score, max } => [
                format!("{score} / {max} points"),
                format!("{score} / {max} points"),
            ],
            Msg::BackToScene => s("retour à la scène", "back to the scene"),
            Msg::WithPictures => s("(images)", "(pictures)"),
            Msg::ReportTitle => s("Rapport de notation", "Grade report"),
            Msg::ReportColumns => s(
                "test|points|message|référence · la vôtre · FLIP",
                "test|score|message|reference · yours · FLIP",
            ),
            Msg::GradeFinished(lab) => [
                format!("{lab} : notation terminée"),
                format!("{lab}: graded"),
            ],
        }
    }
}
