//! What grading passes around: probe records (what a side's code produced), the
//! failures a probe can end in, and test results in Gradescope's shape.

pub mod cache;
pub mod inputs;
pub mod memo;
pub mod numbers;
pub use numbers::flat;
pub mod digests;
pub mod table;

use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// What one probe of one side (exercise or solution) produced: named numbers and
/// named images (PNG files beside `record.json`).
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct Record {
    /// JSON has no NaN: it is written as `null` and read back as NaN.
    #[serde(deserialize_with = "nan_from_null")]
    pub values: BTreeMap<String, Vec<f32>>,
    pub images: BTreeMap<String, String>,
    pub notes: BTreeMap<String, String>,
    /// `GL_RENDERER` where the probe used GL.
    pub renderer: Option<String>,
    /// What the trusted side alone computes from the probe's cases, in f64: the
    /// answers a check compares with (see [`crate::lab::Ran::expects`]).
    #[serde(
        default,
        skip_serializing_if = "BTreeMap::is_empty",
        deserialize_with = "nan_from_null"
    )]
    pub truth: BTreeMap<String, Vec<f64>>,
    /// Whether the worker drew any of the probe's cases from the seed
    /// ([`crate::rng::drew_cases`]): an outcome that drew none is the same at
    /// every seed, so a grading at another seed reuses the public one's.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub seeded: bool,
    /// The inputs the trusted side made with a task's answer ([`given!`]),
    /// which a build without it is given from this record.
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub inputs: inputs::Inputs,
    /// In the students' edition's recording, the reference of a probe graded by digest: the
    /// digests of the points each test reads, in place of its values
    /// ([`digests`]).
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub digests: digests::Digests,
    /// Recorded to grade on other machines (the students' edition's recording):
    /// its pictures are compared with the slack of another CPU's llvmpipe,
    /// [`CROSS_CPU_LEVELS`].
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub portable: bool,
    /// In a recording, the pictures another probe of the same lab holds byte
    /// for byte: image key → that probe, whose folder has the file
    /// ([`Outcome::load_recorded`]; a worker's record may not name one).
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub beside: BTreeMap<String, String>,
}

/// A number JSON writes as `null` where it is NaN.
trait Nan {
    const NAN: Self;
}

impl Nan for f32 {
    const NAN: f32 = f32::NAN;
}

impl Nan for f64 {
    const NAN: f64 = f64::NAN;
}

fn nan_from_null<'de, D: serde::Deserializer<'de>, T: Nan + Deserialize<'de>>(
    d: D,
) -> Result<BTreeMap<String, Vec<T>>, D::Error> {
    let raw: BTreeMap<String, Vec<Option<T>>> = Deserialize::deserialize(d)?;
    Ok(raw
        .into_iter()
        .map(|(k, v)| (k, v.into_iter().map(|x| x.unwrap_or(T::NAN)).collect()))
        .collect())
}

impl Record {
    /// An empty record of a probe that runs on `gl` (named by its `GL_RENDERER`),
    /// or on the CPU alone.
    pub fn on(gl: Option<&crate::Context>) -> Self {
        Self {
            renderer: gl.map(|g| g.describe()),
            ..Default::default()
        }
    }

    pub fn put(&mut self, key: &str, v: Vec<f32>) {
        self.values.insert(key.to_string(), v);
    }

    /// This record with `v` put under `key`: a probe's record of one list,
    /// `Ok(r.record().with("t", values))`.
    pub fn with(mut self, key: &str, v: Vec<f32>) -> Self {
        self.put(key, v);
        self
    }

    pub fn get(&self, key: &str) -> &[f32] {
        self.values.get(key).map(Vec::as_slice).unwrap_or(&[])
    }

    /// The trusted side's answers under `key` (empty where there are none).
    pub fn truth(&self, key: &str) -> &[f64] {
        self.truth.get(key).map(Vec::as_slice).unwrap_or(&[])
    }

    /// Saves `img` as `dir/{key}.png` and names it in the record under `key`.
    pub fn put_image(
        &mut self,
        dir: &Path,
        key: &str,
        img: impl Into<image::DynamicImage>,
    ) -> Result<(), Failure> {
        let file = format!("{key}.png");
        img.into()
            .save(dir.join(&file))
            .map_err(|e| Failure::Error(format!("cannot save {file}: {e}")))?;
        self.images.insert(key.into(), file);
        Ok(())
    }

