//! The handout's table of tests, made from the probes' declarations so that it
//! cannot drift from the grader: each task with the tests of its own, then the
//! end-to-end tests with the tasks each needs. `tests/handouts.rs` checks that
//! every handout carries it between [`BEGIN`] and [`END`].

use super::{glsl_dir, Lab, Side};

pub const BEGIN: &str = "<!-- tests table: made by the grader's declarations; LABS_GOLDEN_WRITE=1 cargo test --test handouts rewrites it -->";
pub const END: &str = "<!-- end of the tests table -->";

/// The task's number in the handout ("1a"), read from the comment above its
/// definition in the skeleton (or in the lab's trait for a given method).
pub fn number(lab: &str, task: &str) -> Option<String> {
    let root = crate::assets::root();
    let sources = [
        root.join("exercises").join(lab).join("src/lib.rs"),
        glsl_dir(lab, Side::Exercise).join("tasks.glsl"),
        root.join("framework/src/labs").join(lab).join("mod.rs"),
    ];
    sources.iter().find_map(|path| {
        let text = std::fs::read_to_string(path).ok()?;
        let lines: Vec<&str> = text.lines().collect();
        let def = lines.iter().position(|l| {
            let l = l.trim_start();
            l.starts_with(&format!("fn {task}("))
                || (l.contains(&format!(" {task}(")) && l.ends_with('{') && !l.starts_with("//"))
        })?;
        lines[..def]
            .iter()
            .rev()
            .take_while(|l| l.trim_start().starts_with("//"))
            .find_map(|l| {
                let rest = &l[l.find("Task ")? + 5..];
                let n: String = rest
                    .chars()
                    .take_while(|c| c.is_ascii_alphanumeric())
                    .collect();
                (!n.is_empty()).then_some(n)
            })
    })
}

/// The task's number as the lab's English handout's tests table gives it (its
/// row "| 5b | `decode_normal` (GLSL) | …"): where a student's copy of the
/// skeleton has lost the comment [`number`] reads, the handout, which no one
/// edits but the grader's declarations, still says it.
pub fn number_in_handout(lab: &str, task: &str) -> Option<String> {
    let path = crate::assets::root().join(Lang::En.path(lab));
    let text = std::fs::read_to_string(path).ok()?;
    let table = &text[text.find(BEGIN)?..text.find(END)?];
    table.lines().find_map(|l| {
        let cells: Vec<&str> = l.split('|').map(str::trim).collect();
        let named = cells.get(2)?.split('`').nth(1)? == task;
        named.then(|| cells[1].to_string())
    })
}

/// A handout's language: French at `docs/labs/<lab>.md` (the course's), English
/// beside it at `docs/labs/en/<lab>.md`.
pub use crate::text::Lang;

impl Lang {
    /// The handout's path below the workspace root.
    pub fn path(self, lab: &str) -> String {
        match self {
            Lang::Fr => format!("docs/labs/{lab}.md"),
            Lang::En => format!("docs/labs/en/{lab}.md"),
        }
    }

    /// The table's words: its header, "given", the end-to-end note and header.
    fn words(self) -> [&'static str; 4] {
        match self {
            Lang::Fr => [
                "| # | tâche | ses propres tests | points |",
                "fournie",
                "Les tests de bout en bout demandent plusieurs tâches ; tant qu'elles ne sont pas toutes faites, ils échouent en disant lesquelles.",
                "| tests de bout en bout | tâches requises | points |",
            ],
            Lang::En => [
                "| # | task | its own tests | points |",
                "given",
                "End-to-end tests need several tasks; they fail, saying which, until all are done.",
                "| end-to-end tests | they need tasks | points |",
            ],
        }
    }
}

