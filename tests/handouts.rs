//! Every handout carries the table of its lab's tests as the grader declares
//! them: each task with its own tests, each end-to-end test with the tasks it
//! needs. `LABS_GOLDEN_WRITE=1` writes the tables in (review the diff).

use framework::lab::handout::{tests_table, Lang, BEGIN, END};

#[test]
fn each_handout_has_the_table_of_its_tests() {
    let mut stale = vec![];
    for lab in labs::LABS {
        for lang in Lang::ALL {
            let path = framework::assets::root().join(lang.path(lab.info().name));
            let Ok(text) = std::fs::read_to_string(&path) else {
                stale.push(format!("{}: missing", path.display()));
                continue;
            };
            let (Some(a), Some(b)) = (text.find(BEGIN), text.find(END)) else {
                stale.push(format!(
                    "{}: no tests table (between `{BEGIN}` and `{END}`)",
                    path.display()
                ));
                continue;
            };
            let (now, want) = (&text[a..b + END.len()], tests_table(*lab, lang));
            if now == want {
                continue;
            }
            if std::env::var_os("LABS_GOLDEN_WRITE").is_some() {
                let new = format!("{}{want}{}", &text[..a], &text[b + END.len()..]);
                std::fs::write(&path, new).unwrap();
            } else {
                stale.push(format!(
                    "{}: the tests table differs from the grader's; it should read:\n{want}",
                    path.display()
                ));
            }
        }
    }
    assert!(
        stale.is_empty(),
        "{} of {} handouts:\n{}",
        stale.len(),
        labs::LABS.len() * Lang::ALL.len(),
        stale.join("\n\n")
    );
}

/// The French handout and the English one beside it say the same things where
/// they can be counted: the same numbered tasks, in order, and as many errata.
#[test]
fn french_and_english_handouts_match() {
    let root = framework::assets::root();
    let outline = |text: &str| -> (Vec<String>, usize) {
        let tasks = text
            .lines()
            .filter_map(|l| {
                let head = l.split_whitespace().next()?;
                let n = head.strip_suffix('.')?;
                (n.chars().next()?.is_ascii_digit()
                    && n.chars()
                        .all(|c| c.is_ascii_digit() || c.is_ascii_lowercase()))
                .then(|| n.to_string())
            })
            .collect();
        (tasks, text.matches("**Erratum").count())
    };
    let mut differ = vec![];
    for lab in labs::LABS {
        let name = lab.info().name;
        let [fr, en] = Lang::ALL.map(|l| {
            outline(&std::fs::read_to_string(root.join(l.path(name))).unwrap_or_default())
        });
        if fr != en || fr.0.len() < 4 {
            differ.push(format!("{name}: French {fr:?}, English {en:?}"));
        }
    }
    assert!(differ.is_empty(), "{}", differ.join("\n"));
}

/// What a student reads (the handouts, the skeletons, the tasks' trait docs)
/// states what each task must achieve, never its expression: these answers,
/// each of a task that asks for a derivation, appear nowhere in it.
#[test]
fn handouts_leave_each_task_its_expression() {
    let answers = [
        (
            "planar_mirror 1b",
            ["2 n nᵀ", "2nnᵀ", "2 (p·n) n"].as_slice(),
        ),
        (
            "planar_mirror 2",
            &[
                "ALWAYS, 1, 255",
                "GL_KEEP, GL_KEEP, GL_REPLACE",
                "EQUAL, 1, 255",
            ],
        ),
        ("planar_mirror 3a", &["view · M", "view * m"]),
        ("planar_mirror 3b", &["-n·p", "-n.dot(p)"]),
        ("planar_mirror 3c", &["vec4(p, 1)", "dot(plane"]),
        ("relief_mapping 2a, 3b", &["v.xy / v.z"]),
        (
            "relief_mapping 3a",
            &["mix(max_layers", "floor(x + 0.5)", "lerp(max, min"],
        ),
        ("relief_mapping 5", &["n · scale", "n * scale"]),
        (
            "normal_mapping 5a, 5b",
            &["round((n + 1)", "c · 2 - 1", "* 0.5 + 0.5", "* 2.0 - 1.0"],
        ),
        ("normal_map_generation 1b", &["at(1, 0) - at(-1, 0)"]),
        (
            "normal_map_generation 1c",
            &["normalize(-s hx", "(-s hx, -s hy, 1)"],
        ),
        ("normal_map_generation 2d", &["(T'·n, B'·n, N·n)"]),
    ];
    let root = framework::assets::root();
    let mut files = vec![];
    for lab in labs::LABS {
        let name = lab.info().name;
        files.extend(Lang::ALL.map(|l| root.join(l.path(name))));
        files.push(root.join(format!("exercises/{name}/src/lib.rs")));
        files.push(root.join(format!("exercises/{name}/shaders/tasks.glsl")));
        files.push(root.join(format!("framework/src/labs/{name}/mod.rs")));
    }
    let mut found = vec![];
    for f in files.iter().filter(|f| f.is_file()) {
        let text = std::fs::read_to_string(f).unwrap();
        for (task, exprs) in answers {
            for e in exprs {
                if let Some(at) = text.find(e) {
                    let line = text[..at].matches('\n').count() + 1;
                    found.push(format!(
                        "{}:{line}: `{e}` (task {task})",
                        framework::assets::display(f)
                    ));
                }
            }
        }
    }
    assert!(
        found.is_empty(),
        "{} answers given away:\n{}",
        found.len(),
        found.join("\n")
    );
}