    pub fn save(&self, dir: &Path) -> std::io::Result<()> {
        std::fs::write(dir.join("record.json"), serde_json::to_string(self)?)
    }

    /// Saves this record as a recording keeps it: `record.json.gz`, in place of
    /// any `record.json` (the numbers' text shrinks some fivefold).
    pub fn save_packed(&self, dir: &Path) -> std::io::Result<()> {
        use std::io::Write;
        let file = std::fs::File::create(dir.join(PACKED))?;
        let mut gz = flate2::write::GzEncoder::new(
            std::io::BufWriter::new(file),
            flate2::Compression::default(),
        );
        gz.write_all(serde_json::to_string(self)?.as_bytes())?;
        gz.finish()?.flush()?;
        match std::fs::remove_file(dir.join("record.json")) {
            Err(e) if e.kind() != std::io::ErrorKind::NotFound => Err(e),
            _ => Ok(()),
        }
    }

    /// Reads `record.json`, or where there is none a recording's
    /// `record.json.gz`.
    pub fn load(dir: &Path) -> std::io::Result<Self> {
        let text = match std::fs::read_to_string(dir.join("record.json")) {
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
                use std::io::Read;
                let file = std::fs::File::open(dir.join(PACKED))?;
                let mut text = String::new();
                flate2::read::GzDecoder::new(std::io::BufReader::new(file))
                    .read_to_string(&mut text)?;
                text
            }
            other => other?,
        };
        serde_json::from_str(&text).map_err(std::io::Error::other)
    }

    /// Whether `dir` holds a record, plain or packed.
    pub fn is_in(dir: &Path) -> bool {
        dir.join("record.json").is_file() || dir.join(PACKED).is_file()
    }
}

/// Whether `name` is a plain file or folder name: no separator, no leading dot.
fn plain(name: &str) -> bool {
    !name.contains(['/', '\\']) && !name.starts_with('.')
}

/// A packed record's file ([`Record::save_packed`]).
const PACKED: &str = "record.json.gz";

/// What a check says where the reference's outcome holds no answer under
/// `key` (a recording made before the check read it, or a trusted side that
/// did not compute it): a fault of the grader's, never a pass.
pub fn no_truth(key: &str) -> String {
    format!("the reference's outcome holds no answers under `{key}` (a grader problem: tell your instructor)")
}

/// A record with its images read into memory: what the grader keeps of a worker's
/// output, so that nothing on disk is read again after other code has run.
#[derive(Debug, Clone, Default)]
pub struct Outcome {
    pub record: Record,
    pub images: BTreeMap<String, image::RgbaImage>,
}

impl Outcome {
    /// Reads `record.json` (or `failure.json`) and the images a record names.
    pub fn load(dir: &Path) -> Result<Self, Failure> {
        Self::from_record(Self::record_in(dir)?, dir)
    }

    /// The record in `dir`, or the failure the worker reported there.
    fn record_in(dir: &Path) -> Result<Record, Failure> {
        if let Ok(text) = std::fs::read_to_string(dir.join("failure.json")) {
            return Err(serde_json::from_str(&text)
                .unwrap_or_else(|e| Failure::Crashed(format!("unreadable failure report: {e}"))));
        }
        Record::load(dir).map_err(|e| Failure::Crashed(format!("no record ({e})")))
    }

    pub fn from_record(record: Record, dir: &Path) -> Result<Self, Failure> {
        // Only files beside the record: a worker's record cannot point elsewhere.
        if let Some(key) = record.beside.keys().next() {
            return Err(Failure::Error(format!(
                "image `{key}` is named in another probe's folder: only a recording may"
            )));
        }
        Self::with_images(record, |_| Some(dir.to_path_buf()))
    }

    /// The outcome a recording keeps in `dir` (`<recording>/<lab>/<probe>`):
    /// as [`Outcome::load`], the pictures it shares with another probe of the
    /// lab read from that probe's folder ([`Record::beside`]).
    pub fn load_recorded(dir: &Path) -> Result<Self, Failure> {
        let record = Self::record_in(dir)?;
        let beside = record.beside.clone();
        Self::with_images(record, |key| match beside.get(key) {
            None => Some(dir.to_path_buf()),
            Some(probe) if plain(probe) => dir.parent().map(|lab| lab.join(probe)),
            Some(_) => None,
        })
    }

