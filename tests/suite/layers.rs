//! The layers of a lab's folder, as `docs/ADDING_A_LAB.md` states them: the
//! cases import neither the runs (`probes.rs`) nor the checks (`grade.rs`); the
//! checks and the ground truth never import the runs, and the truth no check; a
//! lab names another lab only by its `Tasks`, the trait that lab's solution
//! implements and the table row hands in. And no lab deletes a GL object by
//! hand: `framework::core::owned` holds each, to delete it once when dropped.

use crate::common;
use std::path::Path;

/// `source`'s tokens ([`common::tokens`]: no comments, a string literal one
/// token, so that prose and messages do not count as code), each `::` one.
fn code_tokens(source: &str) -> Vec<String> {
    let mut out: Vec<String> = vec![];
    for t in common::tokens(source) {
        if t == ":" && out.last().is_some_and(|l| l == ":") {
            *out.last_mut().expect("a token") = "::".into();
        } else {
            out.push(t);
        }
    }
    out
}

/// What `t` says of another lab than `own`: each path into one that goes
/// further than its `Tasks` (directly, or through a `use … as alias`).
fn reaches_into_others(t: &[String], own: &str, labs: &[&str]) -> Vec<String> {
    let mut found = vec![];
    let mut aliases = vec![];
    for i in 0..t.len() {
        if t[i] != "labs" || t.get(i + 1).map(String::as_str) != Some("::") {
            continue;
        }
        let Some(other) = t
            .get(i + 2)
            .filter(|o| labs.contains(&o.as_str()) && *o != own)
        else {
            continue;
        };
        match (
            t.get(i + 3).map(String::as_str),
            t.get(i + 4).map(String::as_str),
        ) {
            (Some("::"), Some("Tasks")) => {}
            (Some("as"), Some(alias)) => aliases.push((alias.to_string(), other.clone())),
            (Some("::"), Some(item)) => found.push(format!("labs::{other}::{item}")),
            _ => found.push(format!("labs::{other}")),
        }
    }
    for (alias, other) in &aliases {
        for i in 0..t.len() {
            let next = t.get(i + 2).map(String::as_str);
            if t[i] == *alias
                && t.get(i + 1).map(String::as_str) == Some("::")
                && next != Some("Tasks")
            {
                found.push(format!("{alias}::{} ({other})", next.unwrap_or("?")));
            }
        }
    }
    found
}

#[test]
fn layers_hold_in_every_labs_folder() {
    let root = framework::assets::root().join("framework/src/labs");
    let labs: Vec<&str> = labs::LABS.iter().map(|l| l.info().name).collect();
    // Which of a lab's modules each module may not name.
    let rules: [(&str, &[&str]); 3] = [
        ("cases.rs", &["probes", "grade"]),
        ("grade.rs", &["probes"]),
        ("truth.rs", &["probes", "grade"]),
    ];
    let (mut files, mut wrong) = (0, vec![]);
    for lab in &labs {
        let dir = root.join(lab);
        let mut sources: Vec<_> = std::fs::read_dir(&dir)
            .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
            .map(|e| e.expect("an entry").path())
            .filter(|p| p.extension().is_some_and(|x| x == "rs"))
            .collect();
        sources.sort();
        for path in sources {
            files += 1;
            let text = std::fs::read_to_string(&path).expect("a lab's source");
            let t = code_tokens(&text);
            let file = path.file_name().and_then(|n| n.to_str()).unwrap_or("");
            let name = Path::new(lab).join(file).display().to_string();
            if let Some((_, banned)) = rules.iter().find(|(f, _)| *f == file) {
                for module in *banned {
                    let uses = t.iter().filter(|w| w == module).count();
                    if uses > 0 {
                        wrong.push(format!("{name} names `{module}` {uses} times"));
                    }
                }
            }
            let deletes = t.iter().filter(|w| w.starts_with("delete_")).count();
            if deletes > 0 {
                wrong.push(format!("{name} deletes GL objects by hand {deletes} times"));
            }
            for reach in reaches_into_others(&t, lab, &labs) {
                wrong.push(format!("{name} reaches into another lab: {reach}"));
            }
        }
    }
    assert!(files > 80, "{files} files of the labs read");
    assert!(
        wrong.is_empty(),
        "{} breaches of the labs' layers in {files} files:\n{}",
        wrong.len(),
        wrong.join("\n")
    );
}

#[test]
fn layers_the_reading_finds_what_it_looks_for() {
    let labs = ["a_lab", "b_lab"];
    let t = code_tokens(
        "use crate::labs::b_lab as b; // labs::b_lab::secret\n\
         fn f(x: &dyn b::Tasks) { let s = \"labs::b_lab::inner\"; b::render::draw(); }\n\
         use crate::labs::b_lab::truth::cube; use crate::labs::b_lab::Tasks;",
    );
    assert_eq!(
        reaches_into_others(&t, "a_lab", &labs),
        vec![
            "labs::b_lab::truth".to_string(),
            "b::render (b_lab)".to_string()
        ]
    );
    assert!(reaches_into_others(&t, "b_lab", &labs).is_empty());
    assert_eq!(
        code_tokens("let l: &'a str = \"probes\"; /* grade */ grade::x"),
        [
            "let",
            "l",
            ":",
            "&",
            "'",
            "a",
            "str",
            "=",
            "\"probes\"",
            ";",
            "grade",
            "::",
            "x"
        ]
    );
}
