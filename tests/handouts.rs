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

/// A source's tokens as the paste test compares them: names, numbers (`1.0`
/// read as `1`) and every other character alone; comments left out.
fn tokens(text: &str) -> Vec<String> {
    let mut out = vec![];
    let chars: Vec<char> = text.chars().collect();
    let mut k = 0;
    while k < chars.len() {
        let c = chars[k];
        let start = k;
        if c.is_whitespace() {
            k += 1;
            continue;
        }
        if c.is_ascii_alphabetic() || c == '_' {
            while k < chars.len() && (chars[k].is_ascii_alphanumeric() || chars[k] == '_') {
                k += 1;
            }
        } else if c.is_ascii_digit() {
            while k < chars.len() && (chars[k].is_ascii_digit() || chars[k] == '.') {
                k += 1;
            }
        } else {
            k += 1;
        }
        let t: String = chars[start..k].iter().collect();
        let t = match t.split_once('.') {
            Some((whole, zeros)) if c.is_ascii_digit() && zeros.chars().all(|z| z == '0') => {
                whole.to_string()
            }
            _ => t,
        };
        out.push(t);
    }
    out
}

/// The bodies of the functions of a solution's source, by name: Rust's
/// methods (indented once) or GLSL's functions, `//` comments left out.
fn bodies(source: &str, rust: bool) -> Vec<(String, String)> {
    let text: String = source
        .lines()
        .map(|l| l.split("//").next().unwrap_or(""))
        .collect::<Vec<_>>()
        .join("\n");
    let mut out = vec![];
    for (i, line) in text.lines().enumerate() {
        let head = if rust {
            line.strip_prefix("    fn ")
        } else {
            (!line.starts_with(' ') && line.contains('(') && line.trim_end().ends_with('{'))
                .then(|| line.split_once(' ').map_or("", |(_, rest)| rest))
        };
        let Some(name) = head.and_then(|h| h.split('(').next()) else {
            continue;
        };
        let from: usize = text.lines().take(i).map(|l| l.len() + 1).sum();
        let Some(open) = text[from..].find('{').map(|o| from + o) else {
            continue;
        };
        let mut depth = 0;
        for (j, ch) in text[open..].char_indices() {
            depth += match ch {
                '{' => 1,
                '}' => -1,
                _ => 0,
            };
            if depth == 0 {
                out.push((name.to_string(), text[open + 1..open + j].to_string()));
                break;
            }
        }
    }
    out
}

/// No task's solution can be pasted from its handout: no run of eight
/// consecutive tokens of a solution function's body stands in either
/// language's handout, but for the passages kept on purpose, each with its
/// reason (the closing note of the session that wrote this test lists them).
#[test]
fn no_solution_can_be_pasted_from_its_handout() {
    const RUN: usize = 8;
    // (lab, the passage kept, as it reads in the code, why it stays)
    let kept: &[(&str, &str, &str)] = &[
        ("glossy_reflections", "= (1.0 - u.x) / (1.0 + (",
         "GGX's draw of the half vector (Walter et al. 2007, eq. 35): given, its derivation is not the lab's subject"),
        ("glossy_reflections", "refract(-v, n, 1.0 / ior)",
         "the refracted direction's convention, GLSL's incident -v and i = n1/n2, stated once for the lab's every task"),
        ("planar_mirror", "(1.0, -1.0, 1.0)",
         "the slide's own form F⁻¹ S(1, -1, 1) F, which the task asks to build: its R is the question"),
    ];
    let root = framework::assets::root();
    let mut pasted = vec![];
    for lab in labs::LABS {
        let name = lab.info().name;
        let dir = root.join("solutions").join(name);
        let mut functions = vec![];
        if let Ok(rs) = std::fs::read_to_string(dir.join("src/lib.rs")) {
            functions.extend(bodies(&rs, true));
        }
        if let Ok(glsl) = std::fs::read_to_string(dir.join("shaders/tasks.glsl")) {
            functions.extend(bodies(&glsl, false));
        }
        assert!(!functions.is_empty(), "{name}: no solution function read");
        let excused: Vec<Vec<String>> = kept
            .iter()
            .filter(|k| k.0 == name)
            .map(|k| tokens(k.1))
            .collect();
        for lang in Lang::ALL {
            let path = root.join(lang.path(name));
            let doc = tokens(&std::fs::read_to_string(&path).unwrap_or_default());
            let grams: std::collections::HashSet<&[String]> = doc.windows(RUN).collect();
            for (function, body) in &functions {
                let body = tokens(body);
                let runs: Vec<String> = body
                    .windows(RUN)
                    .filter(|w| grams.contains(w))
                    .filter(|w| !excused.iter().any(|e| e.windows(RUN).any(|x| x == *w)))
                    .map(|w| w.join(" "))
                    .collect();
                if !runs.is_empty() {
                    pasted.push(format!(
                        "{}: {function}: {} runs of {RUN} tokens, first `{}`",
                        path.display(),
                        runs.len(),
                        runs[0]
                    ));
                }
            }
        }
    }
    assert!(
        pasted.is_empty(),
        "{} solution functions can be pasted from their handouts:\n{}",
        pasted.len(),
        pasted.join("\n")
    );
}

/// The launcher's second source of a task's number, the English handout's
/// table, gives every task the number its skeleton's comment gives.
#[test]
fn handout_tables_number_each_task_as_its_skeleton_does() {
    use framework::lab::handout::{number, number_in_handout};
    let (mut tasks, mut differ) = (0, vec![]);
    for lab in labs::LABS {
        let name = lab.info().name;
        for task in lab.tasks() {
            let from_skeleton = number(name, &task);
            if from_skeleton.is_none() {
                continue;
            }
            tasks += 1;
            let from_table = number_in_handout(name, &task);
            if from_table != from_skeleton {
                differ.push(format!(
                    "{name}.{task}: {from_skeleton:?} against {from_table:?}"
                ));
            }
        }
    }
    assert!(tasks > 60, "{tasks} tasks numbered");
    assert!(
        differ.is_empty(),
        "{} of {tasks} tasks: {differ:?}",
        differ.len()
    );
}