    /// `record` with its images, each read from the folder `folder` gives.
    fn with_images(
        record: Record,
        folder: impl Fn(&str) -> Option<PathBuf>,
    ) -> Result<Self, Failure> {
        let mut images = BTreeMap::new();
        for (key, file) in &record.images {
            let at = folder(key).filter(|_| plain(file)).ok_or_else(|| {
                Failure::Error(format!("image `{file}` is not a plain file name"))
            })?;
            let img = image::open(at.join(file))
                .map_err(|e| Failure::Error(format!("cannot read image {file}: {e}")))?;
            images.insert(key.clone(), img.to_rgba8());
        }
        Ok(Self { record, images })
    }

    pub fn get(&self, key: &str) -> &[f32] {
        self.record.get(key)
    }

    /// The trusted side's answers under `key` ([`Record::truth`]).
    pub fn truth(&self, key: &str) -> &[f64] {
        self.record.truth(key)
    }

    /// [`Outcome::truth`] in the records' f32, to compare with what the
    /// student's side recorded.
    pub fn truth_f32(&self, key: &str) -> Vec<f32> {
        self.truth(key).iter().map(|&x| x as f32).collect()
    }

    /// [`compare_vectors`] of `got` against the trusted side's answers under
    /// `key`, `n` numbers a vector.
    pub fn against_truth(
        &self,
        key: &str,
        got: &[f32],
        n: usize,
        tol: f32,
        what: &str,
    ) -> (bool, String) {
        if self.truth(key).is_empty() {
            return (false, no_truth(key));
        }
        compare_vectors(&self.truth_f32(key), got, n, tol, what)
    }

    /// [`Outcome::against_truth`] as a finding; where `got` fails, the hint
    /// of the first slip that it matches instead (`slips`: the trusted side's
    /// answer with one step of the task left out, under its key, and what that
    /// step is), to say which one was made.
    pub fn against_truth_or_slips(
        &self,
        (key, got): (&str, &[f32]),
        (n, tol): (usize, f32),
        what: &str,
        slips: &[(&str, &str)],
    ) -> Finding {
        let (ok, msg) = self.against_truth(key, got, n, tol, what);
        if ok {
            return Finding::new(true, msg);
        }
        let hint = slips
            .iter()
            .find(|(key, _)| self.against_truth(key, got, n, tol, "").0)
            .map(|(_, h)| format!("; it looks like {h}"));
        Finding::new(false, format!("{msg}{}", hint.unwrap_or_default()))
    }

    /// The first difference between this outcome and `other` (numbers by
    /// their bits, NaN as NaN; images by their pixels), if any.
    pub fn differs_from(&self, other: &Outcome) -> Option<String> {
        fn same<T: Copy + PartialEq>(a: &[T], b: &[T], nan: impl Fn(T) -> bool) -> bool {
            a.len() == b.len() && a.iter().zip(b).all(|(x, y)| x == y || (nan(*x) && nan(*y)))
        }
        let (a, b) = (&self.record, &other.record);
        let keys = |x: &Record| {
            (
                x.values.keys().cloned().collect::<Vec<_>>(),
                x.truth.keys().cloned().collect::<Vec<_>>(),
            )
        };
        if keys(a) != keys(b) {
            return Some(format!("keys {:?} against {:?}", keys(a), keys(b)));
        }
        for (k, v) in &a.values {
            if !same(v, b.get(k), f32::is_nan) {
                return Some(format!("values `{k}`"));
            }
        }
        for (k, v) in &a.truth {
            if !same(v, b.truth(k), f64::is_nan) {
                return Some(format!("truth `{k}`"));
            }
        }
        if a.notes != b.notes || a.renderer != b.renderer || a.images != b.images {
            return Some("notes, renderer or image names".into());
        }
        self.images
            .iter()
            .find(|(k, img)| other.images.get(*k) != Some(img))
            .map(|(k, _)| format!("image `{k}`"))
    }

    /// Writes this outcome into `dir` as a worker leaves one: `record.json`
    /// and the images it names.
    pub fn save(&self, dir: &Path) -> std::io::Result<()> {
        self.save_images(dir)?;
        self.own_record().save(dir)
    }

    /// Writes this outcome into `dir` as a recording keeps it: the images and
    /// the record packed ([`Record::save_packed`]).
    pub fn save_packed(&self, dir: &Path) -> std::io::Result<()> {
        self.save_images(dir)?;
        self.own_record().save_packed(dir)
    }

