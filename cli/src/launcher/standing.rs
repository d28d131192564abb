//! Where a student stands in a lab, read from the files alone (the exercise's
//! sources and the last grade's `results.json`), so that the launcher says it
//! the same in the project and in the students' edition.

use framework::lab::{handout, Lab};
use framework::text::Msg;
use std::path::Path;

/// One of the student's tasks, as the handout numbers it.
#[derive(Debug, Clone, PartialEq)]
pub struct Task {
    pub name: &'static str,
    pub number: String,
    pub glsl: bool,
    pub done: bool,
}

/// A lab's tasks in the handout's order, its last grade and what changed since.
#[derive(Debug, Clone, PartialEq)]
pub struct Standing {
    pub tasks: Vec<Task>,
    /// The last grade's points and the most it could give (`None`: not graded).
    pub grade: Option<(f64, f64)>,
    /// Files of the exercise saved after the last grade.
    pub changed: usize,
}

impl Standing {
    /// `lab`'s standing in the workspace at [`framework::assets::root`], its
    /// last grade in `results` (`labs grade`'s `results.json`).
    pub fn of(lab: &dyn Lab, results: &Path) -> Standing {
        let name = lab.info().name;
        let rust: Vec<&'static str> = lab.rust_tasks().iter().map(|(n, _)| *n).collect();
        // Every task a probe runs that is no method of the trait is a GLSL
        // function, marked or not: the skeleton's markers go as tasks are done.
        let mut glsl: Vec<&'static str> = vec![];
        for task in framework::lab::probes(lab)
            .iter()
            .flat_map(|p| p.tasks.clone())
        {
            if !rust.contains(&task) && !glsl.contains(&task) {
                glsl.push(task);
            }
        }
        let given = |task: &str| lab.rust_tasks().iter().any(|(n, g)| *n == task && *g);
        let mut tasks: Vec<Task> = rust
            .iter()
            .filter(|t| !given(t))
            .map(|&t| (t, false))
            .chain(glsl.iter().map(|&t| (t, true)))
            .map(|(task, glsl)| Task {
                name: task,
                number: handout::number(name, task)
                    .or_else(|| handout::number_in_handout(name, task))
                    .unwrap_or_else(|| "?".into()),
                glsl,
                done: false,
            })
            .collect();
        tasks.sort_by_key(|t| order(&t.number));
        Standing {
            tasks,
            grade: None,
            changed: 0,
        }
        .again(name, results)
    }

    /// The same tasks of `lab` (their names and numbers, read once), read
    /// again: which are done, the last grade and what changed since.
    pub fn again(&self, lab: &str, results: &Path) -> Standing {
        let exercise = framework::assets::root().join("exercises").join(lab);
        let read = |p: &Path| std::fs::read_to_string(p).unwrap_or_default();
        let lib = read(&exercise.join("src/lib.rs"));
        let shaders: String = files(&exercise.join("shaders"))
            .iter()
            .map(|p| read(p))
            .collect();
        let tasks = self
            .tasks
            .iter()
            .map(|t| Task {
                // No shaders at all: none of the GLSL tasks is done.
                done: match t.glsl {
                    false => !calls_todo(&lib, t.name),
                    true => !shaders.is_empty() && !marked(&shaders, t.name),
                },
                ..t.clone()
            })
            .collect();
        let (grade, graded_at) = last_grade(lab, results);
        let changed = graded_at.map_or(0, |at| {
            files(&exercise)
                .iter()
                .filter(|p| modified(p).is_some_and(|m| m > at))
                .count()
        });
        Standing {
            tasks,
            grade,
            changed,
        }
    }

    /// The tasks done and all, of the GLSL ones (`glsl`) or the Rust ones.
    pub fn count(&self, glsl: bool) -> (usize, usize) {
        let of: Vec<&Task> = self.tasks.iter().filter(|t| t.glsl == glsl).collect();
        (of.iter().filter(|t| t.done).count(), of.len())
    }

    /// What to do next, then (where the exercise changed since its grade) the
    /// advice to grade again.
    pub fn next(&self) -> Vec<Msg<'_>> {
        let first = self.tasks.iter().find(|t| !t.done);
        let mut steps = vec![match first {
            Some(t) if self.grade.is_none() && self.tasks.iter().all(|t| !t.done) => {
                Msg::ReadTheHandout {
                    number: &t.number,
                    task: t.name,
                }
            }
            Some(t) => Msg::NextTask {
                number: &t.number,
                task: t.name,
            },
            None if self.grade.is_none() => Msg::AllDoneGrade,
            None => Msg::AllDoneGraded,
        }];
        if self.grade.is_some() && self.changed > 0 {
            steps.push(Msg::GradeAgain {
                changed: self.changed,
            });
        }
        steps
    }
}

/// "1a" before "1b" before "2" before "10".
fn order(number: &str) -> (u32, String) {
    let digits: String = number.chars().take_while(char::is_ascii_digit).collect();
    (
        digits.parse().unwrap_or(u32::MAX),
        number[digits.len()..].to_string(),
    )
}

/// Whether the body of method `task` in `lib` (up to the next method) still
/// calls `todo!()`; a method not found is not done either.
fn calls_todo(lib: &str, task: &str) -> bool {
    lib.find(&format!("fn {task}(")).is_none_or(|at| {
        let body = &lib[at + 3..];
        let body = &body[..body.find("\n    fn ").unwrap_or(body.len())];
        body.contains("todo!(")
    })
}

/// Whether `glsl` still marks `task` `#pragma labs_todo(task)`.
fn marked(glsl: &str, task: &str) -> bool {
    glsl.lines().any(|l| {
        l.trim()
            .strip_prefix("#pragma labs_todo(")
            .and_then(|r| r.strip_suffix(')'))
            .is_some_and(|t| t.trim() == task)
    })
}

/// `lab`'s points in `results` and when they were written.
fn last_grade(lab: &str, results: &Path) -> (Option<(f64, f64)>, Option<std::time::SystemTime>) {
    let Some(json) = std::fs::read_to_string(results)
        .ok()
        .and_then(|t| serde_json::from_str::<serde_json::Value>(&t).ok())
    else {
        return (None, None);
    };
    let prefix = format!("{lab}.");
    let (mut score, mut max, mut any) = (0.0, 0.0, false);
    for t in json["tests"].as_array().into_iter().flatten() {
        if t["name"].as_str().is_some_and(|n| n.starts_with(&prefix)) {
            score += t["score"].as_f64().unwrap_or(0.0);
            max += t["max_score"].as_f64().unwrap_or(0.0);
            any = true;
        }
    }
    if any {
        (Some((score, max)), modified(results))
    } else {
        (None, None)
    }
}

fn modified(p: &Path) -> Option<std::time::SystemTime> {
    std::fs::metadata(p).and_then(|m| m.modified()).ok()
}

/// Every file below `dir`, in no particular order.
fn files(dir: &Path) -> Vec<std::path::PathBuf> {
    let mut out = vec![];
    for e in std::fs::read_dir(dir).into_iter().flatten().flatten() {
        let p = e.path();
        if p.is_dir() {
            out.extend(files(&p));
        } else {
            out.push(p);
        }
    }
    out
}