/// The handout's table of `lab`'s tests, in Markdown, in `lang`.
pub fn tests_table(lab: &dyn Lab, lang: Lang) -> String {
    let [header, given_word, e2e_note, e2e_header] = lang.words();
    let name = lab.info().name;
    let tasks = lab.tasks();
    // Every task that is not a Rust method of the trait is a GLSL function.
    let rust = super::names(lab.rust_tasks());
    let probes = super::probes(lab);
    let short = |t: &str| t.strip_prefix(&format!("{name}.")).unwrap_or(t).to_string();
    let all: Vec<String> = probes
        .iter()
        .flat_map(|p| p.tests.iter().map(|t| short(&t.name)))
        .collect();
    // Each task's number read once (from up to three files), given methods too.
    let labels: std::collections::BTreeMap<&str, String> = tasks
        .iter()
        .map(String::as_str)
        .chain(probes.iter().flat_map(|p| p.tasks.iter().copied()))
        .map(|task| {
            let n = number(name, task).unwrap_or_else(|| "?".into());
            let given = !tasks.iter().any(|t| t == task);
            (
                task,
                if given {
                    format!("{n} ({given_word})")
                } else {
                    n
                },
            )
        })
        .collect();
    let label = |task: &str| labels[task].clone();
    // Tests grouped by the tasks they run, in grading order.
    let mut groups: Vec<(Vec<&str>, Vec<String>, f64)> = vec![];
    for p in &probes {
        let (names, points) = (
            p.tests.iter().map(|t| short(&t.name)),
            p.tests.iter().map(|t| t.points).sum::<f64>(),
        );
        match groups.iter_mut().find(|g| g.0 == p.tasks) {
            Some(g) => {
                g.1.extend(names);
                g.2 += points;
            }
            None => groups.push((p.tasks.clone(), names.collect(), points)),
        }
    }
    let mut out = format!("{BEGIN}\n\n{header}\n|---|---|---|---|\n");
    let mut tasks = tasks.clone();
    tasks.sort_by_key(|t| label(t));
    for t in &tasks {
        let kind = if rust.contains(&t.as_str()) {
            ""
        } else {
            " (GLSL)"
        };
        let own = groups.iter().find(|g| g.0 == [t.as_str()]);
        let (tests, points) = own.map_or((String::new(), 0.0), |g| (compress(&g.1, &all), g.2));
        out += &format!("| {} | `{t}`{kind} | {tests} | {points} |\n", label(t));
    }
    let e2e: Vec<_> = groups.iter().filter(|g| g.0.len() > 1).collect();
    if !e2e.is_empty() {
        out += &format!("\n{e2e_note}\n\n{e2e_header}\n|---|---|---|\n");
        for g in e2e {
            let mut needs: Vec<String> = g.0.iter().map(|t| label(t)).collect();
            needs.sort();
            out += &format!(
                "| {} | {} | {} |\n",
                compress(&g.1, &all),
                needs.join(", "),
                g.2
            );
        }
    }
    let has_glsl = tasks.iter().any(|t| !rust.contains(&t.as_str()));
    let has_rust = tasks.iter().any(|t| rust.contains(&t.as_str()));
    out += &format!("\n{}\n", workflow(name, lang, has_glsl, has_rust));
    out + "\n" + END
}

/// How a student works on `lab` with its window, in `lang`: the live shader
/// reload where it has GLSL tasks, `labs watch` where it has Rust tasks, and
/// grading from the window.
fn workflow(lab: &str, lang: Lang, glsl: bool, rust: bool) -> String {
    let mut said = match lang {
        Lang::Fr => format!("**Dans la fenêtre** (`cargo run --release -- run {lab}`) :"),
        Lang::En => format!("**In the window** (`cargo run --release -- run {lab}`):"),
    };
    let mut parts = vec![];
    if glsl {
        parts.push(match lang {
            Lang::Fr => format!("chaque sauvegarde de `exercises/{lab}/shaders/tasks.glsl` est recompilée et dessinée ; une erreur de compilation s'affiche sur la vue avec votre fichier et votre ligne, et la vue garde la dernière version qui compilait"),
            Lang::En => format!("each save of `exercises/{lab}/shaders/tasks.glsl` is compiled and drawn; a compile error shows over the view with your file and line, and the view keeps the last version that compiled"),
        });
    }
    if rust {
        parts.push(match lang {
            Lang::Fr => format!("`cargo run --release -- watch {lab}` reconstruit et rouvre la fenêtre (même scène, caméra et vue) à chaque sauvegarde dans `exercises/{lab}/src/`, ou affiche la première erreur du compilateur"),
            Lang::En => format!("`cargo run --release -- watch {lab}` rebuilds and reopens the window (same scene, camera and view) at each save in `exercises/{lab}/src/`, or prints the compiler's first error"),
        });
    }
    parts.push(match lang {
        Lang::Fr => "**G** note le TP depuis la fenêtre ; un test marqué « (images) », cliqué, montre sous **E** / **R** / **D** votre image, la référence et la carte FLIP".to_string(),
        Lang::En => "**G** grades the lab from the window; a test marked \"(pictures)\", clicked, shows under **E** / **R** / **D** yours, the reference and the FLIP heat map".to_string(),
    });
    said += &format!(
        " {}.",
        parts.join(if lang == Lang::Fr { " ; " } else { "; " })
    );
    // The windows speak the course's language; the grader's messages do not yet.
    said += match lang {
        Lang::Fr => " La fenêtre et le lanceur parlent français (`LABS_LANG=en` pour l'anglais) ; les messages du correcteur, test par test, restent en anglais.",
        Lang::En => " The window and the launcher speak French unless the locale or `LABS_LANG=en` asks for English; the grader's messages, test by test, are in English.",
    };
    said
}

/// `names` as Markdown code, the tests under a prefix of components written
/// once as `prefix.*` where every test of the lab under it is in `names`.
#[doc(hidden)]
pub fn compress(names: &[String], all: &[String]) -> String {
    let under = |p: &str, n: &str| n.starts_with(p) && n[p.len()..].starts_with('.');
    let whole = |p: &str| {
        let of: Vec<&String> = all.iter().filter(|a| under(p, a)).collect();
        of.len() > 1 && of.iter().all(|a| names.contains(a))
    };
    let mut out: Vec<String> = vec![];
    for n in names {
        let parts: Vec<&str> = n.split('.').collect();
        let item = (1..parts.len())
            .map(|k| parts[..k].join("."))
            .find(|p| whole(p))
            .map_or(format!("`{n}`"), |p| format!("`{p}.*`"));
        if !out.contains(&item) {
            out.push(item);
        }
    }
    out.join(", ")
}