    /// The record as saved with every image beside it.
    fn own_record(&self) -> Record {
        Record {
            beside: BTreeMap::new(),
            ..self.record.clone()
        }
    }

    fn save_images(&self, dir: &Path) -> std::io::Result<()> {
        std::fs::create_dir_all(dir)?;
        for (key, file) in &self.record.images {
            let img = self.images.get(key).ok_or_else(|| {
                std::io::Error::other(format!("image `{key}` is named but not held"))
            })?;
            img.save(dir.join(file)).map_err(std::io::Error::other)?;
        }
        Ok(())
    }
}

/// Why a probe produced no record.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum Failure {
    /// `todo!()` in Rust or `#pragma labs_todo` in GLSL: the task is not done yet.
    NotImplemented(String),
    /// A panic, with its message and where it happened.
    Panic(String),
    /// A shader that does not compile or link, with the file and line.
    Shader(String),
    /// The process died (abort, stack overflow, out of memory) or timed out.
    Crashed(String),
    /// Anything else the framework reports (a missing asset, an EGL error).
    Error(String),
}

impl Failure {
    pub fn message(&self) -> String {
        match self {
            Failure::NotImplemented(m) => format!("not implemented: {m}"),
            Failure::Panic(m) => format!("your code panicked: {m}"),
            Failure::Shader(m) => format!("shader error:\n{m}"),
            Failure::Crashed(m) => format!("the grading process did not finish: {m}"),
            Failure::Error(m) => format!("error: {m}"),
        }
    }
}

/// Where a test's pictures are, for the HTML report.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct Pictures {
    pub reference: Option<PathBuf>,
    pub student: Option<PathBuf>,
    pub heat_map: Option<PathBuf>,
}

/// One graded test, named `lab.topic.case` (stable: scripts and rosters rely on it).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct TestResult {
    pub name: String,
    pub score: f64,
    pub max_score: f64,
    pub output: String,
    pub visibility: String,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub pictures: Option<Pictures>,
}

impl TestResult {
    pub fn new(name: &str, max_score: f64, passed: bool, output: String) -> Self {
        Self {
            name: name.to_string(),
            score: if passed { max_score } else { 0.0 },
            max_score,
            output,
            visibility: "visible".into(),
            pictures: None,
        }
    }

    pub fn failed(name: &str, max_score: f64, failure: &Failure) -> Self {
        Self::new(name, max_score, false, failure.message())
    }

    pub fn passed(&self) -> bool {
        self.score >= self.max_score
    }
}

/// `text` in lines of at most `width` characters, broken after its `; `s
/// (a part longer than `width` keeps a line of its own).
fn wrap(text: &str, width: usize) -> String {
    let mut lines: Vec<String> = vec![];
    for part in text.split("; ") {
        match lines.last_mut() {
            Some(l) if l.chars().count() + 2 + part.chars().count() <= width => {
                l.push_str("; ");
                l.push_str(part);
            }
            _ => lines.push(part.to_string()),
        }
    }
    lines.join("\n")
}

/// Gradescope's `results.json`, plus the GL renderer the run used.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Results {
    pub score: f64,
    pub tests: Vec<TestResult>,
    pub output: String,
    /// Gradescope's free field: `{"seed": N}` where the cases were drawn from
    /// a seed of their own ([`crate::rng::case_seed`]), so that a regrade
    /// with `--seed N` draws them again.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub extra_data: Option<serde_json::Value>,
    /// The compiler's first error where the submission did not build (every
    /// test then fails with it): PrairieLearn's results call it not gradable.
    #[serde(skip)]
    pub unbuildable: Option<String>,
}

impl Results {
    pub fn new(tests: Vec<TestResult>, renderer: &str) -> Self {
        // Folds from +0: an empty f64 sum is -0 ("-0 / -0 points").
        let score = tests.iter().fold(0.0, |a, t| a + t.score);
        let max = tests.iter().fold(0.0, |a, t| a + t.max_score);
        let seed = crate::rng::case_seed();
        Self {
            score,
            tests,
            output: format!(
                "{score} / {max} points\n{}{}{}",
                wrap(&format!("GL renderer: {renderer}"), 80),
                if renderer.contains("llvmpipe") {
                    ""
                } else {
                    "\ngrades on another driver than llvmpipe are indicative: official\ngrades come from Mesa's llvmpipe, e.g. in the project's Dockerfile"
                },
                if seed == 0 {
                    String::new()
                } else {
                    format!("\ncases drawn from seed {seed}, not the public ones: `--seed {seed}` draws them again")
                }
            ),
            extra_data: (seed != 0).then(|| serde_json::json!({ "seed": seed })),
            unbuildable: None,
        }
    }

