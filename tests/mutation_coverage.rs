//! Every graded test shown able to fail: for each test of each lab, at least one
//! catalogued mistake fails it, while the solutions pass it. The outcomes are the
//! catalogues' golden copies (`tests/golden/mistakes/`, which each catalogue's
//! test asserts against what it grades) and the solutions' (`reference.json`).
//! The table (test, the mistakes that fail it) is in `docs/GRADING.md`;
//! `LABS_GOLDEN_WRITE=1` writes it there.

use std::collections::BTreeMap;

const BEGIN: &str = "<!-- mutation coverage: made by tests/mutation_coverage.rs -->";
const END: &str = "<!-- end of the mutation coverage -->";

type Row = (String, f64, f64, String);

fn rows(path: &std::path::Path) -> Vec<Row> {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

#[test]
fn every_graded_test_fails_on_some_mistake_and_passes_on_the_solution() {
    let golden = framework::assets::root().join("tests/golden");
    let reference = rows(&golden.join("reference.json"));
    let declared: Vec<String> = labs::LABS
        .iter()
        .flat_map(|l| framework::lab::probes(*l))
        .flat_map(|p| p.tests.into_iter().map(|t| t.name))
        .collect();
    let names: Vec<&String> = reference.iter().map(|r| &r.0).collect();
    assert_eq!(
        names,
        declared.iter().collect::<Vec<_>>(),
        "reference.json is not the declared tests"
    );
    let failing_solution: Vec<&str> = reference
        .iter()
        .filter(|r| r.1 < r.2)
        .map(|r| r.0.as_str())
        .collect();
    assert!(
        failing_solution.is_empty(),
        "the solutions fail {failing_solution:?}"
    );
    let mut by: BTreeMap<&str, Vec<String>> =
        declared.iter().map(|n| (n.as_str(), vec![])).collect();
    let mut files: Vec<_> = std::fs::read_dir(golden.join("mistakes"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    files.sort();
    for f in &files {
        let mistake = f.file_stem().unwrap().to_string_lossy().to_string();
        for (name, score, max, _) in rows(f) {
            let Some(list) = by.get_mut(name.as_str()) else {
                panic!(
                    "{}: no declared test `{name}` (a stale golden copy?)",
                    f.display()
                );
            };
            if score < max {
                list.push(mistake.clone());
            }
        }
    }
    let uncovered: Vec<&str> = declared
        .iter()
        .map(String::as_str)
        .filter(|n| by[n].is_empty())
        .collect();
    let mut table = format!("{BEGIN}\n\n| test | mistakes that fail it |\n|---|---|\n");
    for n in &declared {
        let list = &by[n.as_str()];
        let shown: Vec<&str> = list.iter().take(4).map(String::as_str).collect();
        let more = if list.len() > 4 {
            format!(" and {} more", list.len() - 4)
        } else {
            String::new()
        };
        table += &format!("| `{n}` | {}{more} |\n", shown.join(", "));
    }
    table += &format!("\n{END}");
    let path = framework::assets::root().join("docs/GRADING.md");
    let doc = std::fs::read_to_string(&path).unwrap();
    let (a, b) = (doc.find(BEGIN), doc.find(END));
    let now = a.zip(b).map(|(a, b)| &doc[a..b + END.len()]);
    if now != Some(table.as_str()) {
        if std::env::var_os("LABS_GOLDEN_WRITE").is_some() {
            let new = match a.zip(b) {
                Some((a, b)) => format!("{}{table}{}", &doc[..a], &doc[b + END.len()..]),
                None => format!("{doc}\n## Mutation coverage\n\n{table}\n"),
            };
            std::fs::write(&path, new).unwrap();
        } else {
            panic!("docs/GRADING.md's mutation-coverage table is not the catalogues'; LABS_GOLDEN_WRITE=1 writes it");
        }
    }
    assert!(
        uncovered.is_empty(),
        "{} of {} graded tests fail on no catalogued mistake: {uncovered:?}",
        uncovered.len(),
        declared.len()
    );
}