    pub fn max_score(&self) -> f64 {
        // A fold from +0: an empty f64 sum is -0, which a CSV would print as "-0".
        self.tests.iter().fold(0.0, |a, t| a + t.max_score)
    }
}

/// Counts mismatches of `got` against `want` (as `n`-vectors) beyond `tol`
/// (absolute, or relative to the vector's length when larger), and names the
/// first, in the Scotty3D style: "3 of 200 cases differ; first, case 17: ...".
pub fn compare_vectors(
    want: &[f32],
    got: &[f32],
    n: usize,
    tol: f32,
    what: &str,
) -> (bool, String) {
    if got.len() != want.len() {
        return (
            false,
            format!("{what}: expected {} values, got {}", want.len(), got.len()),
        );
    }
    let cases = want.len() / n;
    let mut bad = Vec::new();
    for c in 0..cases {
        let (w, g) = (&want[c * n..(c + 1) * n], &got[c * n..(c + 1) * n]);
        let scale = w.iter().map(|x| x * x).sum::<f32>().sqrt().max(1.0);
        let err = w
            .iter()
            .zip(g)
            .map(|(a, b)| (a - b).powi(2))
            .sum::<f32>()
            .sqrt();
        if err.is_nan() || err > tol * scale {
            bad.push((c, w.to_vec(), g.to_vec()));
        }
    }
    match bad.first() {
        None => (true, format!("{what}: all {cases} cases match")),
        Some((c, w, g)) => (
            false,
            format!(
                "{what}: {} of {cases} cases differ; first, case {c}: expected {w:?}, got {g:?}",
                bad.len()
            ),
        ),
    }
}

/// The image test of two outcomes' `image`: FLIP mean and 99th percentile within
/// `(mean_max, p99_max)`, with the reference, student and heat-map pictures saved
/// in `out` as `base.{reference,student,flip}.png`.
pub fn image_test(
    base: &str,
    reference: &Outcome,
    student: &Outcome,
    out: &Path,
    bounds: (f32, f32),
) -> Finding {
    image_test_of("image", base, reference, student, out, bounds)
}

/// A picture's test (`found`, e.g. [`image_test`]'s) failed where the student's
/// record counts pixels that are NaN or infinite under `nan_pixels` (shown magenta).
pub fn finite_picture(student: &Outcome, found: Finding) -> Finding {
    let nan = student
        .get("nan_pixels")
        .first()
        .copied()
        .unwrap_or(f32::NAN);
    if nan == 0.0 {
        return found;
    }
    Finding {
        passed: false,
        message: format!(
            "{nan} pixels are NaN or infinite (shown magenta); {}",
            found.message
        ),
        ..found
    }
}

/// The picture test of scene `name`: [`image_test`] against the reference's
/// within the solution's own FLIP bounds, saved as `scene_<name>.*.png`, failed
/// where any pixel is NaN or infinite ([`finite_picture`]).
pub fn scene_picture(c: &crate::lab::Check, name: &str) -> Finding {
    let base = format!("scene_{name}");
    let found = image_test(&base, c.reference, c.student, c.out, SOLUTION_FLIP_MAX);
    finite_picture(c.student, found)
}

/// A mean of errors, with the count of values left out as unusable (NaN, zero,
/// not covered): what a scene's truth test reports.
#[derive(Debug, Default, Clone, Copy)]
pub struct Mean {
    sum: f64,
    pub count: usize,
    pub unusable: usize,
}

impl Mean {
    pub fn add(&mut self, error: f64) {
        self.sum += error;
        self.count += 1;
    }

    pub fn unusable(&mut self) {
        self.unusable += 1;
    }

    /// The mean, NaN where no value was added.
    pub fn mean(&self) -> f64 {
        if self.count > 0 {
            self.sum / self.count as f64
        } else {
            f64::NAN
        }
    }

    /// The mean, the count and the unusable values.
    pub fn summary(&self) -> (f64, usize, usize) {
        (self.mean(), self.count, self.unusable)
    }
}

/// The value of state `name` in `values`, recorded in the order of `names`
/// (a probe's list of GL state read back); -1 where it is missing.
pub fn state_of(names: &[&str], values: &[f32], name: &str) -> i64 {
    names
        .iter()
        .position(|s| *s == name)
        .and_then(|i| values.get(i))
        .copied()
        .unwrap_or(-1.0) as i64
}

/// [`image_test`] of the outcomes' images named `key`.
pub fn image_test_of(
    key: &str,
    base: &str,
    reference: &Outcome,
    student: &Outcome,
    out: &Path,
    (mean_max, p99_max): (f32, f32),
) -> Finding {
    let (Some(want), Some(got)) = (reference.images.get(key), student.images.get(key)) else {
        return Finding::new(false, "no image was rendered".into());
    };
    if want.dimensions() != got.dimensions() {
        return Finding::new(
            false,
            format!(
                "image is {:?}, expected {:?}",
                got.dimensions(),
                want.dimensions()
            ),
        );
    }
    let total = want.width() * want.height();
    let flipped = |got: &image::RgbaImage| {
        let (stats, heat) = crate::compare::flip(want, got);
        let passed = stats.mean <= mean_max && stats.p99 <= p99_max;
        (stats, heat, passed)
    };
    let (mut stats, mut heat, mut passed) = flipped(got);
    let mut note = String::new();
    if !passed && reference.record.portable {
        let (eased, eased_pixels) = within_levels(want, got, CROSS_CPU_LEVELS);
        let most = (f64::from(total) * CROSS_CPU_PIXELS) as u32;
        if eased_pixels <= most {
            (stats, heat, passed) = flipped(&eased);
            note = format!(
                " (against the recording: {eased_pixels} pixels within {CROSS_CPU_LEVELS} levels \
                 of the reference's count as equal, as llvmpipe may round on another CPU)"
            );
        } else {
            note = format!(
                " ({eased_pixels} pixels within {CROSS_CPU_LEVELS} levels of the reference's: more \
                 than the {most} that llvmpipe on another CPU may round otherwise)"
            );
        }
    }
    let pictures = save_pictures(base, want, got, &heat, out);
    let msg = format!(
        "FLIP mean {:.4} (max {mean_max}), 99th percentile {:.3} (max {p99_max}); {} of {total} pixels differ{note}",
        stats.mean, stats.p99, stats.differing_pixels
    );
    Finding::new(passed, msg).with(Some(pictures))
}

/// Where the reference was recorded on another machine ([`Record::portable`]),
/// how many 8-bit levels a channel may differ by, at how many of the pixels
/// at most. llvmpipe rasterises in fixed point, the same on every CPU, but
/// compiles its shaders for the CPU it runs on: FMA contraction, vector width
/// and its reciprocal square root's refinement move a computed value by some
/// ulps, which moves a channel by one level where the value lies that close
/// to a level's edge (about 1 in 2,000 channels for 1e-6 relative), by a few
/// where a power or a normalisation amplifies it. FLIP scores one level on
/// every pixel at 0.006 to 0.015 (the suite's
/// `recorded.recorded_checks_pass_the_solution_against_another_cpus_recording`
/// measures it), above [`SOLUTION_FLIP_MAX`]'s mean, so a picture that fails
/// FLIP against a portable reference is compared again with those channels
/// set equal, where they are at most [`CROSS_CPU_PIXELS`] of the picture. A
/// mistake that moves a whole surface by a level or two (the catalogues have
/// such: 8 % to 94 % of the pixels) is no rounding, and fails as on the server,
/// whose reference runs on the student's own machine and allows none.
pub const CROSS_CPU_LEVELS: u8 = 3;

/// The share of a picture's pixels at which [`CROSS_CPU_LEVELS`] applies.
pub const CROSS_CPU_PIXELS: f64 = 0.05;

/// `got` with each pixel whose channels are all within `levels` of `want`'s set
/// to `want`'s, and how many such pixels differed.
pub fn within_levels(
    want: &image::RgbaImage,
    got: &image::RgbaImage,
    levels: u8,
) -> (image::RgbaImage, u32) {
    let mut out = got.clone();
    let mut eased = 0;
    for (o, w) in out.pixels_mut().zip(want.pixels()) {
        if *o != *w && o.0.iter().zip(w.0).all(|(c, w)| c.abs_diff(w) <= levels) {
            *o = *w;
            eased += 1;
        }
    }
    (out, eased)
}

/// Saves a test's reference, student and heat-map pictures for the report.
pub fn save_pictures(
    base: &str,
    want: &image::RgbaImage,
    got: &image::RgbaImage,
    heat: &image::RgbImage,
    out: &Path,
) -> Pictures {
    let _ = std::fs::create_dir_all(out);
    let paths = [("reference", want), ("student", got)].map(|(k, img)| {
        let p = out.join(format!("{base}.{k}.png"));
        let _ = img.save(&p);
        p
    });
    let heat_path = out.join(format!("{base}.flip.png"));
    let _ = heat.save(&heat_path);
    let [reference, student] = paths;
    Pictures {
        reference: Some(reference),
        student: Some(student),
        heat_map: Some(heat_path),
    }
}

/// FLIP bounds (mean, 99th percentile) of a picture against the solution's, both
/// drawn in the same run on the same driver: every lab's image tests. A correct
/// variant (the same arithmetic in another but equivalent order) moves a few pixels
/// by one 8-bit level, which FLIP scores about 0.01 each: a mean of 0.004 allows that
/// over a third of the image; a wrong frame, offset or sequence moves whole regions
/// (a brick's shading, a reflection) by tens of levels.
pub const SOLUTION_FLIP_MAX: (f32, f32) = (0.004, 0.05);

/// What a check found for one test (bound to its test by name in a
/// [`crate::lab::Verdict`]).
#[derive(Debug, Clone)]
pub struct Finding {
    pub passed: bool,
    /// What the student reads: what was checked, and what is wrong.
    pub message: String,
    /// The reference, student and difference pictures of an image test.
    pub pictures: Option<Pictures>,
}

impl Finding {
    /// A finding without pictures.
    pub fn new(passed: bool, message: String) -> Self {
        Self {
            passed,
            message,
            pictures: None,
        }
    }

    /// `pass` where `passed`, else `fail`: the two messages of one check.
    pub fn either(passed: bool, pass: String, fail: String) -> Self {
        Self::new(passed, if passed { pass } else { fail })
    }

    /// A failed finding where the student's side gave `got` things (`what`:
    /// values, pixels, channels) where the check expects `want`; `None` where
    /// the counts agree and the check can go on.
    pub fn miscounted(what: &str, want: usize, got: usize) -> Option<Self> {
        (want != got).then(|| Self::new(false, format!("expected {want} {what}, got {got}")))
    }

    /// This finding with `pictures`.
    pub fn with(self, pictures: Option<Pictures>) -> Self {
        Self { pictures, ..self }
    }
}

impl From<(bool, String)> for Finding {
    /// A comparison's verdict and message (e.g. [`compare_vectors`]'s).
    fn from((passed, message): (bool, String)) -> Self {
        Self::new(passed, message)
    }
}

/// Runs `f`, turning a panic into a [`Failure`]: `todo!()` becomes
/// "not implemented", any other panic keeps its message and location. Safe to
/// call from many threads: the panic hook is installed once and records per thread.
pub fn catch<T>(f: impl FnOnce() -> T) -> Result<T, Failure> {
    use std::cell::{Cell, RefCell};
    thread_local! {
        static CATCHING: Cell<bool> = const { Cell::new(false) };
        static LAST: RefCell<String> = const { RefCell::new(String::new()) };
    }
    static HOOK: std::sync::Once = std::sync::Once::new();
    HOOK.call_once(|| {
        let default = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            if !CATCHING.get() {
                return default(info);
            }
            let msg = info
                .payload()
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| info.payload().downcast_ref::<String>().cloned())
                .unwrap_or_default();
            let at = info
                .location()
                .map(|l| format!(" (at {}:{})", l.file(), l.line()))
                .unwrap_or_default();
            LAST.set(format!("{msg}{at}"));
        }));
    });
    let was = CATCHING.replace(true);
    let out = std::panic::catch_unwind(std::panic::AssertUnwindSafe(f));
    CATCHING.set(was);
    out.map_err(|_| {
        let msg = LAST.take();
        match msg.strip_prefix("not yet implemented") {
            Some(rest) => Failure::NotImplemented(rest.trim_start_matches(": ").to_string()),
            None => Failure::Panic(msg),
        }
    })
}
